//! Analytic spheres end to end: the furnace inside an analytic sphere (a closed diffuse sphere
//! of albedo ρ emitting Le = 1 on its inside has radiance Le / (1 − ρ) everywhere), at the
//! origin (radius 1) and at 10⁵ from it, over strategies that take every value of every field, with both
//! integrators; and the image of a room lit by two analytic sphere lights (cone sampling) agrees
//! in mean with the same room whose lights are lat–long triangle meshes (area sampling), with a
//! negative control (the light pdf without its pick probability) that the same test rejects.

use radiant_render::IntegratorKind;
use radiant_render::render::{RenderSettings, render};
use radiant_render::strategy::{DirectionSampling, Fault, RouletteChoice, Strategy};
use radiant_scene::Scene;
use radiant_tests::furnace_mean::mean_and_error;
use radiant_tests::sphere_scenes::{sphere_furnace, sphere_light_scene};
use radiant_tests::strategies::{ALL_DIRECT, combinations};

const RHO: f64 = 0.8;

/// The furnace's exact pixel value for at most `max_depth` segments: Σ ρ^k, k < d.
fn exact(max_depth: u32) -> f64 {
    (1.0 - RHO.powi(max_depth as i32)) / (1.0 - RHO)
}

/// The furnace check of one strategy (depths and sample counts as tests/furnace.rs chooses
/// them: uniform directions at depth 12 with 128 spp, no roulette at depth 60).
///
/// `floor` is the relative error allowed whatever the standard error: f32 rounding (1e-5) at
/// the origin; at 10⁵, 5e-4, since the spawned rays' offsets (γ·10⁵ ≈ 0.03) are 3e-4 of the
/// radius there and bias the estimate by about that (measured: 2.5e-4 low with balance MIS,
/// whose standard error is 1e-5).
fn furnace_check(
    scene: &Scene,
    strategy: Strategy,
    integrator: IntegratorKind,
    floor: f64,
) -> Result<(), String> {
    let uniform = strategy.direction == DirectionSampling::Uniform;
    let max_depth = match (uniform, strategy.rr) {
        (true, _) => 12,
        (false, RouletteChoice::Off) => 60,
        _ => strategy.max_depth,
    };
    let settings = RenderSettings {
        strategy: Strategy {
            max_depth,
            ..strategy
        },
        integrator,
        spp: if uniform { 128 } else { 16 },
        seed: 3,
        ..RenderSettings::default()
    };
    let truth = exact(max_depth);
    let (mean, se) = mean_and_error(scene, &settings);
    let off = (mean - truth).abs();
    if off > (3.0 * se).max(floor * truth) || off > 0.01 * truth {
        return Err(format!(
            "{} {}: mean {mean:.5} ± {se:.5}, exact {truth:.5}",
            integrator.name(),
            settings.strategy.label()
        ));
    }
    Ok(())
}

/// Twelve combinations that take every value of every field (as tests/furnace.rs's wavefront
/// subset), with both integrators, inside an analytic sphere at the origin and at 10⁵.
#[test]
fn the_furnace_inside_an_analytic_sphere_gives_five() {
    let mut failures = Vec::new();
    for far in [false, true] {
        let scene = sphere_furnace(RHO as f32, far);
        assert!(scene.mesh.triangle_count() == 0 && scene.spheres.len() == 1);
        let base = Strategy::from_scene(&scene.render);
        let all = combinations(base, &ALL_DIRECT);
        for i in 0..12 {
            let strategy = all[(i % 3) * 48 + (i % 4) * 12 + (i / 4) * 4 + i / 3];
            for integrator in [IntegratorKind::Loop, IntegratorKind::Wavefront] {
                let floor = if far { 5e-4 } else { 1e-5 };
                if let Err(e) = furnace_check(&scene, strategy, integrator, floor) {
                    failures.push(format!("far {far}: {e}"));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Image mean per channel and its standard error.
fn channel_means(scene: &Scene, strategy: Strategy, spp: u32, seed: u64) -> ([f64; 3], [f64; 3]) {
    let settings = RenderSettings {
        strategy,
        spp,
        seed,
        ..RenderSettings::default()
    };
    let film = render(scene, &settings).unwrap();
    assert_eq!(
        film.total_rejected(),
        0,
        "{} spheres, seed {seed}",
        scene.spheres.len()
    );
    let (m, se) = (film.image_mean(), film.image_mean_standard_error().unwrap());
    ([m.x, m.y, m.z], [se.x, se.y, se.z])
}

/// The largest |difference| / combined standard error over the channels.
fn z_score(a: ([f64; 3], [f64; 3]), b: ([f64; 3], [f64; 3])) -> f64 {
    (0..3)
        .map(|c| (a.0[c] - b.0[c]).abs() / (a.1[c].powi(2) + b.1[c].powi(2)).sqrt())
        .fold(0.0, f64::max)
}

#[test]
fn analytic_sphere_lights_agree_with_tessellated_ones() {
    let analytic = sphere_light_scene(true, (0, 0));
    let meshed = sphere_light_scene(false, (256, 128));
    assert_eq!(analytic.spheres.len(), 3);
    assert_eq!(meshed.spheres.len(), 1, "only the ball is analytic");
    assert_eq!(analytic.lights.len(), 2);
    assert_eq!(meshed.lights.len(), 2);
    let base = Strategy::from_scene(&analytic.render);
    let spp = 256;
    let want = channel_means(&meshed, base, spp, 1);
    let got = channel_means(&analytic, base, spp, 2);
    let z = z_score(got, want);
    // Negative control: the analytic lights' pdf without the pick probability (1/2 by power
    // selection here, so NEE is weighted wrongly) must be told apart by the same bound.
    let faulty = Strategy {
        fault: Fault::OmitPickProbability,
        ..base
    };
    let bad = channel_means(&analytic, faulty, spp, 2);
    let z_bad = z_score(bad, want);
    eprintln!(
        "analytic {:?} ± {:?}, tessellated {:?} ± {:?}: z = {z:.2}; control z = {z_bad:.1}",
        got.0, got.1, want.0, want.1
    );
    assert!(
        z < 4.0,
        "analytic and tessellated sphere lights differ: z = {z}"
    );
    assert!(z_bad > 4.0, "the control passed: z = {z_bad}");
}
