//! Glass in the furnace: tests/scenes/glass-furnace puts a BK7 ball and block (`dielectric`)
//! and a thin pane (`thin_dielectric`, η = 1.7) inside scenes/furnace's emitting sphere
//! (diffuse ρ = 0.8, Le = 1, radiance 5 everywhere). Lossless interfaces in equilibrium leave
//! the radiance field unchanged, so every strategy must still give 5: within 3 standard errors
//! and 1%, as tests/furnace.rs asks of the empty furnace. This holds only if the delta samples
//! keep their energy: reflection and refraction weights, total internal reflection (the
//! block's faces perpendicular to a ray's entry face reflect it totally), the radiance scaling
//! 1/η² going in undone by η² coming out (which needs the inside told from the outside),
//! transmitted rays spawned below the surface, and no light sampling at the deltas.
//!
//! With roulette off, paths end at the maximum depth 200. The empty furnace's truncation
//! 5 · 0.8^200 is 1e-19; glass segments (weight 1 each) delay it, and the few paths that spend
//! over a hundred segments reflecting inside the glass leave the mean 7e-5 below 5 (4e-6 at a
//! depth of 2000), inside the 3σ of that spread, 1.1e-4. Every other path of those estimators
//! has exactly the same value (every weight is exactly ρ or 1), so one path lost early among
//! the 16384 (1.5e-5 relative per path, for a path losing ~1 of 5) would show up against it.
//!
//! Negative controls, through the scene's material table: a dielectric blind to its side (its
//! inside row replaced by its outside one, so light leaving the glass is scaled by 1/η² again)
//! and one whose internal reflections are absorbed (its inside row's specular_reflectance 0, so
//! total internal reflection loses the light) both fail the same check.

use radiant_render::IntegratorKind;
use radiant_render::render::{RenderSettings, render};
use radiant_render::strategy::{
    DirectLighting, DirectionSampling, RouletteChoice, SamplerKind, Strategy,
};
use radiant_scene::{MaterialKind, Scene, load_scene};
use radiant_tests::furnace_mean::mean_and_error;
use std::path::Path;

const TRUTH: f64 = 5.0;
const DEPTH_WITHOUT_ROULETTE: u32 = 200;

