//! The furnace test: inside `scenes/furnace` (a closed diffuse sphere of albedo ρ = 0.8 that
//! emits Le = 1) the radiance is Le / (1 − ρ) = 5 everywhere. Every combination of direction ×
//! direct × light_select × rr with the loop and the wavefront integrators, and the recursive v0
//! estimator, must give an image mean within 3 standard errors of the exact value, and within 1%
//! of it.
//!
//! With roulette off, paths end only at the maximum depth d, whose exact value is the truncated
//! sum 5 · (1 − ρ^d); the test uses d = 60, where that differs from 5 by 8e-6. Each mean is
//! compared with the exact value for its own maximum depth.
//!
//! Uniform hemisphere sampling needs a smaller depth and more samples: its bounce weight
//! w = 2π · (ρ/π) · cos θ = 1.6 cos θ has E[w²] = 0.853, and with reflectance roulette
//! (q = 0.8) the second moment grows by E[w²]/q = 1.067 per bounce, so the variance diverges as
//! the depth grows, and the throughput is log-normal-like: most paths carry far less than the
//! mean and rare ones far more, so sample means fall low. (At d = 30 the three NEE variants with
//! reflectance roulette all came out 2.2σ and 1.2% low, and none of the well-behaved estimators
//! did.) The uniform combinations therefore run at d = 12, where the tail is mild; their exact
//! value is 5 · (1 − 0.8^12) = 4.6565, and they are compared with it.
//!
//! The image is rendered at 32 × 32 pixels (the furnace is the same everywhere). Estimators whose
//! every path has the same value (cosine or BSDF sampling without NEE or roulette) have zero
//! variance; for them the 3σ bound is floored at 1e-5 relative, f32 rounding.

use radiant_render::IntegratorKind;
use radiant_render::render::RenderSettings;
use radiant_render::strategy::{DirectionSampling, RouletteChoice, Strategy};
use radiant_scene::{Scene, load_scene};
use radiant_tests::furnace_mean::mean_and_error;
use radiant_tests::strategies::{ALL_DIRECT, combinations};
use std::path::Path;

const RHO: f64 = 0.8;
const SPP: u32 = 16;
const UNIFORM_SPP: u32 = 128;
const DEPTH_WITHOUT_ROULETTE: u32 = 60;
const UNIFORM_DEPTH: u32 = 12;

fn furnace() -> Scene {
    let mut scene =
        load_scene(Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/furnace/scene.toml"))
            .unwrap();
    scene.camera = scene.camera.with_resolution([32, 32]).unwrap();
    scene
}

/// The exact pixel value for a maximum of `max_depth` segments.
fn exact(max_depth: u32) -> f64 {
    (1.0 - RHO.powi(max_depth as i32)) / (1.0 - RHO)
}

fn check(scene: &Scene, settings: &RenderSettings) -> Result<(), String> {
    let truth = exact(settings.strategy.max_depth);
    let (mean, se) = mean_and_error(scene, settings);
    let label = format!(
        "{} {}",
        settings.integrator.name(),
        settings.strategy.label()
    );
    if (mean - truth).abs() > (3.0 * se).max(1e-5 * truth) || (mean - truth).abs() > 0.01 * truth {
        return Err(format!(
            "{label}: mean {mean:.5} ± {se:.5}, exact {truth:.5}"
        ));
    }
    Ok(())
}

fn settings(strategy: Strategy, integrator: IntegratorKind) -> RenderSettings {
    let spp = if strategy.direction == DirectionSampling::Uniform {
        UNIFORM_SPP
    } else {
        SPP
    };
    RenderSettings {
        strategy,
        integrator,
        spp,
        seed: 3,
        ..RenderSettings::default()
    }
}

/// The maximum depth a combination runs at (see the module docs).
fn max_depth(base: &Strategy, direction: DirectionSampling, rr: RouletteChoice) -> u32 {
    match (direction, rr) {
        (DirectionSampling::Uniform, _) => UNIFORM_DEPTH,
        (_, RouletteChoice::Off) => DEPTH_WITHOUT_ROULETTE,
        _ => base.max_depth,
    }
}

#[test]
fn every_strategy_gives_five() {
    let scene = furnace();
    let base = Strategy::from_scene(&scene.render);
    let strategies = combinations(base, &ALL_DIRECT);
    let failures = sweep(&scene, &base, &strategies, IntegratorKind::Loop);
    assert!(
        failures.is_empty(),
        "{} of 144 failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// The wavefront integrator over twelve combinations that take every value of every field
/// (direction `i % 3`, direct `i % 4`, light selection `i / 4`, roulette `i / 3`). It is tested
/// bit-identical to the loop for all 144 in `tests/wavefront.rs`; here it meets the exact
/// answer on its own.
#[test]
fn covering_strategies_give_five_with_the_wavefront() {
    let scene = furnace();
    let base = Strategy::from_scene(&scene.render);
    let all = combinations(base, &ALL_DIRECT);
    let subset: Vec<Strategy> = (0..12)
        .map(|i| {
            let index = (i % 3) * 48 + (i % 4) * 12 + (i / 4) * 4 + i / 3;
            all[index]
        })
        .collect();
    let failures = sweep(&scene, &base, &subset, IntegratorKind::Wavefront);
    assert!(
        failures.is_empty(),
        "{} of 12 failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// Checks each combination at its own maximum depth; returns the failures.
fn sweep(
    scene: &Scene,
    base: &Strategy,
    strategies: &[Strategy],
    integrator: IntegratorKind,
) -> Vec<String> {
    let mut failures = Vec::new();
    for &combination in strategies {
        let max_depth = max_depth(base, combination.direction, combination.rr);
        let strategy = Strategy {
            max_depth,
            ..combination
        };
        if let Err(e) = check(scene, &settings(strategy, integrator)) {
            failures.push(e);
        }
    }
    failures
}

#[test]
fn recursive_v0_gives_five() {
    let scene = furnace();
    let base = Strategy::from_scene(&scene.render);
    for rr in [RouletteChoice::Off, RouletteChoice::Reflectance] {
        let strategy = Strategy {
            rr,
            max_depth: UNIFORM_DEPTH,
            direction: DirectionSampling::Uniform,
            ..base
        };
        check(&scene, &settings(strategy, IntegratorKind::RecursiveV0)).unwrap();
    }
}

/// Negative control: paths cut at 8 segments with no roulette compensation (the biased
/// truncation the lecture warns of, exact value 5 · (1 − 0.8^8) = 4.16) fail the same check
/// against 5, with either integrator.
#[test]
fn a_biased_estimator_is_rejected() {
    let scene = furnace();
    let strategy = Strategy {
        rr: RouletteChoice::Off,
        max_depth: 8,
        ..Strategy::from_scene(&scene.render)
    };
    for integrator in [IntegratorKind::Loop, IntegratorKind::Wavefront] {
        let settings = settings(strategy, integrator);
        let (mean, se) = mean_and_error(&scene, &settings);
        let truth = exact(DEPTH_WITHOUT_ROULETTE);
        assert!(
            (mean - truth).abs() > 3.0 * se,
            "{}: {mean} ± {se} should differ from {truth}",
            integrator.name()
        );
    }
}
