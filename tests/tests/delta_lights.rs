//! Delta lights (point, spot, directional) across crates.
//!
//! - Analytic: a point light of intensity I at height h over a diffuse plane of albedo ρ,
//!   direct light only, sends L(x) = ρ/π·I·cosθ/d² from each plane point x; each pixel's mean
//!   is z-tested against that radiance averaged over the pixel's footprint. Negative control:
//!   the same test against the falloff I/d (one power of d short) is rejected.
//! - Pick by power: on `point.xml` (two point lights and an area light) NEE by power and by
//!   uniform picks agree pixel by pixel with sampling every light (`all`, no pick pmf read);
//!   the control, power picks whose density leaves out the pick probability
//!   (`Fault::OmitPickProbability`), is rejected.
//! - One sample: a delta light's NEE sample has the pick probability as its density and weight
//!   1 under every direct-lighting strategy (control: the MIS-weighted value differs).

use glam::{Vec2, Vec3};
use radiant_render::IntegratorKind;
use radiant_render::compare::{sidak_level, sidak_two_sided_z_threshold, z_test_films};
use radiant_render::film::Film;
use radiant_render::render::{RenderSettings, render};
use radiant_render::strategy::{DirectLighting, Fault, LightSelection, Strategy};
use radiant_scene::{DeltaLight, Scene, load_scene};
use std::path::{Path, PathBuf};

fn scenes(file: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes/mitsuba-xml")
        .join(file)
}

/// Sub-pixel grid per axis of the footprint average (midpoint rule; its error, O(1/N²) of the
/// radiance's curvature, is far below the renders' standard errors).
const GRID: usize = 32;

/// Each pixel's mean of `radiance(x)` over the plane points x = its camera rays' hits of z = 0.
fn footprint_means(scene: &Scene, radiance: impl Fn(Vec3) -> Vec3) -> Vec<Vec3> {
    let [w, h] = scene.camera.resolution;
    let mut out = Vec::new();
    for py in 0..h {
        for px in 0..w {
            let mut sum = Vec3::ZERO;
            for j in 0..GRID {
                for i in 0..GRID {
                    let film = Vec2::new(
                        px as f32 + (i as f32 + 0.5) / GRID as f32,
                        py as f32 + (j as f32 + 0.5) / GRID as f32,
                    );
                    let (o, d) = scene.camera.ray(film, Vec2::ZERO);
                    let t = -o.z / d.z;
                    sum += radiance(o + t * d);
                }
            }
            out.push(sum / (GRID * GRID) as f32);
        }
    }
    out
}

/// The largest |z| of `film`'s pixel-channels against `expected` (exact values: the film's own
/// variance of the mean alone), and the count of pixel-channels.
fn largest_z(film: &Film, expected: &[Vec3]) -> (f64, usize) {
    let mean = film.mean_image();
    let variance = film.variance_of_mean_image();
    let mut largest = 0.0f64;
    for ((m, v), e) in mean.pixels.iter().zip(&variance).zip(expected) {
        for c in 0..3 {
            let z = (f64::from(m[c]) - f64::from(e[c])) / f64::from(v[c]).sqrt();
            largest = largest.max(if z.is_finite() {
                z.abs()
            } else {
                f64::INFINITY
            });
        }
    }
    (largest, 3 * mean.pixels.len())
}

#[test]
fn a_point_light_over_a_plane_gives_the_inverse_square_law() {
    let scene = load_scene(scenes("point_over_plane.xml")).unwrap_or_else(|e| panic!("{e}"));
    let Some(DeltaLight::Point {
        position,
        intensity,
    }) = scene.lights.delta[0]
    else {
        panic!("{:?}", scene.lights.delta)
    };
    let rho = 0.5f32;
    let law = |power: i32| {
        move |x: Vec3| {
            let d = position - x;
            let dist = d.length();
            let cos = d.z / dist;
            rho / core::f32::consts::PI * intensity * cos / dist.powi(power)
        }
    };
    let expected = footprint_means(&scene, law(2));
    let wrong = footprint_means(&scene, law(1));
    for integrator in [IntegratorKind::Loop, IntegratorKind::Wavefront] {
        let settings = RenderSettings {
            strategy: Strategy::from_scene(&scene.render),
            spp: 256,
            seed: 9,
            integrator,
            ..RenderSettings::default()
        };
        assert_eq!(settings.strategy.max_depth, 2);
        let film = render(&scene, &settings).unwrap();
        assert_eq!(film.total_rejected(), 0);
        let (z, tests) = largest_z(&film, &expected);
        let (z_wrong, _) = largest_z(&film, &wrong);
        let threshold = sidak_two_sided_z_threshold(0.01, tests);
        println!(
            "{integrator:?}: largest |z| {z:.2} against ρ/π·I·cosθ/d², {z_wrong:.1} against \
             I/d (threshold {threshold:.2})"
        );
        assert!(z <= threshold, "|z| = {z} > {threshold}");
        assert!(
            z_wrong > threshold,
            "the I/d control passed: |z| = {z_wrong}"
        );
    }
}

