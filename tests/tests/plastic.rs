//! The plastics across crates: Radiant's `plastic` and `roughplastic` against Mitsuba 3's own
//! BSDF values, and scenes with them rendered by every direction strategy to one mean (with a
//! negative control that leaves the lobe-selection probability out of the diffuse samples'
//! pdf), bit-identically by the loop and the wavefront integrators.

use glam::Vec3;
use radiant_render::IntegratorKind;
use radiant_render::compare::sidak_two_sided_z_threshold;
use radiant_render::film::Film;
use radiant_render::render::{RenderSettings, render};
use radiant_render::strategy::{DirectLighting, DirectionSampling, Fault, Strategy};
use radiant_scene::bsdf::{MicrofacetDistribution, Plastic, PlasticParams, RoughPlastic};
use radiant_scene::camera::{Camera, FovAxis};
use radiant_scene::load::{LoadOptions, load_scene_with};
use radiant_scene::{MaterialKind, Scene};
use radiant_tests::strategies::ALL_DIRECT;
use std::path::{Path, PathBuf};

fn mitsuba_xml(file: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes/mitsuba-xml")
        .join(file)
}

/// One row of references/plastic_values.tsv: a BSDF, a direction pair and Mitsuba's f·cosθi.
struct MitsubaValue {
    label: String,
    rough: Option<(MicrofacetDistribution, f32)>,
    params: PlasticParams,
    wo: Vec3,
    wi: Vec3,
    f_cos: Vec3,
}

fn direction(theta: f32, phi: f32) -> Vec3 {
    let (t, p) = (theta.to_radians() as f64, phi.to_radians() as f64);
    glam::DVec3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos()).as_vec3()
}

fn mitsuba_values() -> Vec<MitsubaValue> {
    let text = std::fs::read_to_string(mitsuba_xml("references/plastic_values.tsv")).unwrap();
    text.lines()
        .skip(1)
        .map(|line| {
            let c: Vec<&str> = line.split('\t').collect();
            let num = |i: usize| c[i].parse::<f32>().unwrap();
            let rough = match c[1] {
                "ggx" => Some((MicrofacetDistribution::Ggx, num(2))),
                "beckmann" => Some((MicrofacetDistribution::Beckmann, num(2))),
                _ => None,
            };
            MitsubaValue {
                label: line.to_owned(),
                rough,
                params: PlasticParams {
                    diffuse_reflectance: Vec3::new(num(3), num(4), num(5)),
                    specular_reflectance: Vec3::ONE,
                    eta: num(6) / num(7),
                    nonlinear: c[8] == "1",
                },
                wo: direction(num(9), num(10)),
                wi: direction(num(11), num(12)),
                f_cos: Vec3::new(num(13), num(14), num(15)),
            }
        })
        .collect()
}

/// Radiant's f(wo, wi)·cosθi for a row (the BSDF built from its parameters).
fn radiant_value(row: &MitsubaValue, cache: &mut Vec<(String, RoughPlastic)>) -> Vec3 {
    let f = match row.rough {
        None => Plastic::new(row.params).eval(row.wo, row.wi),
        Some((dist, alpha)) => {
            let key = format!("{dist:?} {alpha} {:?}", row.params);
            let bsdf = match cache.iter().find(|(k, _)| *k == key) {
                Some((_, b)) => *b,
                None => {
                    let b = RoughPlastic::new(row.params, dist, alpha);
                    cache.push((key, b));
                    b
                }
            };
            bsdf.eval(row.wo, row.wi)
        }
    };
    f * row.wi.z
}

/// The tolerance on the relative difference from Mitsuba for a row's kind (see
/// [`plastic_values_match_mitsubas`]).
fn tolerance(row: &MitsubaValue) -> f32 {
    match row.rough {
        None => 1.5e-3,
        Some((MicrofacetDistribution::Ggx, _)) => 1e-3,
        Some((MicrofacetDistribution::Beckmann, _)) => 1e-2,
    }
}

