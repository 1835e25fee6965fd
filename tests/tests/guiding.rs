//! Path guiding (issue #17, Müller, Gross and Novák 2017) in the loop integrator: the guided
//! estimator is unbiased, and its image does not depend on the thread count.
//!
//! - The furnace (Le / (1 − ρ) = 5 everywhere) and the split furnace (three lights of unequal
//!   power, exact 5) with guiding on, roulette off at depth d (exact 5 · (1 − 0.8^d)): every tested strategy's image mean within z_max standard
//!   errors and 1% of 5, z_max Šidák-corrected over the [`FURNACE_FAMILY`] estimators at a
//!   family-wise 1%. Roulette is off: the guided bounce weight
//!   w = (ρ/π)cosθ / (α/(4π) + (1−α)cosθ/π) of a uniform guide (the furnace's, whose incident
//!   radiance is the same everywhere) has E[w²] = ρ²(1 + ln5/4) = 0.90 per bounce, which
//!   reflectance roulette (q = 0.8) would raise to 1.12: a second moment growing with depth,
//!   as for uniform hemisphere sampling in `tests/furnace.rs`.
//! - Bitterli's Cornell box (Mitsuba XML, ../shared): the guided image against an unguided one
//!   of the same scene, z-tests of 16 block means and the image mean per channel (51 tests,
//!   Šidák at 1%, box filter so that pixels are independent), and the guided image mean within
//!   1% of Mitsuba's reference.
//! - Negative control for both: an estimator that samples the guide mixture but divides by the
//!   guide's density alone (`Fault::GuidePdfOnly`) fails the same tests.
//! - The same film and tree for 1 and 2 threads with one seed (another seed differs); the
//!   wavefront integrator with guiding on renders by the loop, the same bits.

use glam::DVec3;
use radiant_render::compare::sidak_two_sided_z_threshold;
use radiant_render::film::Film;
use radiant_render::guiding::GuidingConfig;
use radiant_render::output::exr::read_exr;
use radiant_render::render::{RenderSettings, render_guided};
use radiant_render::strategy::{
    DirectLighting, DirectionSampling, Fault, Guiding, LightSelection, PixelFilter, RouletteChoice,
    Strategy,
};
use radiant_render::training::TrainedGuide;
use radiant_render::{IntegratorKind, render};
use radiant_scene::{Scene, load_scene};
use radiant_tests::furnace_mean::film_mean_and_error;
use radiant_tests::split_furnace::{EXACT, split_furnace};
use std::path::{Path, PathBuf};

/// The shared data folder: `$RADIANT_SHARED`, else `../shared` beside the repository.
fn shared(file: &str) -> PathBuf {
    std::env::var_os("RADIANT_SHARED")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared"))
        .join(file)
}

fn guided(strategy: Strategy) -> Strategy {
    Strategy {
        guiding: Guiding::SdTree,
        ..strategy
    }
}

fn render_with_guide(scene: &Scene, settings: &RenderSettings) -> (Film, Option<TrainedGuide>) {
    render_guided(scene, settings, settings.spp, GuidingConfig::default()).unwrap()
}

// ---------------------------------------------------------------------------------------------
// Furnaces

/// Guided estimators the furnace tests check against the exact value: 8 in the furnace, 4 in
/// the split furnace.
const FURNACE_FAMILY: usize = 9;
/// Maximum depth of the furnace tests, without roulette: the exact value is then
/// 5 · (1 − 0.8^d) (and so for the split furnace, whose lights also total Le = 1 at ρ = 0.8).
const FURNACE_DEPTH: u32 = 30;
/// Maximum depth with uniform directions.
const UNIFORM_DEPTH: u32 = 12;
/// Samples per pixel of the furnace images (and the training budget).
const FURNACE_SPP: u32 = 64;
/// The spatial split threshold of the furnace tests: low, so that the few records of these
/// small images split the tree (one leaf over the whole sphere would see every normal and
/// learn a guide uniform over the sphere, half of whose samples point into the surface).
const FURNACE_SPLIT: f64 = 1000.0;

fn z_max() -> f64 {
    sidak_two_sided_z_threshold(0.01, FURNACE_FAMILY)
}

