//! The furnace test: inside `scenes/furnace` (a closed diffuse sphere of albedo ρ = 0.8 that
//! emits Le = 1) the radiance is Le / (1 − ρ) = 5 everywhere. Every combination of direction ×
//! direct × light_select × rr with the loop and the wavefront integrators, and the recursive v0
//! estimator, must give an image mean within z_max standard errors of the exact value, and
//! within 1% of it.
//!
//! z_max is Šidák-corrected over the family of [`FAMILY`] = 134 distinct estimators, at a
//! family-wise level of 1%: each test is two-sided at α = 1 − 0.99^(1/134) = 7.5e-5, so
//! z_max = 3.96. (The sweep renders 144 combinations, but with one light the three light
//! selections give bit-identical films, which the sweep asserts: 48 distinct estimators; with
//! the 12 wavefront, 2 recursive v0 and 72 split-furnace combinations, 134.)
//!
//! The split furnace (`radiant_tests::split_furnace`) has three lights of unequal power (≈ 70 : 1)
//! and an exact value of 5, so uniform, power and all-light selection are different estimators
//! there; it runs every NEE combination with cosine and BSDF directions (72), at depth 60
//! without roulette and 1000 with it. Its negative control is NEE by power whose emission MIS weight uses the uniform
//! pick pmf (`Fault::UniformPickPmfInMis`).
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
use radiant_render::compare::sidak_two_sided_z_threshold;
use radiant_render::render::{RenderSettings, render};
use radiant_render::strategy::{
    DirectLighting, DirectionSampling, Fault, LightSelection, RouletteChoice, Strategy,
};
use radiant_scene::{Scene, load_scene};
use radiant_tests::furnace_mean::{film_mean_and_error, mean_and_error};
use radiant_tests::split_furnace::{EXACT, split_furnace};
use radiant_tests::strategies::{ALL_DIRECT, LIGHT_SAMPLING_DIRECT, combinations};
use std::collections::HashMap;
use std::path::Path;

const RHO: f64 = 0.8;
const SPP: u32 = 16;
const UNIFORM_SPP: u32 = 128;
const DEPTH_WITHOUT_ROULETTE: u32 = 60;
const UNIFORM_DEPTH: u32 = 12;
/// Distinct estimators tested against the exact value (see the module docs).
const FAMILY: usize = 48 + 12 + 2 + 72;

/// The per-test bound on |mean − exact| / se: Šidák over [`FAMILY`] at 1% (3.96).
fn z_max() -> f64 {
    sidak_two_sided_z_threshold(0.01, FAMILY)
}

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
    check_against(
        exact(settings.strategy.max_depth),
        mean_and_error(scene, settings),
        settings,
    )
}

