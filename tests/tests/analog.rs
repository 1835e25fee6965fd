//! The lecture's "analog" case: on a grey diffuse scene, with cosine sampling, no next-event
//! estimation and reflectance roulette (q = ρ), every bounce multiplies the throughput by ρ and
//! roulette divides it by ρ, so every surviving path's throughput stays exactly 1.0 at every
//! bounce. The negative control (uniform sampling, whose weight 2ρ·cos θ varies) breaks it.

use glam::Vec3;
use radiant_geometry::Ray;
use radiant_render::integrators::path_loop::radiance_observed;
use radiant_render::strategy::{DirectLighting, DirectionSampling, RouletteChoice, Strategy};
use radiant_sampling::sampler::{IndependentSampler, Sampler};
use radiant_scene::{Scene, load_scene};
use std::path::Path;

fn grey_furnace() -> Scene {
    load_scene(Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/furnace/scene.toml")).unwrap()
}

/// Throughputs seen after every surviving bounce of `paths` camera paths, and the bounce count.
fn throughputs(scene: &Scene, direction: DirectionSampling, paths: u64) -> (Vec<Vec3>, u64) {
    let strategy = Strategy {
        direction,
        direct: DirectLighting::None,
        rr: RouletteChoice::Reflectance,
        ..Strategy::from_scene(&scene.render)
    };
    let mut seen = Vec::new();
    for i in 0..paths {
        let mut sampler = IndependentSampler::new(i, 0, 5);
        let d = Vec3::new(sampler.next_1d() - 0.5, sampler.next_1d() - 0.5, -1.0).normalize();
        let ray = Ray::new(scene.camera.position, d);
        radiance_observed(scene, &strategy, ray, &mut sampler, &mut |_, beta| {
            seen.push(beta)
        });
    }
    let bounces = seen.len() as u64;
    (seen, bounces)
}

#[test]
fn throughput_stays_exactly_one() {
    let (seen, bounces) = throughputs(&grey_furnace(), DirectionSampling::Cosine, 20_000);
    // ρ = 0.8: paths survive 4 bounces on average, so tens of thousands of bounces are checked.
    assert!(bounces > 50_000, "only {bounces} bounces");
    assert!(
        seen.iter().all(|&beta| beta == Vec3::ONE),
        "a throughput left 1.0"
    );
}

#[test]
fn uniform_sampling_is_not_analog() {
    let (seen, _) = throughputs(&grey_furnace(), DirectionSampling::Uniform, 2_000);
    assert!(seen.iter().any(|&beta| beta != Vec3::ONE));
}
