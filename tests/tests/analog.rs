//! The lecture's "analog" case: on a grey diffuse scene, with cosine sampling, no next-event
//! estimation and reflectance roulette (q = ρ), every bounce multiplies the throughput by ρ and
//! roulette divides it by ρ, so every surviving path's throughput stays exactly 1.0 at every
//! bounce. The negative control (uniform sampling, whose weight 2ρ·cos θ varies) breaks it.
//!
//! Grey albedo makes that hold by construction (every channel is the same number), so two
//! coloured cases follow, in the same closed sphere with its material replaced:
//! - diffuse albedo ρ = (0.8, 0.5, 0.2): each bounce weighs ρ and reflectance roulette divides by
//!   q = max ρ = 0.8, so after k bounces β = (ρ / 0.8)^k = (1, 0.625^k, 0.25^k), to f32 rounding;
//! - a GGX rough conductor (α = 0.3, Fresnel none, specular reflectance s = (0.9, 0.6, 0.3)) with
//!   BSDF sampling and sampled-direction roulette (q = max of f·cos/pdf = s.x · G-term): after
//!   k bounces β = (s / 0.9)^k, whatever the microfacet term was.
//!
//! Their controls: uniform sampling leaves the diffuse β.x off 1, and a conductor with a
//! colour-dependent Fresnel term (gold's η, k) leaves the channel ratios off (s / s.x)^k.

use glam::Vec3;
use radiant_geometry::Ray;
use radiant_render::integrators::path_loop::radiance_observed;
use radiant_render::strategy::{DirectLighting, DirectionSampling, RouletteChoice, Strategy};
use radiant_sampling::sampler::{IndependentSampler, Sampler};
use radiant_scene::load::MemoryFiles;
use radiant_scene::{Scene, load_scene, load_scene_from};
use std::path::Path;

fn grey_furnace() -> Scene {
    load_scene(Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/furnace/scene.toml")).unwrap()
}

/// The furnace sphere with every face given `material` (a TOML `[materials.m]` body).
fn furnace_with(material: &str) -> Scene {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/furnace");
    let toml = std::fs::read_to_string(dir.join("scene.toml")).unwrap();
    let toml = toml.replace(
        "file = \"furnace.obj\"",
        "file = \"furnace.obj\"\nmaterial = \"m\"",
    );
    let mut files = MemoryFiles::default();
    for name in ["furnace.obj", "furnace.mtl"] {
        files.insert(dir.join(name), std::fs::read(dir.join(name)).unwrap());
    }
    files.insert(
        dir.join("scene.toml"),
        format!("{toml}\n[materials.m]\n{material}\n"),
    );
    load_scene_from(&dir.join("scene.toml"), &files).unwrap()
}

/// Throughputs seen after every surviving bounce of `paths` camera paths, and the bounce count.
fn throughputs(scene: &Scene, direction: DirectionSampling, paths: u64) -> (Vec<Vec3>, u64) {
    let (seen, bounces) = throughputs_with(scene, direction, RouletteChoice::Reflectance, paths);
    (seen.into_iter().map(|(_, beta)| beta).collect(), bounces)
}

/// (bounces so far on its path, β) after every surviving bounce of `paths` camera paths under
/// `direction` and `rr`, and the bounce count.
fn throughputs_with(
    scene: &Scene,
    direction: DirectionSampling,
    rr: RouletteChoice,
    paths: u64,
) -> (Vec<(i32, Vec3)>, u64) {
    let strategy = Strategy {
        direction,
        direct: DirectLighting::None,
        rr,
        ..Strategy::from_scene(&scene.render)
    };
    let mut seen = Vec::new();
    for i in 0..paths {
        let mut sampler = IndependentSampler::new(i, 0, 5);
        let d = Vec3::new(sampler.next_1d() - 0.5, sampler.next_1d() - 0.5, -1.0).normalize();
        let ray = Ray::new(scene.camera.position, d);
        let mut k = 0;
        radiance_observed(scene, &strategy, ray, &mut sampler, &mut |_, beta| {
            k += 1;
            seen.push((k, beta))
        });
    }
    let bounces = seen.len() as u64;
    (seen, bounces)
}

/// The largest relative error of β against `ratio`^k over `seen` (each channel against its own
/// power), in units of k·ε_f32 (the rounding k multiplications and divisions can add).
fn worst_rounding(seen: &[(i32, Vec3)], ratio: Vec3) -> f32 {
    seen.iter()
        .map(|&(k, beta)| {
            let want = ratio.powf(k as f32);
            let rel = ((beta - want).abs() / want).max_element();
            rel / (k as f32 * f32::EPSILON)
        })
        .fold(0.0, f32::max)
}

const COLOURED: &str = "type = \"diffuse\"\nalbedo = [0.8, 0.5, 0.2]\nemission = [1, 1, 1]";
const ROUGH: &str =
    "type = \"rough_conductor\"\nalpha = 0.3\nspecular_reflectance = [0.9, 0.6, 0.3]";
const GOLD: &str = "type = \"rough_conductor\"\nalpha = 0.3\nspecular_reflectance = [0.9, 0.6, 0.3]\n\
                    eta = [0.143, 0.374, 1.442]\nk = [3.983, 2.386, 1.603]";
/// k·ε multiples a correct estimator's β may drift by (a few roundings per bounce).
const ROUNDING: f32 = 4.0;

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

#[test]
fn coloured_albedo_keeps_its_ratios() {
    let scene = furnace_with(COLOURED);
    let (seen, bounces) = throughputs_with(
        &scene,
        DirectionSampling::Cosine,
        RouletteChoice::Reflectance,
        20_000,
    );
    assert!(bounces > 50_000, "only {bounces} bounces");
    assert!(seen.iter().all(|&(_, beta)| beta.x == 1.0), "β.x left 1.0");
    let worst = worst_rounding(&seen, Vec3::new(1.0, 0.625, 0.25));
    println!("coloured diffuse: {bounces} bounces, worst {worst:.2} k·ε");
    assert!(worst <= ROUNDING, "{worst} k·ε");
    // Control: uniform sampling's weight 2ρ·cos θ varies, so β.x leaves 1.
    let (seen, _) = throughputs_with(
        &scene,
        DirectionSampling::Uniform,
        RouletteChoice::Reflectance,
        2_000,
    );
    assert!(seen.iter().any(|&(_, beta)| beta.x != 1.0));
}

#[test]
fn rough_conductor_keeps_its_ratios() {
    let s = Vec3::new(0.9, 0.6, 0.3);
    let ratio = s / s.x;
    let scene = furnace_with(ROUGH);
    let (seen, bounces) = throughputs_with(
        &scene,
        DirectionSampling::Bsdf,
        RouletteChoice::SampledDirection,
        20_000,
    );
    assert!(bounces > 20_000, "only {bounces} bounces");
    let worst = worst_rounding(&seen, ratio);
    println!("rough conductor: {bounces} bounces, worst {worst:.2} k·ε");
    assert!(worst <= ROUNDING, "{worst} k·ε");
    // Control: gold's Fresnel term depends on the angle per channel, so the ratios drift.
    let (seen, _) = throughputs_with(
        &furnace_with(GOLD),
        DirectionSampling::Bsdf,
        RouletteChoice::SampledDirection,
        2_000,
    );
    let control = worst_rounding(&seen, ratio);
    println!("control (gold Fresnel): worst {control:.2e} k·ε");
    assert!(control > ROUNDING, "{control} k·ε");
}
