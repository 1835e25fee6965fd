//! The environment map (Mitsuba's `envmap`) as a light, across strategies.
//!
//! - The environment furnace (tests/scenes/mitsuba-xml/envmap_furnace.xml): a diffuse ball of
//!   reflectance ρ = 0.5 inside a map of constant radiance L = 2, the view wholly inside the
//!   ball. A convex ball sees only the map, so every pixel is exactly ρ·L = 1 at any maximum
//!   depth ≥ 2: every direction × direct × light selection × roulette combination, with the
//!   loop and the wavefront, and the recursive v0 estimator, must give it within z_max
//!   standard errors (Šidák over the renders at 1%) and 1%. Negative control: light sampling
//!   alone with the map's density missing its 1/sin θ Jacobian
//!   (`Fault::EnvironmentWithoutJacobian`) is rejected.
//! - Strategy agreement on envmap.xml (a sky with a bright sun beside an area light): BSDF
//!   sampling alone, light sampling alone and both MIS heuristics, under each light selection,
//!   each give Mitsuba 3.9.1's image mean (references/envmap.exr, 16384 spp) within 4σ per
//!   channel; the same control is rejected there.

use radiant_render::IntegratorKind;
use radiant_render::compare::{compare_images, sidak_two_sided_z_threshold};
use radiant_render::output::exr::read_exr;
use radiant_render::render::{RenderSettings, render};
use radiant_render::strategy::{
    DirectLighting, DirectionSampling, Fault, LightSelection, Strategy,
};
use radiant_scene::Scene;
use radiant_scene::load::{LoadOptions, load_scene_with};
use radiant_tests::furnace_mean::mean_and_error;
use radiant_tests::strategies::{ALL_DIRECT, combinations};
use std::path::{Path, PathBuf};

fn scenes(file: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes/mitsuba-xml")
        .join(file)
}

fn load(file: &str) -> Scene {
    let options = LoadOptions {
        defines: vec![("rfilter".to_owned(), "box".to_owned())],
        lenient: false,
    };
    load_scene_with(scenes(file), &options)
        .unwrap_or_else(|e| panic!("{file}: {e}"))
        .scene
}

/// ρ·L of the environment furnace.
const FURNACE_EXACT: f64 = 0.5 * 2.0;
const FURNACE_SPP: u32 = 16;
/// Uniform hemisphere directions are noisier (and with reflectance roulette at q = ρ = 0.5,
/// noisier still): 16 spp leaves their standard error near 1.5%, above the 1% bound.
const FURNACE_UNIFORM_SPP: u32 = 256;
/// Renders of the furnace family: 144 combinations × 2 integrators, and 2 recursive v0.
const FURNACE_FAMILY: usize = 144 * 2 + 2;

fn furnace_check(scene: &Scene, settings: &RenderSettings) -> Result<(), String> {
    let (mean, se) = mean_and_error(scene, settings);
    let z_max = sidak_two_sided_z_threshold(0.01, FURNACE_FAMILY);
    let off = (mean - FURNACE_EXACT).abs();
    if off > (z_max * se).max(1e-5 * FURNACE_EXACT) || off > 0.01 * FURNACE_EXACT {
        return Err(format!(
            "{} {}: mean {mean:.5} ± {se:.5}, exact {FURNACE_EXACT}",
            settings.integrator.name(),
            settings.strategy.label()
        ));
    }
    Ok(())
}

fn furnace_settings(strategy: Strategy, integrator: IntegratorKind) -> RenderSettings {
    RenderSettings {
        strategy,
        integrator,
        spp: if strategy.direction == DirectionSampling::Uniform {
            FURNACE_UNIFORM_SPP
        } else {
            FURNACE_SPP
        },
        seed: 3,
        ..RenderSettings::default()
    }
}

