//! Light selection on `many-lights`: frequencies sampled by power pass χ² against Φ, and the
//! pmf a sample reports is exactly `selection_pmf`. A negative control (frequencies checked
//! against uniform selection) is rejected by the same test.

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