/// Whether (mean, se) is within z_max·se (floored at f32 rounding) and 1% of `truth`.
fn check_against(
    truth: f64,
    (mean, se): (f64, f64),
    settings: &RenderSettings,
) -> Result<(), String> {
    let label = format!(
        "{} {}",
        settings.integrator.name(),
        settings.strategy.label()
    );
    if (mean - truth).abs() > (z_max() * se).max(1e-5 * truth)
        || (mean - truth).abs() > 0.01 * truth
    {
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
    // With one light every light selection is the same estimator: the films must be
    // bit-identical (what lets the family count them once).
    let mut by_estimator: HashMap<String, Vec<u64>> = HashMap::new();
    for &combination in strategies {
        let max_depth = max_depth(base, combination.direction, combination.rr);
        let strategy = Strategy {
            max_depth,
            ..combination
        };
        let settings = settings(strategy, integrator);
        let film = render(scene, &settings).unwrap();
        assert_eq!(film.total_rejected(), 0, "{settings:?}");
        let bits: Vec<u64> = film
            .sums()
            .iter()
            .chain(film.sums_of_squares())
            .flat_map(|v| v.to_array().map(f64::to_bits))
            .collect();
        let key = Strategy {
            light_select: LightSelection::Uniform,
            ..strategy
        }
        .label();
        if let Some(other) = by_estimator.insert(key, bits.clone()) {
            assert!(
                other == bits,
                "{}: light selections differ",
                strategy.label()
            );
        }
        if let Err(e) = check_against(exact(max_depth), film_mean_and_error(&film), &settings) {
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
            (mean - truth).abs() > z_max() * se,
            "{}: {mean} ± {se} should differ from {truth}",
            integrator.name()
        );
    }
}

/// The split furnace's combinations: cosine and BSDF directions × every NEE variant × every
/// light selection × every roulette, at depth 60 without roulette and 1000 with it (see the
/// module docs).
fn split_combinations() -> Vec<Strategy> {
    combinations(Strategy::default(), &LIGHT_SAMPLING_DIRECT)
        .into_iter()
        .filter(|s| s.direction != DirectionSampling::Uniform)
        .map(|s| Strategy {
            max_depth: if s.rr == RouletteChoice::Off {
                DEPTH_WITHOUT_ROULETTE
            } else {
                1000
            },
            ..s
        })
        .collect()
}

fn split_settings(strategy: Strategy) -> RenderSettings {
    // Light sampling alone with a uniform pick among the unequal lights is the noisiest
    // estimator here (a standard error of 1.5% of the mean at 16 spp): it gets 32× the
    // samples, so that its error is well inside the 1% bound `check_against` also holds every
    // estimator to (at 16 spp a one-sigma draw already broke it).
    let noisy = strategy.direct == DirectLighting::Light
        && strategy.light_select == LightSelection::Uniform;
    RenderSettings {
        strategy,
        integrator: IntegratorKind::Loop,
        spp: if noisy { 32 * SPLIT_SPP } else { SPLIT_SPP },
        seed: 5,
        ..RenderSettings::default()
    }
}

const SPLIT_SPP: u32 = 16;
const SPLIT_RESOLUTION: [u32; 2] = [16, 16];

/// Lights of unequal power: every NEE estimator gives 5, and the light selections differ.
#[test]
fn several_unequal_lights_give_five() {
    let scene = split_furnace(SPLIT_RESOLUTION);
    let strategies = split_combinations();
    assert_eq!(strategies.len(), 72);
    let mut failures = Vec::new();
    let mut means: HashMap<String, Vec<f64>> = HashMap::new();
    let mut largest = 0.0f64;
    for strategy in strategies {
        let settings = split_settings(strategy);
        let (mean, se) = mean_and_error(&scene, &settings);
        let key = Strategy {
            light_select: LightSelection::Uniform,
            ..strategy
        }
        .label();
        means.entry(key).or_default().push(mean);
        largest = largest.max((mean - EXACT).abs() / se);
        if let Err(e) = check_against(EXACT, (mean, se), &settings) {
            failures.push(e);
        }
    }
    println!("largest |z| {largest:.2} of z_max {:.2}", z_max());
    // The selections are different estimators here (unlike the one-light furnace).
    for (label, m) in &means {
        assert!(
            m[0] != m[1] && m[1] != m[2] && m[0] != m[2],
            "{label}: {m:?}"
        );
    }
    assert!(
        failures.is_empty(),
        "{} of 72 failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// Negative control: NEE by power whose emission MIS weight takes the pick pmf as uniform
/// (`Fault::UniformPickPmfInMis`); the weights of the bright light then sum to more than 1 and
/// those of the dim ones to less, and the same check rejects it, with either heuristic.
#[test]
fn uniform_pick_pmf_in_mis_is_rejected_in_the_split_furnace() {
    let scene = split_furnace(SPLIT_RESOLUTION);
    for direct in [DirectLighting::MisBalance, DirectLighting::MisPower] {
        let settings = split_settings(Strategy {
            direct,
            light_select: LightSelection::Power,
            max_depth: 1000,
            fault: Fault::UniformPickPmfInMis,
            ..Strategy::default()
        });
        let (mean, se) = mean_and_error(&scene, &settings);
        println!(
            "{direct:?} with the fault: {mean:.5} ± {se:.5} (z = {:.1})",
            (mean - EXACT) / se
        );
        assert!(
            check_against(EXACT, (mean, se), &settings).is_err(),
            "{direct:?}: {mean} ± {se} should differ from {EXACT}"
        );
    }
}