#[test]
fn every_strategy_gives_rho_l_in_the_environment_furnace() {
    let scene = load("envmap_furnace.xml");
    assert!(scene.lights.has_environment());
    let base = Strategy::from_scene(&scene.render);
    assert!(base.max_depth >= 2);
    let mut failures = Vec::new();
    let mut renders = 0;
    for integrator in [IntegratorKind::Loop, IntegratorKind::Wavefront] {
        for strategy in combinations(base, &ALL_DIRECT) {
            renders += 1;
            if let Err(e) = furnace_check(&scene, &furnace_settings(strategy, integrator)) {
                failures.push(e);
            }
        }
    }
    for rr in [
        radiant_render::strategy::RouletteChoice::Off,
        radiant_render::strategy::RouletteChoice::Reflectance,
    ] {
        renders += 1;
        let strategy = Strategy {
            rr,
            direction: DirectionSampling::Uniform,
            ..base
        };
        let settings = furnace_settings(strategy, IntegratorKind::RecursiveV0);
        if let Err(e) = furnace_check(&scene, &settings) {
            failures.push(e);
        }
    }
    assert_eq!(renders, FURNACE_FAMILY);
    assert!(
        failures.is_empty(),
        "{} of {renders} failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// Negative control: light sampling alone whose environment density leaves out the 1/sin θ
/// Jacobian fails the same check, with either integrator.
#[test]
fn an_environment_pdf_without_its_jacobian_is_rejected_in_the_furnace() {
    let scene = load("envmap_furnace.xml");
    let strategy = Strategy {
        direct: DirectLighting::Light,
        fault: Fault::EnvironmentWithoutJacobian,
        ..Strategy::from_scene(&scene.render)
    };
    for integrator in [IntegratorKind::Loop, IntegratorKind::Wavefront] {
        let settings = furnace_settings(strategy, integrator);
        let result = furnace_check(&scene, &settings);
        println!("{result:?}");
        assert!(result.is_err(), "{}: the control passed", integrator.name());
    }
}

const AGREEMENT_SPP: u32 = 1024;

/// The largest |z| per channel of the envmap.xml render under `strategy` against Mitsuba's
/// image mean (the reference's error from its 16× more samples).
fn envmap_z(strategy: Strategy) -> f64 {
    let scene = load("envmap.xml");
    let reference = read_exr(&scenes("references/envmap.exr"))
        .unwrap_or_else(|e| panic!("{e}"))
        .0;
    let settings = RenderSettings {
        strategy,
        spp: AGREEMENT_SPP,
        seed: 5,
        ..RenderSettings::default()
    };
    let film = render(&scene, &settings).unwrap();
    assert_eq!(film.total_rejected(), 0);
    let c = compare_images(&film.mean_image(), &reference).unwrap();
    let se = film.image_mean_standard_error().unwrap();
    let sigma = se * (1.0 + f64::from(AGREEMENT_SPP) / 16384.0).sqrt();
    let z = (c.test_mean - c.reference_mean) / sigma;
    println!(
        "{:40} radiant {:.5} mitsuba {:.5} z {:+.2} {:+.2} {:+.2}",
        strategy.label(),
        c.test_mean.element_sum() / 3.0,
        c.reference_mean.element_sum() / 3.0,
        z.x,
        z.y,
        z.z
    );
    z.abs().max_element()
}

#[test]
fn bsdf_sampling_light_sampling_and_mis_agree_with_mitsuba_on_the_envmap_scene() {
    let base = Strategy::from_scene(&load("envmap.xml").render);
    let mut failures = Vec::new();
    for direct in ALL_DIRECT {
        for light_select in [
            LightSelection::Uniform,
            LightSelection::Power,
            LightSelection::All,
        ] {
            if direct == DirectLighting::None && light_select != LightSelection::Uniform {
                continue;
            }
            let strategy = Strategy {
                direct,
                light_select,
                direction: DirectionSampling::Bsdf,
                ..base
            };
            let z = envmap_z(strategy);
            if !(z <= 4.0) {
                failures.push(format!("{}: |z| {z:.2}", strategy.label()));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    let control = envmap_z(Strategy {
        direct: DirectLighting::Light,
        direction: DirectionSampling::Bsdf,
        fault: Fault::EnvironmentWithoutJacobian,
        ..base
    });
    assert!(control > 4.0, "the control passed: |z| {control:.2}");
}