fn glass_furnace() -> Scene {
    load_scene(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/glass-furnace/scene.toml"))
        .unwrap_or_else(|e| panic!("{e}"))
}

/// `strategy` with independent numbers, whose standard error [`check`] reads from the film's
/// sample variance (exact for independent samples; Sobol points make it an overestimate, and
/// they have their own test, [`the_sobol_sampler_leaves_the_glass_furnace_at_five`]).
fn settings(strategy: Strategy, integrator: IntegratorKind) -> RenderSettings {
    RenderSettings {
        strategy: Strategy {
            sampler: SamplerKind::Independent,
            ..strategy
        },
        integrator,
        spp: 16,
        seed: 3,
        ..RenderSettings::default()
    }
}

/// The image means of `scene` under `strategy` with Sobol numbers over seeds `seeds`: their
/// average and its standard error from their spread (each seed an independent scrambling, so
/// the seeds' means are independent whatever the points within a render).
fn sobol_seed_spread(scene: &Scene, strategy: Strategy, seeds: std::ops::Range<u64>) -> (f64, f64) {
    let means: Vec<f64> = seeds
        .map(|seed| {
            let settings = RenderSettings {
                strategy: Strategy {
                    sampler: SamplerKind::Sobol,
                    ..strategy
                },
                integrator: IntegratorKind::Loop,
                spp: 16,
                seed,
                ..RenderSettings::default()
            };
            mean_and_error(scene, &settings).0
        })
        .collect();
    let n = means.len() as f64;
    let mean = means.iter().sum::<f64>() / n;
    let var = means.iter().map(|m| (m - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, (var / n).sqrt())
}

/// Owen-scrambled Sobol numbers keep the glass furnace at 5: over 12 seeds of BSDF sampling
/// without NEE under throughput roulette (the longest paths, the most draws per path), and the
/// default MIS, the seeds' average is within 3 standard errors of their spread and 1% of 5; the
/// side-blind glass of [`lossy_or_side_blind_glass_is_rejected`] fails the same check.
#[test]
fn the_sobol_sampler_leaves_the_glass_furnace_at_five() {
    let scene = glass_furnace();
    let base = Strategy::from_scene(&scene.render);
    let long = Strategy {
        direct: DirectLighting::None,
        rr: RouletteChoice::Throughput,
        ..base
    };
    let passes = |(mean, se): (f64, f64)| {
        let err = (mean - TRUTH).abs();
        err <= 3.0 * se && err <= 0.01 * TRUTH
    };
    for strategy in [long, base] {
        let spread = sobol_seed_spread(&scene, strategy, 10..22);
        println!(
            "sobol {}: {:.5} ± {:.5}",
            strategy.label(),
            spread.0,
            spread.1
        );
        assert!(passes(spread), "{}: {spread:?}", strategy.label());
    }
    let mut side_blind = glass_furnace();
    side_blind.materials.dielectric[1] = side_blind.materials.dielectric[0];
    let spread = sobol_seed_spread(&side_blind, base, 10..22);
    println!("sobol, side-blind glass: {:.5} ± {:.5}", spread.0, spread.1);
    assert!(!passes(spread), "side-blind glass passed: {spread:?}");
}

fn check(scene: &Scene, settings: &RenderSettings) -> Result<(), String> {
    let (mean, se) = mean_and_error(scene, settings);
    let label = format!(
        "{} {}",
        settings.integrator.name(),
        settings.strategy.label()
    );
    let err = (mean - TRUTH).abs();
    if err > (3.0 * se).max(1e-5 * TRUTH) || err > 0.01 * TRUTH {
        return Err(format!("{label}: mean {mean:.6} ± {se:.6}, exact {TRUTH}"));
    }
    println!("{label}: mean {mean:.6} ± {se:.6}");
    Ok(())
}

/// BSDF sampling × no NEE, NEE only and MIS × roulette off, by reflectance and by throughput.
/// Cosine sampling of the diffuse walls is their BSDF sampling (the same numbers), and uniform
/// hemisphere sampling is left to tests/furnace.rs (its variance grows without bound with
/// depth); the glass is always sampled by its BSDF.
fn strategies(base: Strategy) -> Vec<Strategy> {
    let mut out = Vec::new();
    for direction in [DirectionSampling::Bsdf] {
        for direct in [
            DirectLighting::None,
            DirectLighting::Light,
            DirectLighting::MisBalance,
        ] {
            for rr in [
                RouletteChoice::Off,
                RouletteChoice::Reflectance,
                RouletteChoice::Throughput,
            ] {
                let max_depth = if rr == RouletteChoice::Off {
                    DEPTH_WITHOUT_ROULETTE
                } else {
                    base.max_depth
                };
                out.push(Strategy {
                    direction,
                    direct,
                    rr,
                    max_depth,
                    ..base
                });
            }
        }
    }
    out
}

#[test]
fn the_scene_has_both_kinds_of_glass() {
    let scene = glass_furnace();
    assert_eq!(scene.materials.count(MaterialKind::Dielectric), 1);
    assert_eq!(scene.materials.count(MaterialKind::ThinDielectric), 1);
    assert!(scene.materials.one_sided.iter().all(|&one| !one));
}

#[test]
fn glass_leaves_the_furnace_at_five() {
    let scene = glass_furnace();
    let base = Strategy::from_scene(&scene.render);
    let failures: Vec<String> = strategies(base)
        .into_iter()
        .filter_map(|s| check(&scene, &settings(s, IntegratorKind::Loop)).err())
        .collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The wavefront gives the loop's image bit for bit with glass too (it shares their shading),
/// so it meets 5 as well.
#[test]
fn the_wavefront_renders_glass_bit_identically() {
    let scene = glass_furnace();
    let base = Strategy::from_scene(&scene.render);
    for strategy in strategies(base).into_iter().step_by(4) {
        let a = render(&scene, &settings(strategy, IntegratorKind::Loop)).unwrap();
        let b = render(&scene, &settings(strategy, IntegratorKind::Wavefront)).unwrap();
        let (a, b) = (a.mean_image(), b.mean_image());
        assert!(
            a.pixels
                .iter()
                .zip(&b.pixels)
                .all(|(p, q)| p.to_array().map(f32::to_bits) == q.to_array().map(f32::to_bits)),
            "{}",
            strategy.label()
        );
    }
}

/// The negative controls of the module docs, under roulette off (zero variance) and under
/// reflectance roulette with MIS (the default estimator).
#[test]
fn lossy_or_side_blind_glass_is_rejected() {
    let scene = glass_furnace();
    let base = Strategy::from_scene(&scene.render);
    let side_blind = {
        let mut s = glass_furnace();
        let d = &mut s.materials.dielectric;
        d[1] = d[0];
        s
    };
    let absorbing_inside = {
        let mut s = glass_furnace();
        s.materials.dielectric[1].specular_reflectance = glam::Vec3::ZERO;
        s
    };
    for strategy in [
        Strategy {
            rr: RouletteChoice::Off,
            max_depth: DEPTH_WITHOUT_ROULETTE,
            ..base
        },
        base,
    ] {
        for (what, bad) in [
            ("side-blind", &side_blind),
            ("absorbing", &absorbing_inside),
        ] {
            let settings = settings(strategy, IntegratorKind::Loop);
            match check(bad, &settings) {
                Ok(()) => panic!("{what} glass passed under {}", strategy.label()),
                Err(e) => println!("{what} glass is rejected: {e}"),
            }
        }
    }
}

/// The recursive v0 estimator (uniform hemisphere sampling, glass followed by its BSDF sample)
/// and the loop with the same technique (no NEE, no roulette, depth 12, where uniform
/// sampling's variance is mild) estimate the same truncated furnace, drawing the same numbers
/// in the same order: their image means agree to f32 rounding (the two sum a path's terms in
/// different orders), 1e-6 relative. The side-blind glass of the negative
/// controls, under the recursive estimator, is 4 standard errors away (negative control).
#[test]
fn recursive_v0_agrees_with_the_loop_on_glass() {
    let scene = glass_furnace();
    let strategy = Strategy {
        direction: DirectionSampling::Uniform,
        direct: DirectLighting::None,
        rr: RouletteChoice::Off,
        max_depth: 12,
        ..Strategy::from_scene(&scene.render)
    };
    let run = |scene: &Scene, integrator| {
        let settings = RenderSettings {
            spp: 64,
            ..settings(strategy, integrator)
        };
        mean_and_error(scene, &settings)
    };
    let (loop_mean, loop_se) = run(&scene, IntegratorKind::Loop);
    let z = |(mean, se): (f64, f64)| (mean - loop_mean) / (se * se + loop_se * loop_se).sqrt();
    let recursive = run(&scene, IntegratorKind::RecursiveV0);
    println!("loop {loop_mean:.5} ± {loop_se:.5}, recursive {recursive:?}");
    assert!(
        (recursive.0 - loop_mean).abs() < 1e-6 * loop_mean,
        "recursive {recursive:?} vs loop {loop_mean}"
    );
    let mut side_blind = glass_furnace();
    side_blind.materials.dielectric[1] = side_blind.materials.dielectric[0];
    let blind = run(&side_blind, IntegratorKind::RecursiveV0);
    assert!(z(blind).abs() > 4.0, "side-blind glass: z = {}", z(blind));
}