/// The largest ratio of Radiant's relative difference from Mitsuba to the row's tolerance,
/// over the table, with `perturb` applied to each row's parameters first.
fn largest_relative_difference(perturb: impl Fn(&mut PlasticParams)) -> (f32, String) {
    let mut cache = Vec::new();
    let mut worst = (0.0f32, String::new());
    for mut row in mitsuba_values() {
        perturb(&mut row.params);
        let ours = radiant_value(&row, &mut cache);
        let err = ((ours - row.f_cos).abs() / row.f_cos.abs().max(Vec3::splat(1e-4))).max_element();
        if err / tolerance(&row) > worst.0 {
            worst = (
                err / tolerance(&row),
                format!("{}: radiant {ours}, relative {err:.2e}", row.label),
            );
        }
    }
    worst
}

/// Radiant's plastics evaluate to Mitsuba 3.9.1's values (references/plastic_values.py, 90
/// direction pairs on 9 BSDFs), within
/// - 0.15% for `plastic`: Radiant's exact F_dr against Mitsuba's fits (0.12% at η = 1.49);
/// - 0.1% for GGX `roughplastic` (measured ≤ 0.04%: the tables' quadratures);
/// - 1% for Beckmann `roughplastic`: the microfacet lobe agrees to 1e-6, but the diffuse lobe
///   differs by up to 0.6% (α = 0.6, μ ≈ 0.65) because Mitsuba's table is less accurate there:
///   Radiant's agrees with adaptive quadrature of the defining integral to 1e-5
///   (crates/scene/src/bsdf/coating/tests.rs), Mitsuba's differs from it by 0.28%.
///
/// Negative control: a 2% larger η, or a flipped `nonlinear`, is rejected by the same bounds.
#[test]
fn plastic_values_match_mitsubas() {
    let (worst, at) = largest_relative_difference(|_| {});
    println!("largest difference / tolerance {worst:.3} at {at}");
    assert!(worst < 1.0, "{worst} at {at}");
    let (eta, at) = largest_relative_difference(|p| p.eta *= 1.02);
    println!("2% larger η: {eta:.3} at {at}");
    assert!(eta > 1.0, "a 2% larger η passed: {eta} at {at}");
    let (nonlinear, at) = largest_relative_difference(|p| p.nonlinear = !p.nonlinear);
    println!("flipped nonlinear: {nonlinear:.3} at {at}");
    assert!(
        nonlinear > 1.0,
        "a flipped nonlinear passed: {nonlinear} at {at}"
    );
}

/// A plugin scene framed on its three spheres (the plastics) at 16 × 6 pixels.
fn spheres(file: &str) -> Scene {
    let mut scene = load_scene_with(mitsuba_xml(file), &LoadOptions::default())
        .unwrap_or_else(|e| panic!("{file}: {e}"))
        .scene;
    scene.camera = Camera::new(
        Vec3::new(0.0, 1.5, 5.0),
        Vec3::new(0.0, 0.4, 0.0),
        Vec3::Y,
        30.0,
        FovAxis::X,
        [16, 6],
    )
    .unwrap();
    scene
}

fn film(
    scene: &Scene,
    strategy: Strategy,
    spp: u32,
    seed: u64,
    integrator: IntegratorKind,
) -> Film {
    let settings = RenderSettings {
        strategy,
        integrator,
        spp,
        seed,
        threads: 2,
        ..RenderSettings::default()
    };
    let film = render(scene, &settings).unwrap();
    assert_eq!(film.total_rejected(), 0, "{}", strategy.label());
    film
}

/// Every direction × direct-lighting choice (power light selection, no roulette, 8 segments).
fn strategies(scene: &Scene) -> Vec<Strategy> {
    let base = Strategy {
        max_depth: 8,
        rr: radiant_render::strategy::RouletteChoice::Off,
        ..Strategy::from_scene(&scene.render)
    };
    let mut out = Vec::new();
    for direction in [
        DirectionSampling::Uniform,
        DirectionSampling::Cosine,
        DirectionSampling::Bsdf,
    ] {
        for direct in ALL_DIRECT {
            out.push(Strategy {
                direction,
                direct,
                ..base
            });
        }
    }
    out
}

