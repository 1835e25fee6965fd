//! The wavefront integrator is the loop integrator's estimator run a bounce at a time over a
//! wave of paths, with the same random numbers drawn for the same decisions, the same
//! floating-point operations in the same order, and the film filled in the same (pixel, sample)
//! order. So it must give a **bit-identical** film (sums, sums of squares, counts, rejections)
//! for every strategy: every direction × direct × light_select × rr combination (triangle
//! lights by solid angle where it pays, and by area alone), both pixel
//! filters, depths from 0 (nothing traced) through 1 (emitters only) and 2 (direct light) to
//! full, roulette from the first bounce, a continued render (`first_sample` > 0), and image
//! sizes that are not multiples of the 16-pixel tile, on `cornell-box` (diffuse, one light)
//! and `veach-mis` (rough conductors at α = 0.005…0.1, four lights of very different sizes,
//! so `light_select = all` queues four shadow rays per vertex).
//!
//! Equality of whole films is a far stronger check of agreement than any statistical test: a
//! wrong MIS weight, a lost or doubled shadow ray, a path retired twice or a sample added to the
//! wrong pixel changes bits. The negative controls show the comparison can fail: a deliberate
//! estimator fault (the light pdf without the pick probability) in the wavefront alone, or
//! another seed, gives a different film.

use radiant_render::IntegratorKind;
use radiant_render::film::Film;
use radiant_render::render::{RenderSettings, render};
use radiant_render::strategy::{
    DirectLighting, Fault, LightMeasure, PixelFilter, Reconstruction, RouletteChoice, SamplerKind,
    Strategy,
};
use radiant_scene::{Scene, load_scene};
use radiant_tests::strategies::{ALL_DIRECT, combinations};
use std::path::Path;

fn scene(name: &str, resolution: [u32; 2]) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../scenes/{name}/scene.toml"));
    let mut scene = load_scene(path).unwrap();
    scene.camera = scene.camera.with_resolution(resolution).unwrap();
    scene
}

fn film(scene: &Scene, integrator: IntegratorKind, settings: &RenderSettings) -> Film {
    let settings = RenderSettings {
        integrator,
        ..*settings
    };
    render(scene, &settings).unwrap()
}

/// The strategies compared on each scene: every combination at a moderate depth, then depth
/// and filter variants of the default.
fn strategies(scene: &Scene) -> Vec<Strategy> {
    let base = Strategy {
        max_depth: 12,
        ..Strategy::from_scene(&scene.render)
    };
    let mut out = combinations(base, &ALL_DIRECT);
    for max_depth in [0, 1, 2, 3, 64] {
        out.push(Strategy { max_depth, ..base });
    }
    for (pixel_filter, reconstruction) in [
        (PixelFilter::TENT, Reconstruction::Importance),
        (PixelFilter::TENT, Reconstruction::Splat),
        (PixelFilter::GAUSSIAN, Reconstruction::Splat),
    ] {
        out.push(Strategy {
            pixel_filter,
            reconstruction,
            ..base
        });
    }
    out.push(Strategy {
        rr: RouletteChoice::Throughput,
        rr_start_depth: 1,
        ..base
    });
    // Owen-scrambled Sobol numbers (the combinations above draw independent ones), with the
    // splatted tent (its film positions recomputed from the Sobol stream).
    for pixel_filter in [PixelFilter::Box, PixelFilter::TENT] {
        out.push(Strategy {
            sampler: SamplerKind::Sobol,
            pixel_filter,
            ..base
        });
    }
    // Triangle lights by solid angle where it pays (the combinations above sample them by area,
    // the default): given points in the lanes instead of their own point placement.
    for direct in [DirectLighting::Light, DirectLighting::MisPower] {
        out.push(Strategy {
            direct,
            light_measure: LightMeasure::SolidAngle,
            ..base
        });
    }
    out
}

/// Every strategy's films from the two integrators; returns the labels of those that differ.
fn mismatches(scene: &Scene, spp: u32) -> Vec<String> {
    let mut out = Vec::new();
    for (i, strategy) in strategies(scene).into_iter().enumerate() {
        let settings = RenderSettings {
            strategy,
            spp,
            first_sample: (i % 3) as u32,
            seed: 40 + i as u64,
            threads: 2,
            ..RenderSettings::default()
        };
        let reference = film(scene, IntegratorKind::Loop, &settings);
        if film(scene, IntegratorKind::Wavefront, &settings) != reference {
            out.push(format!(
                "{} {:?} {:?} depth {} {:?} {:?}",
                strategy.label(),
                strategy.sampler,
                strategy.light_measure,
                strategy.max_depth,
                strategy.pixel_filter,
                strategy.reconstruction
            ));
        }
    }
    out
}

#[test]
fn wavefront_equals_loop_on_the_cornell_box() {
    let scene = scene("cornell-box", [20, 18]);
    let failures = mismatches(&scene, 6);
    assert!(failures.is_empty(), "differ:\n{}", failures.join("\n"));
}

