//! Every unbiased strategy agrees with the default one, pixel by pixel: a z-test of each film
//! against a high-spp film of the default strategy, z = (mean − reference) / sqrt(var + var_ref)
//! with both films' variance estimates, must pass for at least 99% of pixel-channels. On
//! `cornell-box` every combination is tested; on `veach-mis` every one with `direct` ≠ none. A
//! negative control, a light pdf without the pick probability, is rejected by the same test.
//!
//! # Multiple testing
//! The Šidák correction covers every pixel-channel of every film a test makes (α = 0.01 for
//! the whole test): a per-film correction would let a 144-film test fail by chance with
//! probability 1 − 0.99^144 = 76% as soon as one failing channel breaks the 99% rule, which it
//! does on images of a few dozen channels.
//!
//! # Why the images are tiny and the sample counts large
//! A per-pixel z-test is valid only where each pixel mean is near-normal, and path-tracing
//! estimators are right-skewed: rare paths carry much of a dark pixel's value. A film that saw
//! too few of them has a low mean *and* a low variance estimate, so |z| is huge (measured on the
//! Cornell box at 16 × 16 pixels: BSDF-only sampling at 4096 spp left pixel-channels with no
//! hit at all, zero variance and |z| = 40, against image means that agreed; and at 32768 spp
//! every combination agreed within |z| ≤ 2.9). The skewness of the z statistic falls as
//! γ/√n, with γ the per-sample skewness of a pixel, so the cure is more samples per pixel and
//! pixels that each average a larger part of the image (diluting the rare paths of its dark
//! parts). Batch means do not help: the t statistic of K batch means of b samples each has the
//! same skewness, −2γ/√(Kb), as that of the Kb samples, with fewer degrees of freedom.
//!
//! - `cornell-box`: 4 × 4 pixels, 8 segments (every strategy estimates the same truncated image;
//!   roulette-free paths need a finite depth), BSDF-only sampling at 16384 spp and the others
//!   at 4096, against 131072 spp of the default strategy. Measured: the largest |z| over all 144
//!   films was 4.50 (threshold 4.8).
//! - `veach-mis`: light sampling of the large spheres reflected in the near-mirror plates
//!   (α = 0.02 and 0.005) is Veach's own worst case: a light sample falls in the lobe with
//!   probability ~10⁻⁴, so a pixel there needs ~10⁵ samples before its mean is near-normal
//!   (measured: |z| up to 64 at 16384 spp on 8 × 4 pixels, the light-only films missing 90% of the
//!   reflection). Uniform and cosine direction sampling give MIS the same weakness there, and the
//!   smallest light seen directly covers ~10⁻³ of a pixel. The agreement tests therefore frame
//!   the two rough plates (α = 0.1 and 0.05), where every light-sampling strategy is
//!   well-behaved, at 5 × 2 pixels; the smooth plates are what `tests/tests/veach.rs` measures,
//!   by relMSE against a reference. The direct-light image (2 segments), which is what the
//!   light-sampling techniques and their MIS weights decide, is tested for every combination
//!   with direct ≠ none, and the full-depth image for every BSDF-sampled one, at 16384 spp
//!   against 262144. Measured: largest |z| 4.23 over the 108 direct-light films (threshold
//!   4.66) and 3.81 over the 36 full-depth ones; the negative control passes 10% of its
//!   pixel-channels, |z| up to 24.
//! - `veach-mis`, the whole image at 8 × 4 pixels and full depth (8 segments): the 24
//!   combinations of BSDF direction sampling with MIS (balance or power) × light_select × rr,
//!   which are well-behaved everywhere, the smooth plates included, at 16384 spp against
//!   262144. Measured: largest |z| 3.15 (threshold 4.48); the negative control passes 22% of
//!   its pixel-channels, |z| up to 171. On the whole image the uniform and cosine MIS films fail
//!   (|z| 5–24 on the smooth plates, where neither of their techniques finds the reflection of
//!   the large lights often enough), which is why they are tested on the rough plates only.
//!
//! # An independent reference
//! Every reference above is Radiant's own render, so a bug that all strategies share (in a
//! BSDF, the emission, the geometry) cancels. `every_strategy_agrees_with_mitsuba_on_the_cornell_box`
//! holds the NEE strategies and BSDF-only sampling against Mitsuba 3.9.1's converged render of
//! Bitterli's Cornell box (../shared/references/cornell-box/mitsuba-256.exr, 16384 spp),
//! reproduced by tests/scenes/mitsuba-cornell, at 8 × 8 pixels, each the mean of a 32 × 32
//! block of the reference (box filter here; the reference's one-pixel tent moves a sliver of
//! energy across block edges, far inside the noise). Its negative control is a bug every
//! strategy would share: the light's Le 5% high, which the self-referenced tests cannot see.
//! The self-referenced Cornell test gets a control too: paths cut at 4 of the 8 segments.
//!
//! The tests take about 120 s of CPU time (about 65 s on two otherwise idle cores).