/// The largest |z| over channels of the difference of two films' image means, with both
/// films' standard errors.
fn mean_z(test: &Film, reference: &Film) -> f64 {
    let (a, b) = (test.image_mean(), reference.image_mean());
    let (sa, sb) = (
        test.image_mean_standard_error().unwrap(),
        reference.image_mean_standard_error().unwrap(),
    );
    ((a - b) / (sa * sa + sb * sb).map(f64::sqrt))
        .abs()
        .max_element()
}

/// Samples per pixel of the family's films; the reference has 16 times as many.
const SPP: u32 = 1024;

/// The film means of every strategy (with `fault`, at `spp`) against a reference of BSDF
/// sampling with balance-heuristic MIS at 16 × [`SPP`]: each |z| against the Šidák threshold of
/// the family (strategies × 3 channels, family-wise level 0.01). Returns the failures and the
/// smallest and largest |z|.
fn disagreements(scene: &Scene, fault: Fault, spp: u32) -> (Vec<String>, f64) {
    let (failures, _, largest) = disagreements_with_smallest(scene, fault, spp);
    (failures, largest)
}

/// [`disagreements`], with the smallest |z| too.
fn disagreements_with_smallest(scene: &Scene, fault: Fault, spp: u32) -> (Vec<String>, f64, f64) {
    let strategies = strategies(scene);
    let default = Strategy {
        direction: DirectionSampling::Bsdf,
        direct: DirectLighting::MisBalance,
        ..strategies[0]
    };
    let reference = film(scene, default, 16 * SPP, 1, IntegratorKind::Loop);
    let threshold = sidak_two_sided_z_threshold(0.01, 3 * strategies.len());
    let (mut failures, mut smallest, mut largest) = (Vec::new(), f64::INFINITY, 0.0f64);
    for (i, strategy) in strategies.into_iter().enumerate() {
        let strategy = Strategy { fault, ..strategy };
        let f = film(scene, strategy, spp, 100 + i as u64, IntegratorKind::Loop);
        let z = mean_z(&f, &reference);
        largest = largest.max(z);
        smallest = smallest.min(z);
        if z > threshold {
            failures.push(format!(
                "{}: |z| = {z:.2} > {threshold:.2}",
                strategy.label()
            ));
        }
    }
    (failures, smallest, largest)
}

/// Scenes with plastics render to the same image mean with every direction strategy and every
/// direct-lighting choice: for the smooth plastic, uniform and cosine direction sampling hand
/// it to its own sampler (the delta lobe), NEE runs for its diffuse lobe, and emission found
/// after a diffuse sample is MIS-weighted with that sample's pdf, after a mirror sample by 1;
/// the rough plastic is sampled by each strategy.
#[test]
fn every_direction_strategy_renders_the_plastics_to_one_mean() {
    for (file, kind) in [
        ("plastic.xml", MaterialKind::Plastic),
        ("roughplastic.xml", MaterialKind::RoughPlastic),
    ] {
        let scene = spheres(file);
        assert_eq!(scene.materials.count(kind), 3);
        let (failures, largest) = disagreements(&scene, Fault::None, SPP);
        println!("{file}: largest |z| {largest:.2}");
        assert!(failures.is_empty(), "{file}:\n{}", failures.join("\n"));
    }
}

/// Negative control: diffuse samples of the smooth plastic whose pdf leaves out the lobe
/// selection probability (`Fault::OmitLobeSelection`: P_d is 0.7 to 0.9 at normal incidence
/// on these spheres) give another mean, which the same test (same reference, same threshold)
/// rejects for every strategy. The faulty films take 4 × [`SPP`]: at [`SPP`] the fault cleared
/// the threshold narrowly (11 of 12, |z| 3.7 to 6.0 against 3.63; light-only NEE is the least
/// affected, as the fault reaches it only through indirect light), and the standard error of
/// the difference falls by 1.84 with them.
#[test]
fn a_plastic_pdf_without_the_lobe_selection_is_rejected() {
    let scene = spheres("plastic.xml");
    let (failures, smallest, largest) =
        disagreements_with_smallest(&scene, Fault::OmitLobeSelection, 4 * SPP);
    println!(
        "fault: |z| {smallest:.2} to {largest:.2}, {} failures",
        failures.len()
    );
    let n = strategies(&scene).len();
    assert!(
        4 * failures.len() >= 3 * n,
        "only {} of {n}: {failures:#?}",
        failures.len()
    );
    assert_eq!(failures.len(), n, "{failures:#?}");
}