/// `point.xml` at 8 × 6 pixels, direct light only, with `strategy`.
fn point_film(strategy: Strategy, spp: u32, seed: u64) -> Film {
    let mut scene = load_scene(scenes("point.xml")).unwrap_or_else(|e| panic!("{e}"));
    scene.camera = scene.camera.with_resolution([8, 6]).unwrap();
    let settings = RenderSettings {
        strategy: Strategy {
            max_depth: 2,
            ..strategy
        },
        integrator: IntegratorKind::Loop,
        spp,
        seed,
        ..RenderSettings::default()
    };
    let film = render(&scene, &settings).unwrap();
    assert_eq!(film.total_rejected(), 0);
    film
}

#[test]
fn power_and_uniform_picks_of_delta_and_area_lights_agree_with_sampling_every_light() {
    let scene = load_scene(scenes("point.xml")).unwrap();
    assert_eq!(scene.lights.len(), 3);
    assert_eq!(scene.lights.delta.iter().flatten().count(), 2);
    let reference = point_film(
        Strategy {
            light_select: LightSelection::All,
            ..Strategy::default()
        },
        4096,
        1,
    );
    let cases = [
        (DirectLighting::MisBalance, LightSelection::Power),
        (DirectLighting::Light, LightSelection::Power),
        (DirectLighting::MisPower, LightSelection::Uniform),
    ];
    let level = sidak_level(0.01, cases.len());
    for (i, (direct, light_select)) in cases.into_iter().enumerate() {
        let strategy = Strategy {
            direct,
            light_select,
            ..Strategy::default()
        };
        let outcome = z_test_films(
            &point_film(strategy, 1024, 10 + i as u64),
            &reference,
            level,
        )
        .unwrap();
        println!("{}: {outcome:?}", strategy.label());
        assert!(
            outcome.pass_fraction() >= 0.99,
            "{}: {outcome:?}",
            strategy.label()
        );
    }
    let control = Strategy {
        fault: Fault::OmitPickProbability,
        ..Strategy::default()
    };
    let outcome = z_test_films(&point_film(control, 1024, 20), &reference, level).unwrap();
    println!("control {}: {outcome:?}", control.label());
    assert!(outcome.pass_fraction() < 0.99, "{outcome:?}");
}

/// One NEE sample of the point light over the plane, from a known hit: its density is the
/// pick probability (discrete) and its value f·cosθi·I/d²/pick with weight 1 under every
/// direct-lighting strategy (no MIS: no direction-sampled ray can hit a delta light). The
/// control, the same value with the balance weight against the BSDF's density, differs.
#[test]
fn a_delta_light_sample_has_the_pick_probability_as_density_and_weight_one() {
    use radiant_geometry::Ray;
    use radiant_render::shading::light_sampling::{LightSampleUniforms, sample_light};
    use radiant_render::shading::surface::surface_hit;
    let scene = load_scene(scenes("point_over_plane.xml")).unwrap();
    let Some(DeltaLight::Point {
        position,
        intensity,
    }) = scene.lights.delta[0]
    else {
        panic!()
    };
    let ray = Ray::new(Vec3::new(0.9, 0.4, 5.0), -Vec3::Z);
    let hit = scene.bvh.intersect(&ray).expect("the plane");
    let s = surface_hit(&scene, ray.direction, &hit);
    let d = position - s.p;
    let (dist, cos) = (d.length(), d.z / d.length());
    let f = 0.5 / core::f32::consts::PI;
    let u = LightSampleUniforms {
        select: 0.3,
        triangle: 0.6,
        point: Vec2::new(0.2, 0.7),
    };
    let pick = 0.25;
    let want = f * intensity * cos / (dist * dist) / pick as f32;
    for direct in [
        DirectLighting::Light,
        DirectLighting::MisBalance,
        DirectLighting::MisPower,
    ] {
        let strategy = Strategy {
            direct,
            ..Strategy::default()
        };
        let ls = sample_light(&scene, &strategy, &s, 0, pick, &u).expect("a sample");
        assert_eq!(ls.pdf, pick as f32, "{direct:?}");
        assert_eq!(ls.p, position);
        let rel = ((ls.contribution - want) / want).abs().max_element();
        assert!(rel < 1e-5, "{direct:?}: {} vs {want}", ls.contribution);
        // Control: the balance weight against the Lambertian density cosθ/π.
        let weighted = want * (pick as f32 / (pick as f32 + cos / core::f32::consts::PI));
        let rel = ((ls.contribution - weighted) / weighted)
            .abs()
            .max_element();
        assert!(rel > 0.1, "{direct:?}: the MIS-weighted control matched");
    }
}