#[test]
fn wavefront_equals_loop_on_veach_mis() {
    let scene = scene("veach-mis", [36, 20]);
    let failures = mismatches(&scene, 4);
    assert!(failures.is_empty(), "differ:\n{}", failures.join("\n"));
}

/// A tile budget larger than one wave (so paths are refilled while others are in flight), on
/// one thread and on two, and one larger than a run's result buffer (8 × 8 pixels at 1100 spp
/// are 70 400 slots, more than `SLOTS_PER_RUN`).
#[test]
fn wavefront_equals_loop_when_a_tile_needs_several_waves() {
    const { assert!(8 * 8 * 1100 > radiant_render::integrators::wavefront::SLOTS_PER_RUN) };
    for (resolution, spp, threads) in [([16, 16], 40, 1), ([16, 16], 40, 2), ([8, 8], 1100, 1)] {
        let scene = scene("cornell-box", resolution);
        let settings = RenderSettings {
            strategy: Strategy::from_scene(&scene.render),
            spp,
            seed: 5,
            threads,
            ..RenderSettings::default()
        };
        assert!(
            film(&scene, IntegratorKind::Wavefront, &settings)
                == film(&scene, IntegratorKind::Loop, &settings),
            "{spp} spp, {threads} threads"
        );
    }
}

/// Negative controls: the comparison sees a biased wavefront and a different seed.
#[test]
fn the_comparison_can_fail() {
    let scene = scene("veach-mis", [36, 20]);
    let strategy = Strategy {
        max_depth: 4,
        ..Strategy::from_scene(&scene.render)
    };
    let settings = RenderSettings {
        strategy,
        spp: 4,
        seed: 2,
        ..RenderSettings::default()
    };
    let reference = film(&scene, IntegratorKind::Loop, &settings);
    let faulty = RenderSettings {
        strategy: Strategy {
            fault: Fault::OmitPickProbability,
            ..strategy
        },
        ..settings
    };
    assert!(film(&scene, IntegratorKind::Wavefront, &faulty) != reference);
    let reseeded = RenderSettings {
        seed: 3,
        ..settings
    };
    assert!(film(&scene, IntegratorKind::Wavefront, &reseeded) != reference);
    assert!(film(&scene, IntegratorKind::Wavefront, &settings) == reference);
}

/// Analytic spheres: a diffuse ball and two sphere lights (cone-sampled NEE, the cone pdf in
/// the MIS weights of BSDF-sampled hits), every strategy.
#[test]
fn wavefront_equals_loop_with_analytic_sphere_lights() {
    let scene = radiant_tests::sphere_scenes::sphere_light_scene(true, (0, 0));
    assert_eq!(scene.spheres.len(), 3);
    let failures = mismatches(&scene, 3);
    assert!(failures.is_empty(), "differ:\n{}", failures.join("\n"));
}

/// A thin lens (two more numbers per camera sample, each ray its own origin), an orthographic
/// camera (parallel rays from the image plane) and a film crop window: the same films, every
/// strategy.
#[test]
fn wavefront_equals_loop_with_lens_and_orthographic_cameras_and_a_crop() {
    for name in ["thinlens", "orthographic", "crop"] {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join(format!("scenes/mitsuba-xml/{name}.xml"));
        let scene = radiant_scene::load_scene(&path).unwrap_or_else(|e| panic!("{e}"));
        let pinhole = scene.camera.projection == radiant_scene::camera::Projection::Pinhole;
        assert_eq!(pinhole, name == "crop", "{name}");
        let failures = mismatches(&scene, 2);
        assert!(
            failures.is_empty(),
            "{name} differ:\n{}",
            failures.join("\n")
        );
    }
}

/// Rough glass (Mitsuba's `roughdielectric`: a Beckmann ball and a GGX cube): a non-lane kind
/// through the scalar dispatch, its continuation drawing the third uniform of its choice of
/// lobe, transmitted directions with MIS weight 1; the same films, every strategy.
#[test]
fn wavefront_equals_loop_with_rough_glass() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes/mitsuba-xml/roughdielectric.xml");
    let scene = radiant_scene::load_scene(&path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        scene
            .materials
            .count(radiant_scene::MaterialKind::RoughDielectric),
        2
    );
    let failures = mismatches(&scene, 2);
    assert!(failures.is_empty(), "differ:\n{}", failures.join("\n"));
}

/// Delta lights (points, spots, directional lights beside an area light: their vertices' light
/// samples valued by the scalar code, not the light lanes) and `hide_emitters` (camera rays
/// through an emitting ball to the floor, the background hidden): the same films, every
/// strategy.
#[test]
fn wavefront_equals_loop_with_delta_lights_and_hidden_emitters() {
    for name in ["point", "spot", "directional", "hide_emitters"] {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join(format!("scenes/mitsuba-xml/{name}.xml"));
        let scene = radiant_scene::load_scene(&path).unwrap_or_else(|e| panic!("{e}"));
        assert!(scene.lights.has_delta(), "{name}");
        assert_eq!(scene.render.hide_emitters, Some(name == "hide_emitters"));
        let failures = mismatches(&scene, 2);
        assert!(
            failures.is_empty(),
            "{name} differ:\n{}",
            failures.join("\n")
        );
    }
}