use glam::Vec3;
use radiant_render::compare::{sidak_level, z_test_against_reference, z_test_films};
use radiant_render::film::Film;
use radiant_render::output::RgbImage;
use radiant_render::output::exr::read_exr;
use radiant_render::pixel_filter::PixelFilter;
use radiant_render::strategy::{DirectLighting, DirectionSampling, Fault, SamplerKind, Strategy};
use radiant_scene::camera::{Camera, FovAxis};
use radiant_scene::{Scene, load_scene};
use radiant_tests::films::film_of as film;
use radiant_tests::strategies::{ALL_DIRECT, LIGHT_SAMPLING_DIRECT, combinations};
use std::path::Path;

const MIN_PASS_FRACTION: f64 = 0.99;
/// The family-wise level of each test (over every pixel-channel of every film it checks).
const ALPHA: f64 = 0.01;

fn scene(name: &str, resolution: [u32; 2]) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../scenes/{name}/scene.toml"));
    let mut scene = load_scene(path).unwrap();
    scene.camera = scene.camera.with_resolution(resolution).unwrap();
    scene
}

/// `veach-mis` seen through a camera at the scene's own position that frames the two rough
/// plates (α = 0.1 and 0.05) at 5 × 2 pixels (see the module docs).
fn veach_rough_plates() -> Scene {
    let mut scene = scene("veach-mis", [5, 2]);
    scene.camera = Camera::new(
        scene.camera.position,
        Vec3::new(0.0, -1.45, 0.6),
        Vec3::Y,
        34.0,
        FovAxis::X,
        [5, 2],
    )
    .unwrap();
    scene
}

/// Whether `test` agrees with `reference`: at most 1% of its pixel-channels beyond the Šidák
/// threshold of a family of `films` films at level [`ALPHA`]. Err describes the disagreement.
fn agrees(test: &Film, reference: &Film, films: usize) -> Result<(), String> {
    // Šidák over films × channels: each film's own Šidák correction at α_film = 1 − (1 − α)^(1/films).
    let outcome = z_test_films(test, reference, sidak_level(ALPHA, films)).unwrap();
    if outcome.pass_fraction() >= MIN_PASS_FRACTION {
        Ok(())
    } else {
        Err(format!(
            "{:.4} passed, max |z| {:.1} (threshold {:.2})",
            outcome.pass_fraction(),
            outcome.max_abs_z,
            outcome.z_threshold
        ))
    }
}

/// Tests each strategy against `reference`; returns the failures as messages.
fn disagreements(
    scene: &Scene,
    reference: &Film,
    strategies: &[Strategy],
    spp: impl Fn(&Strategy) -> u32,
) -> Vec<String> {
    let mut failures = Vec::new();
    let mut largest = (0.0f64, String::new());
    for (i, &strategy) in strategies.iter().enumerate() {
        let f = film(scene, strategy, spp(&strategy), 1000 + i as u64);
        if let Err(e) = agrees(&f, reference, strategies.len()) {
            failures.push(format!("{}: {e}", strategy.label()));
        }
        let z = z_test_films(&f, reference, ALPHA).unwrap().max_abs_z;
        if z > largest.0 {
            largest = (z, strategy.label());
        }
    }
    eprintln!(
        "{} films: largest |z| {:.2} ({})",
        strategies.len(),
        largest.0,
        largest.1
    );
    failures
}

