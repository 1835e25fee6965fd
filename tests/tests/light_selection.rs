//! Light selection on `many-lights`: frequencies sampled by power pass χ² against Φ, and the
//! pmf a sample reports is exactly `selection_pmf`. A negative control (frequencies checked
//! against uniform selection) is rejected by the same test.
//!
//! The scene is also rendered: NEE by power (alone and with MIS, balance and power) and by
//! uniform picks are z-tested pixel by pixel against the `All` estimator, which samples every
//! light at every vertex and so never reads a pick pmf, at 4× the samples. The direct-light
//! image (2 segments) is what the pick pmf decides, and it is cheap enough for 4 × 3 pixels at
//! 4096 spp (at 8 × 6 and 1024 spp the light-only film failed at |z| = 5.3: the skew of too few
//! samples that `tests/agreement.rs` describes). Measured: largest |z| 3.07 (threshold 3.98).
//! The negative control, NEE by power whose light pdf leaves out the pick probability
//! (`Fault::OmitPickProbability`), is rejected by the same test: 12 of 36 pixel-channels pass,
//! |z| up to 443.
//!
//! The uniform-pmf-in-MIS mix-up (`Fault::UniformPickPmfInMis`) is not the control here: the
//! lights are small, so a BSDF sample that hits one has a density far below the light
//! technique's and its MIS weight is near 0 with either pmf. Measured at 2048 spp it moved the
//! image mean by 0.5% where the standard error was 4.5% (and by 0.6% against 6.8% framing the
//! back wall under the nearest lights): its control would need ~10⁴ times the samples. The
//! split furnace (`tests/furnace.rs`, lights of powers ≈ 70 : 1 that fill the view) rejects it
//! at |z| = 23 and 37 against the exact value.

use radiant_render::compare::{ZTestOutcome, sidak_level, z_test_films};
use radiant_render::render::{RenderSettings, render};
use radiant_render::strategy::{DirectLighting, Fault, Strategy};
use radiant_render::{IntegratorKind, film::Film};
use radiant_sampling::sampler::{IndependentSampler, Sampler};
use radiant_sampling::testing::chi_square_counts;
use radiant_scene::load_scene;
use radiant_scene::render_defaults::LightSelection;
use std::path::Path;

const SAMPLES: usize = 2_000_000;

/// Observed pick counts under `mode`, from the fixed stream `seed`.
///
/// Each test draws its own stream. (The uniform case first shared stream 99 with the power case
/// and drew p = 0.0047 there: the α-level false alarm a correct sampler gives once in ~200
/// seeds; seeds 0–19 gave p from 0.06 to 0.96.)
fn frequencies(mode: LightSelection, seed: u64) -> (Vec<f64>, radiant_scene::LightTable) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/many-lights/scene.toml");
    let scene = load_scene(path).unwrap();
    let mut sampler = IndependentSampler::new(0, 0, seed);
    let mut observed = vec![0.0; scene.lights.len()];
    for _ in 0..SAMPLES {
        let (light, pmf) = scene.lights.select(mode, sampler.next_f64()).unwrap();
        assert_eq!(pmf, scene.lights.selection_pmf(mode, light));
        observed[light as usize] += 1.0;
    }
    (observed, scene.lights)
}

fn expected_from(weights: &[f64]) -> Vec<f64> {
    let total: f64 = weights.iter().sum();
    weights.iter().map(|w| w / total * SAMPLES as f64).collect()
}

#[test]
fn power_selection_follows_power() {
    let (observed, lights) = frequencies(LightSelection::Power, 99);
    let power: Vec<f64> = lights.power.iter().map(|&p| p as f64).collect();
    let outcome = chi_square_counts(&observed, &expected_from(&power));
    assert!(outcome.passes(0.01, 2), "{outcome}");
}

#[test]
fn uniform_selection_is_uniform_and_the_control_is_rejected() {
    let (observed, lights) = frequencies(LightSelection::Uniform, 7);
    let uniform = vec![1.0; lights.len()];
    let outcome = chi_square_counts(&observed, &expected_from(&uniform));
    assert!(outcome.passes(0.01, 2), "{outcome} {observed:?}");
    // Negative control: uniform picks are not power-distributed.
    let power: Vec<f64> = lights.power.iter().map(|&p| p as f64).collect();
    assert!(!chi_square_counts(&observed, &expected_from(&power)).passes(0.01, 2));
}

const RENDER_SPP: u32 = 4096;
const REFERENCE_SPP: u32 = 4 * RENDER_SPP;
/// Films z-tested in the family (four estimators), each at 1 − 0.99^(1/4) over its 36
/// pixel-channels (Šidák again inside `z_test_films`); the control is not counted.
const FILMS: usize = 4;
const MIN_PASS_FRACTION: f64 = 0.99;

fn many_lights_film(strategy: Strategy, spp: u32, seed: u64) -> Film {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/many-lights/scene.toml");
    let mut scene = load_scene(path).unwrap();
    scene.camera = scene.camera.with_resolution([4, 3]).unwrap();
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

/// The z-test of `strategy` against the `All` reference, at the family's per-film level.
fn against_all(strategy: Strategy, reference: &Film, seed: u64) -> ZTestOutcome {
    let film = many_lights_film(strategy, RENDER_SPP, seed);
    z_test_films(&film, reference, sidak_level(0.01, FILMS)).unwrap()
}

#[test]
fn many_lights_renders_agree_with_sampling_every_light() {
    let reference = many_lights_film(
        Strategy {
            direct: DirectLighting::MisBalance,
            light_select: LightSelection::All,
            ..Strategy::default()
        },
        REFERENCE_SPP,
        1,
    );
    let cases = [
        (DirectLighting::Light, LightSelection::Power),
        (DirectLighting::MisBalance, LightSelection::Power),
        (DirectLighting::MisPower, LightSelection::Power),
        (DirectLighting::MisBalance, LightSelection::Uniform),
    ];
    assert_eq!(cases.len(), FILMS);
    for (i, (direct, light_select)) in cases.into_iter().enumerate() {
        let strategy = Strategy {
            direct,
            light_select,
            ..Strategy::default()
        };
        let outcome = against_all(strategy, &reference, 10 + i as u64);
        println!("{}: {outcome:?}", strategy.label());
        assert!(
            outcome.pass_fraction() >= MIN_PASS_FRACTION,
            "{}: {outcome:?}",
            strategy.label()
        );
    }
    // Negative control: power picks whose light pdf leaves out the pick probability.
    let control = Strategy {
        direct: DirectLighting::MisBalance,
        light_select: LightSelection::Power,
        fault: Fault::OmitPickProbability,
        ..Strategy::default()
    };
    let outcome = against_all(control, &reference, 11);
    println!("control {}: {outcome:?}", control.label());
    assert!(outcome.pass_fraction() < MIN_PASS_FRACTION, "{outcome:?}");
}