/// The wavefront integrator renders the plastic scenes bit-identically to the loop, for every
/// strategy (its mixed-lobe bookkeeping, prev_delta per sample, is the loop's).
#[test]
fn the_wavefront_renders_the_loops_plastic_films() {
    for file in ["plastic.xml", "roughplastic.xml"] {
        let scene = spheres(file);
        for (i, strategy) in strategies(&scene).into_iter().enumerate() {
            let a = film(&scene, strategy, 16, 7 + i as u64, IntegratorKind::Loop);
            let b = film(
                &scene,
                strategy,
                16,
                7 + i as u64,
                IntegratorKind::Wavefront,
            );
            assert!(a == b, "{file} {}: the films differ", strategy.label());
        }
        // Negative control: another seed changes the film.
        let strategy = strategies(&scene)[0];
        let a = film(&scene, strategy, 16, 1, IntegratorKind::Loop);
        assert!(a != film(&scene, strategy, 16, 2, IntegratorKind::Wavefront));
    }
}

/// The shading kernels' view of the two plastics: the smooth one has a delta lobe but is not a
/// pure delta, so every direction strategy continues with its own sample (mirror or diffuse,
/// flagged per sample) and reports its own pdf for MIS; the rough one is an ordinary BSDF that
/// each strategy samples its own way (which shows the comparison can fail).
#[test]
fn the_shading_kernels_treat_the_smooth_plastic_as_mixed() {
    use radiant_render::shading::bsdf_dispatch::{has_delta_lobe, is_delta, pdf, sample};
    use radiant_render::shading::direction::{direction_pdf, sample_direction};
    use radiant_render::shading::hit_material::HitMaterial;
    use radiant_scene::MaterialRef;
    let smooth = spheres("plastic.xml");
    let rough = spheres("roughplastic.xml");
    let plastic: HitMaterial = MaterialRef {
        kind: MaterialKind::Plastic,
        index: 1,
    }
    .into();
    let rough_plastic: HitMaterial = MaterialRef {
        kind: MaterialKind::RoughPlastic,
        index: 1,
    }
    .into();
    assert!(has_delta_lobe(plastic) && !is_delta(plastic));
    assert!(!has_delta_lobe(rough_plastic) && !is_delta(rough_plastic));
    let wo = direction(50.0, 20.0);
    let (mut deltas, mut diffuse, mut rough_differs) = (0, 0, 0);
    for strategy in [
        DirectionSampling::Uniform,
        DirectionSampling::Cosine,
        DirectionSampling::Bsdf,
    ] {
        for i in 0..64 {
            let u = glam::Vec2::new(
                (i as f32 + 0.5) / 64.0,
                ((i * 37) % 64) as f32 / 64.0 + 0.005,
            );
            let own = sample(&smooth.materials, plastic, wo, u, 0.0).unwrap();
            let chosen =
                sample_direction(strategy, &smooth.materials, plastic, wo, u, 0.0).unwrap();
            assert_eq!(chosen, own, "{strategy:?}: not the plastic's own sample");
            if own.is_delta {
                deltas += 1;
                assert_eq!(own.wi, Vec3::new(-wo.x, -wo.y, wo.z));
            } else {
                diffuse += 1;
                let p = direction_pdf(strategy, &smooth.materials, plastic, wo, own.wi);
                assert_eq!(p, pdf(&smooth.materials, plastic, wo, own.wi));
                assert!((p - own.pdf).abs() <= 1e-6 * p, "{p} vs {}", own.pdf);
            }
            let a = sample(&rough.materials, rough_plastic, wo, u, 0.0);
            let b = sample_direction(strategy, &rough.materials, rough_plastic, wo, u, 0.0);
            rough_differs += (a != b) as u32;
        }
    }
    assert!(
        deltas > 0 && diffuse > 0,
        "{deltas} mirror and {diffuse} diffuse samples"
    );
    // Uniform and cosine sampling of the rough plastic are their own techniques.
    assert!(rough_differs >= 100, "{rough_differs}");
}