/// Fails with every disagreement listed, if there is any.
fn assert_all_agree(failures: &[String], total: usize) {
    assert!(
        failures.is_empty(),
        "{} of {total} disagree:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// The scene's strategy at `max_depth`, with independent numbers: the z-tests read each
/// film's per-pixel variance as the variance of its mean, which holds for independent samples
/// only (Sobol points make it an overestimate, and the test's calibration above is theirs).
fn base(scene: &Scene, max_depth: u32) -> Strategy {
    Strategy {
        max_depth,
        sampler: SamplerKind::Independent,
        ..Strategy::from_scene(&scene.render)
    }
}

#[test]
fn every_strategy_agrees_on_the_cornell_box() {
    let scene = scene("cornell-box", [4, 4]);
    let base = base(&scene, 8);
    let reference = film(&scene, base, 131_072, 1);
    let strategies = combinations(base, &ALL_DIRECT);
    let failures = disagreements(&scene, &reference, &strategies, |s| {
        if s.direct == DirectLighting::None {
            16_384
        } else {
            4096
        }
    });
    assert_all_agree(&failures, strategies.len());
    // Negative control: paths cut at 4 segments (without compensation) are another image.
    let truncated = Strategy {
        max_depth: 4,
        ..base
    };
    let outcome = agrees(
        &film(&scene, truncated, 4096, 7),
        &reference,
        strategies.len(),
    );
    eprintln!("negative control (4 segments): {outcome:?}");
    assert!(outcome.is_err(), "the truncated paths passed");
}

/// Mitsuba's 256 × 256 reference averaged over `block` × `block` pixels.
fn mitsuba_cornell_reference(block: u32) -> RgbImage {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/references/cornell-box/mitsuba-256.exr");
    let full = read_exr(&path).unwrap_or_else(|e| panic!("{e}")).0;
    let (w, h) = (full.width / block, full.height / block);
    let mut out = RgbImage::new(w, h);
    for y in 0..h {
        for x in 0..w {
            let mut sum = Vec3::ZERO;
            for dy in 0..block {
                for dx in 0..block {
                    sum += full.pixels[((y * block + dy) * full.width + x * block + dx) as usize];
                }
            }
            out.pixels[(y * w + x) as usize] = sum / (block * block) as f32;
        }
    }
    out
}

#[test]
fn every_strategy_agrees_with_mitsuba_on_the_cornell_box() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/mitsuba-cornell/scene.toml");
    let mut scene = load_scene(path).unwrap_or_else(|e| panic!("{e}"));
    scene.camera = scene.camera.with_resolution([8, 8]).unwrap();
    let reference = mitsuba_cornell_reference(32);
    let base = Strategy {
        pixel_filter: PixelFilter::Box,
        ..Strategy::from_scene(&scene.render)
    };
    let mut strategies: Vec<Strategy> = [DirectionSampling::Cosine, DirectionSampling::Bsdf]
        .into_iter()
        .flat_map(|direction| {
            LIGHT_SAMPLING_DIRECT.map(|direct| Strategy {
                direction,
                direct,
                ..base
            })
        })
        .collect();
    strategies.push(Strategy {
        direct: DirectLighting::None,
        ..base
    });
    let level = sidak_level(ALPHA, strategies.len());
    let check = |scene: &Scene, strategy: Strategy, seed: u64| {
        let spp = if strategy.direct == DirectLighting::None {
            16_384
        } else {
            4096
        };
        let f = film(scene, strategy, spp, seed);
        z_test_against_reference(&f, &reference, level).unwrap()
    };
    let mut failures = Vec::new();
    for (i, &strategy) in strategies.iter().enumerate() {
        let outcome = check(&scene, strategy, 2000 + i as u64);
        eprintln!("{}: {outcome:?}", strategy.label());
        if outcome.pass_fraction() < MIN_PASS_FRACTION {
            failures.push(format!("{}: {outcome:?}", strategy.label()));
        }
    }
    assert_all_agree(&failures, strategies.len());
    // Negative control: Le 5% high, as a bug every strategy shares would make it.
    let mut brighter = scene;
    brighter.lights.radiance[0] *= 1.05;
    let outcome = check(&brighter, base, 7);
    eprintln!("negative control (Le × 1.05): {outcome:?}");
    assert!(outcome.pass_fraction() < MIN_PASS_FRACTION, "{outcome:?}");
}

#[test]
fn every_strategy_with_light_sampling_agrees_on_veach_mis_direct_light() {
    let scene = veach_rough_plates();
    let base = base(&scene, 2);
    let reference = film(&scene, base, VEACH_REFERENCE_SPP, 1);
    let strategies = combinations(base, &LIGHT_SAMPLING_DIRECT);
    let failures = disagreements(&scene, &reference, &strategies, |_| VEACH_SPP);
    assert_all_agree(&failures, strategies.len());
}

#[test]
fn every_bsdf_sampled_strategy_with_light_sampling_agrees_on_veach_mis() {
    let scene = veach_rough_plates();
    let base = base(&scene, 8);
    let reference = film(&scene, base, VEACH_REFERENCE_SPP, 1);
    let strategies: Vec<Strategy> = combinations(base, &LIGHT_SAMPLING_DIRECT)
        .into_iter()
        .filter(|s| s.direction == DirectionSampling::Bsdf)
        .collect();
    let failures = disagreements(&scene, &reference, &strategies, |_| VEACH_SPP);
    assert_all_agree(&failures, strategies.len());
}

/// The whole veach-mis image at 8 × 4 pixels, full depth, for every strategy that combines
/// BSDF sampling with light sampling by MIS (the combinations that are well-behaved everywhere,
/// the smooth plates included; see the module docs for the others).
/// The negative control (the light pdf without the pick probability) is rejected there too,
/// as one film of that family.
#[test]
fn every_mis_strategy_with_bsdf_sampling_agrees_on_the_whole_veach_mis_image() {
    let scene = scene("veach-mis", [8, 4]);
    let base = base(&scene, 8);
    let reference = film(&scene, base, VEACH_REFERENCE_SPP, 1);
    let strategies: Vec<Strategy> = combinations(base, &LIGHT_SAMPLING_DIRECT)
        .into_iter()
        .filter(|s| s.direction == DirectionSampling::Bsdf && s.direct != DirectLighting::Light)
        .collect();
    let failures = disagreements(&scene, &reference, &strategies, |_| VEACH_SPP);
    assert_all_agree(&failures, strategies.len());
    let faulty = Strategy {
        fault: Fault::OmitPickProbability,
        ..base
    };
    let outcome = agrees(
        &film(&scene, faulty, VEACH_SPP, 7),
        &reference,
        strategies.len(),
    );
    eprintln!("negative control: {outcome:?}");
    assert!(outcome.is_err(), "the faulty light pdf passed");
}

/// Samples per pixel of the veach-mis films and of their reference.
const VEACH_SPP: u32 = 16_384;
const VEACH_REFERENCE_SPP: u32 = 262_144;

/// Negative control: leaving the pick probability out of the light pdf (four lights, so the
/// light technique's weight is off by 4) is caught by the same check, as one film among the
/// 108 of the direct-light test.
#[test]
fn a_light_pdf_without_the_pick_probability_is_rejected() {
    let scene = veach_rough_plates();
    let base = base(&scene, 2);
    let reference = film(&scene, base, VEACH_REFERENCE_SPP, 1);
    let faulty = Strategy {
        fault: Fault::OmitPickProbability,
        ..base
    };
    let films = combinations(base, &LIGHT_SAMPLING_DIRECT).len();
    let f = film(&scene, faulty, VEACH_SPP, 7);
    let outcome = agrees(&f, &reference, films);
    eprintln!("negative control: {outcome:?}");
    assert!(outcome.is_err());
}