/// Coplanar contacts (a glass cube resting on the floor, smooth and rough): hits resolved in
/// the contact order and the bounces in the gap taken in place, counted as vertices: the same
/// films, every strategy (depths 0–3 end paths inside the gap).
#[test]
fn wavefront_equals_loop_at_coplanar_contacts() {
    for name in ["coplanar", "dielectric"] {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join(format!("scenes/mitsuba-xml/{name}.xml"));
        let scene = radiant_scene::load_scene(&path).unwrap_or_else(|e| panic!("{e}"));
        assert!(!scene.contacts.is_empty(), "{name}");
        let failures = mismatches(&scene, 2);
        assert!(
            failures.is_empty(),
            "{name} differ:\n{}",
            failures.join("\n")
        );
    }
}

/// The environment map (its vertices' light samples valued by the scalar code, its escaped
/// rays by the loop's `escaped_radiance`), seen by camera rays and hidden from them: the same
/// films, every strategy.
#[test]
fn wavefront_equals_loop_with_an_environment_map() {
    for hide in ["false", "true"] {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/mitsuba-xml/envmap.xml");
        let options = radiant_scene::load::LoadOptions {
            defines: vec![("hide_emitters".to_owned(), hide.to_owned())],
            lenient: false,
        };
        let scene = radiant_scene::load::load_scene_with(&path, &options)
            .unwrap_or_else(|e| panic!("{e}"))
            .scene;
        assert!(scene.lights.has_environment());
        let failures = mismatches(&scene, 2);
        assert!(
            failures.is_empty(),
            "envmap (hide_emitters {hide}) differ:\n{}",
            failures.join("\n")
        );
    }
}

/// Normal-mapped diffuse, rough-conductor and rough-plastic surfaces (their hits perturbed
/// where both integrators build them, `surface_from`; their vertices valued by the scalar code,
/// not the lanes): the same films, every strategy. Without the normal maps the films differ
/// (the control: the perturbation reaches the image).
#[test]
fn wavefront_equals_loop_with_normal_maps() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/mitsuba-xml/normalmap.xml");
    let scene = radiant_scene::load_scene(&path).unwrap_or_else(|e| panic!("{e}"));
    let mapped = scene
        .materials
        .normal_map
        .iter()
        .filter(|&&m| m != radiant_scene::material::NO_NORMAL_MAP)
        .count();
    assert_eq!(mapped, 3);
    let failures = mismatches(&scene, 2);
    assert!(failures.is_empty(), "differ:\n{}", failures.join("\n"));
    let mut flat = radiant_scene::load_scene(&path).unwrap_or_else(|e| panic!("{e}"));
    flat.materials
        .normal_map
        .fill(radiant_scene::material::NO_NORMAL_MAP);
    let settings = RenderSettings {
        spp: 2,
        ..RenderSettings::default()
    };
    assert!(
        film(&flat, IntegratorKind::Loop, &settings)
            != film(&scene, IntegratorKind::Loop, &settings),
        "the normal maps changed nothing"
    );
}

/// Instances of a shape group (translated, rotated, non-uniformly scaled and mirrored), whose
/// hits the wavefront shades by the loop's scalar path: the same films, every strategy.
#[test]
fn wavefront_equals_loop_with_instances() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/mitsuba-xml/instance.xml");
    let scene = radiant_scene::load_scene(&path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scene.instances.as_ref().map(|i| i.tree.len()), Some(3));
    let failures = mismatches(&scene, 2);
    assert!(failures.is_empty(), "differ:\n{}", failures.join("\n"));
}

/// Masks (a bitmap opacity on a quad, constant ones on a cube and an analytic sphere): the
/// pass-through is drawn where both integrators draw it (`shading::mask`), so the films are the
/// same, every strategy. With the masks made opaque the films differ (the control: the
/// pass-through reaches the image).
#[test]
fn wavefront_equals_loop_with_masks() {
    use radiant_scene::material::Opacity;
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/mitsuba-xml/mask.xml");
    let scene = radiant_scene::load_scene(&path).unwrap_or_else(|e| panic!("{e}"));
    let masked = scene
        .materials
        .opacity
        .iter()
        .filter(|&&o| o != Opacity::Opaque)
        .count();
    assert_eq!(masked, 3);
    let failures = mismatches(&scene, 2);
    assert!(failures.is_empty(), "differ:\n{}", failures.join("\n"));
    let mut opaque = radiant_scene::load_scene(&path).unwrap_or_else(|e| panic!("{e}"));
    opaque.materials.opacity.fill(Opacity::Opaque);
    let settings = RenderSettings {
        spp: 2,
        ..RenderSettings::default()
    };
    assert!(
        film(&opaque, IntegratorKind::Loop, &settings)
            != film(&scene, IntegratorKind::Loop, &settings),
        "the masks changed nothing"
    );
}