fn furnace() -> Scene {
    let mut scene =
        load_scene(Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/furnace/scene.toml"))
            .unwrap();
    scene.camera = scene.camera.with_resolution([24, 24]).unwrap();
    scene
}

fn furnace_settings(strategy: Strategy, seed: u64) -> RenderSettings {
    RenderSettings {
        strategy: guided(strategy),
        integrator: IntegratorKind::Loop,
        spp: FURNACE_SPP,
        seed,
        ..RenderSettings::default()
    }
}

fn render_furnace(scene: &Scene, settings: &RenderSettings) -> (Film, TrainedGuide) {
    let config = GuidingConfig {
        spatial_threshold: FURNACE_SPLIT,
        ..GuidingConfig::default()
    };
    let (film, guide) = render_guided(scene, settings, settings.spp, config).unwrap();
    (film, guide.expect("guiding is on"))
}

/// `Err` with a description unless the film's mean is within z_max·se and 1% of `truth`.
fn check_mean(film: &Film, truth: f64, label: &str) -> Result<f64, String> {
    let (mean, se) = film_mean_and_error(film);
    let z = (mean - truth) / se;
    if !(z.abs() <= z_max()) || (mean - truth).abs() > 0.01 * truth {
        return Err(format!(
            "{label}: mean {mean:.5} ± {se:.5} (z {z:.2}), exact {truth:.5}"
        ));
    }
    Ok(z)
}

/// Every direct-lighting choice with BSDF directions (cosine sampling of the diffuse furnace
/// is the BSDF's own, the same estimator), roulette off at depth [`FURNACE_DEPTH`] (see the
/// module docs for why not roulette), and uniform directions with MIS.
fn furnace_strategies(base: Strategy) -> Vec<Strategy> {
    let mut out = Vec::new();
    for direct in [
        DirectLighting::None,
        DirectLighting::Light,
        DirectLighting::MisBalance,
        DirectLighting::MisPower,
    ] {
        out.push(Strategy {
            direct,
            rr: RouletteChoice::Off,
            max_depth: FURNACE_DEPTH,
            ..base
        });
    }
    // Uniform directions (no BSDF lobe to delegate to) at a smaller depth, as in
    // `tests/furnace.rs`.
    out.push(Strategy {
        direction: DirectionSampling::Uniform,
        direct: DirectLighting::MisPower,
        rr: RouletteChoice::Off,
        max_depth: UNIFORM_DEPTH,
        ..base
    });
    out
}

/// The furnace's exact value at a maximum of `max_depth` segments: 5 · (1 − 0.8^d).
fn furnace_exact(max_depth: u32) -> f64 {
    5.0 * (1.0 - 0.8f64.powi(max_depth as i32))
}

#[test]
fn guided_furnaces_give_five() {
    let scene = furnace();
    let base = Strategy::from_scene(&scene.render);
    let mut failures = Vec::new();
    let mut tested = 0;
    for strategy in furnace_strategies(base) {
        let settings = furnace_settings(strategy, 11);
        let (film, guide) = render_furnace(&scene, &settings);
        assert_eq!(guide.iterations.len(), 6, "1 + 2 + … + 32 spp of training");
        assert!(guide.tree.leaf_count() > 1);
        assert_eq!(film.total_rejected(), 0);
        tested += 1;
        let truth = furnace_exact(strategy.max_depth);
        match check_mean(&film, truth, &settings.strategy.label()) {
            Ok(z) => println!("{}: z {z:.2}", settings.strategy.label()),
            Err(e) => failures.push(e),
        }
    }
    let split = split_furnace([16, 16]);
    for (direct, light_select) in [
        (DirectLighting::MisBalance, LightSelection::Power),
        (DirectLighting::MisPower, LightSelection::Uniform),
        (DirectLighting::MisBalance, LightSelection::All),
        (DirectLighting::None, LightSelection::Power),
    ] {
        let strategy = Strategy {
            direct,
            light_select,
            rr: RouletteChoice::Off,
            max_depth: FURNACE_DEPTH,
            ..Strategy::default()
        };
        let settings = furnace_settings(strategy, 12);
        let (film, _) = render_furnace(&split, &settings);
        assert_eq!(film.total_rejected(), 0);
        tested += 1;
        let truth = EXACT / 5.0 * furnace_exact(FURNACE_DEPTH);
        match check_mean(
            &film,
            truth,
            &format!("split {}", settings.strategy.label()),
        ) {
            Ok(z) => println!("split {}: z {z:.2}", settings.strategy.label()),
            Err(e) => failures.push(e),
        }
    }
    assert_eq!(tested, FURNACE_FAMILY);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Negative control: dividing the mixture's sample by the guide's density alone is rejected
/// by the same check, in both furnaces.
#[test]
fn guide_pdf_alone_is_rejected_in_the_furnaces() {
    let strategy = Strategy {
        fault: Fault::GuidePdfOnly,
        ..furnace_strategies(Strategy::from_scene(&furnace().render))[2]
    };
    let (film, _) = render_furnace(&furnace(), &furnace_settings(strategy, 11));
    let result = check_mean(&film, furnace_exact(FURNACE_DEPTH), "furnace GuidePdfOnly");
    println!("{result:?}");
    assert!(result.is_err(), "{result:?}");
    let split = Strategy {
        fault: Fault::GuidePdfOnly,
        rr: RouletteChoice::Off,
        max_depth: FURNACE_DEPTH,
        ..Strategy::default()
    };
    let (film, _) = render_furnace(&split_furnace([16, 16]), &furnace_settings(split, 12));
    let result = check_mean(&film, furnace_exact(FURNACE_DEPTH), "split GuidePdfOnly");
    println!("{result:?}");
    assert!(result.is_err(), "{result:?}");
}

// ---------------------------------------------------------------------------------------------
// Cornell box

const CORNELL_SIZE: u32 = 64;
const BLOCKS: u32 = 4;
/// 16 blocks and the whole image, three channels each.
const CORNELL_TESTS: usize = 3 * (BLOCKS * BLOCKS) as usize + 3;

fn cornell() -> Scene {
    let path = shared("references/cornell-box/scene_v3.xml");
    let mut scene = load_scene(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    scene.camera = scene
        .camera
        .with_resolution([CORNELL_SIZE, CORNELL_SIZE])
        .unwrap();
    scene
}

fn cornell_settings(scene: &Scene, guiding: Guiding, fault: Fault, spp: u32) -> RenderSettings {
    RenderSettings {
        strategy: Strategy {
            guiding,
            fault,
            // Box: each sample in its own pixel, so pixel means are independent.
            pixel_filter: PixelFilter::Box,
            ..Strategy::from_scene(&scene.render)
        },
        integrator: IntegratorKind::Loop,
        spp,
        seed: match guiding {
            Guiding::Off => 1,
            Guiding::SdTree => 2,
        },
        ..RenderSettings::default()
    }
}

/// Per-channel mean and variance of the mean of the pixels (x, y) with `inside(x, y)`.
fn region(film: &Film, inside: impl Fn(u32, u32) -> bool) -> (DVec3, DVec3) {
    let (mut sum, mut var, mut n) = (DVec3::ZERO, DVec3::ZERO, 0.0);
    for y in 0..film.height() {
        for x in 0..film.width() {
            if inside(x, y) {
                sum += film.mean(x, y);
                var += film.variance_of_mean(x, y).expect("two samples or more");
                n += 1.0;
            }
        }
    }
    (sum / n, var / (n * n))
}

/// The largest |z| over the block and image means of `a` against `b`.
fn largest_region_z(a: &Film, b: &Film) -> f64 {
    let side = CORNELL_SIZE / BLOCKS;
    let mut regions: Vec<Box<dyn Fn(u32, u32) -> bool>> = vec![Box::new(|_, _| true)];
    for by in 0..BLOCKS {
        for bx in 0..BLOCKS {
            regions.push(Box::new(move |x, y| x / side == bx && y / side == by));
        }
    }
    assert_eq!(3 * regions.len(), CORNELL_TESTS);
    let mut largest = 0.0f64;
    for inside in &regions {
        let (ma, va) = region(a, inside);
        let (mb, vb) = region(b, inside);
        for c in 0..3 {
            let z = (ma[c] - mb[c]) / (va[c] + vb[c]).sqrt();
            largest = largest.max(if z.is_finite() {
                z.abs()
            } else {
                f64::INFINITY
            });
        }
    }
    largest
}

#[test]
fn guided_cornell_box_matches_the_unguided_image() {
    let scene = cornell();
    let z_max = sidak_two_sided_z_threshold(0.01, CORNELL_TESTS);
    let unguided = render(
        &scene,
        &cornell_settings(&scene, Guiding::Off, Fault::None, 256),
    )
    .unwrap();
    let settings = cornell_settings(&scene, Guiding::SdTree, Fault::None, 128);
    let (film, guide) = render_with_guide(&scene, &settings);
    let guide = guide.unwrap();
    println!("{}", guide.summary(0));
    assert!(guide.tree.leaf_count() > 1, "training split the scene");
    assert_eq!(film.total_rejected(), 0);
    let z = largest_region_z(&film, &unguided);
    println!("guided vs unguided: largest |z| {z:.2} of {z_max:.2}");

    let control = cornell_settings(&scene, Guiding::SdTree, Fault::GuidePdfOnly, 128);
    let (bad, _) = render_with_guide(&scene, &control);
    let z_bad = largest_region_z(&bad, &unguided);
    println!("GuidePdfOnly vs unguided: largest |z| {z_bad:.2}");

    // Against Mitsuba's reference (16384 spp, tent; the mean does not depend on the filter).
    let reference = read_exr(&shared("references/cornell-box/mitsuba-256.exr"))
        .unwrap()
        .0;
    let reference_mean = radiant_render::compare::image_mean(&reference);
    let ratio = film.image_mean().element_sum() / reference_mean.element_sum();
    println!("guided image mean / Mitsuba's: {ratio:.4}");

    assert!(z <= z_max, "guided image differs: |z| {z:.2} > {z_max:.2}");
    assert!(
        (ratio - 1.0).abs() < 0.01,
        "mean ratio to Mitsuba {ratio:.4}"
    );
    // The control fails the test if it fails either half of it: the region z-test, or the
    // mean against Mitsuba's. Dividing by p_guide alone, a BSDF-sampled direction the guide
    // gives a density near 0 weighs up to ~1e32: such a firefly inflates the region variances
    // enough to pass the z-test (|z| 2.5 with this seed) while the mean is off by 30 orders.
    let ratio_bad = bad.image_mean().element_sum() / reference_mean.element_sum();
    println!("GuidePdfOnly image mean / Mitsuba's: {ratio_bad:.4e}");
    assert!(
        z_bad > z_max || !((ratio_bad - 1.0).abs() < 0.01),
        "the GuidePdfOnly control passed: |z| {z_bad:.2}, mean ratio {ratio_bad:.4}"
    );
}

// ---------------------------------------------------------------------------------------------
// Determinism

fn film_bits(film: &Film) -> Vec<u64> {
    film.sums()
        .iter()
        .chain(film.sums_of_squares())
        .flat_map(|v| v.to_array().map(f64::to_bits))
        .collect()
}

#[test]
fn guided_images_are_the_same_for_any_thread_count() {
    let mut scene = cornell();
    scene.camera = scene.camera.with_resolution([40, 32]).unwrap();
    // A low split threshold so that this small render splits the tree.
    let config = GuidingConfig {
        spatial_threshold: 200.0,
        ..GuidingConfig::default()
    };
    let render_with_guide = |scene: &Scene, settings: &RenderSettings| {
        render_guided(scene, settings, settings.spp, config).unwrap()
    };
    let settings = |threads: usize, seed: u64, integrator| RenderSettings {
        strategy: guided(Strategy::from_scene(&scene.render)),
        integrator,
        spp: 8,
        seed,
        threads,
        ..RenderSettings::default()
    };
    let (one, tree_one) = render_with_guide(&scene, &settings(1, 5, IntegratorKind::Loop));
    let (two, tree_two) = render_with_guide(&scene, &settings(2, 5, IntegratorKind::Loop));
    let (tree_one, tree_two) = (tree_one.unwrap().tree, tree_two.unwrap().tree);
    assert!(tree_one.leaf_count() > 1);
    assert_eq!(tree_one, tree_two);
    assert!(film_bits(&one) == film_bits(&two), "1 and 2 threads differ");
    // The wavefront has no guided form: it renders by the loop, the same bits.
    let (wave, _) = render_with_guide(&scene, &settings(2, 5, IntegratorKind::Wavefront));
    assert!(film_bits(&wave) == film_bits(&one), "wavefront differs");
    // The comparisons can fail: another seed, another image and tree.
    let (other, tree_other) = render_with_guide(&scene, &settings(2, 6, IntegratorKind::Loop));
    assert!(film_bits(&other) != film_bits(&one));
    assert_ne!(tree_other.unwrap().tree, tree_one);
    // And guiding changes the image (the guided estimator ran).
    let unguided = render(
        &scene,
        &RenderSettings {
            strategy: Strategy::from_scene(&scene.render),
            ..settings(2, 5, IntegratorKind::Loop)
        },
    )
    .unwrap();
    assert!(film_bits(&unguided) != film_bits(&one));
}
