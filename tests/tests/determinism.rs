//! The same scene, strategy, seed and spp give a bit-identical EXR with 1 and with 2 threads, for
//! each integrator (also with delta lights and hidden emitters), and with splatted filters for any threads and passes; a different seed gives
//! a different file (so the comparison can fail).

use radiant_render::output::exr::{FilmChannels, RenderMetadata, write_film_exr};
use radiant_render::{IntegratorKind, RenderSettings, Strategy, render};
use radiant_scene::{Scene, load_scene};
use std::path::Path;

fn cornell() -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/cornell-box/scene.toml");
    let mut scene = load_scene(path).unwrap();
    scene.camera = scene.camera.with_resolution([48, 40]).unwrap();
    scene
}

fn exr_bytes(scene: &Scene, integrator: IntegratorKind, threads: usize, seed: u64) -> Vec<u8> {
    let settings = RenderSettings {
        strategy: Strategy::from_scene(&scene.render),
        integrator,
        spp: 4,
        seed,
        threads,
        ..RenderSettings::default()
    };
    film_bytes(&render(scene, &settings).unwrap(), &settings)
}

/// The EXR (statistics and exact moments) of `film`.
fn film_bytes(film: &radiant_render::film::Film, settings: &RenderSettings) -> Vec<u8> {
    let (integrator, seed) = (settings.integrator, settings.seed);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("image.exr");
    let metadata = RenderMetadata {
        spp: 4,
        seed,
        scene: "cornell-box".into(),
        strategy: settings.strategy.label(),
        integrator: integrator.name().into(),
        extra: Vec::new(),
    };
    write_film_exr(&path, film, &metadata, FilmChannels::Exact).unwrap();
    std::fs::read(&path).unwrap()
}

#[test]
fn one_and_two_threads_write_the_same_exr() {
    let scene = cornell();
    for integrator in [
        IntegratorKind::Loop,
        IntegratorKind::RecursiveV0,
        IntegratorKind::Wavefront,
    ] {
        let one = exr_bytes(&scene, integrator, 1, 9);
        let two = exr_bytes(&scene, integrator, 2, 9);
        assert!(
            one == two,
            "{} differs between 1 and 2 threads",
            integrator.name()
        );
        assert!(
            one != exr_bytes(&scene, integrator, 2, 10),
            "the seed must change the image"
        );
    }
}

/// Delta lights and `hide_emitters` (camera rays through an emitting ball): the same EXR with 1
/// and 2 threads for each integrator; another seed differs.
#[test]
fn delta_lights_and_hidden_emitters_are_the_same_for_any_threads() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/mitsuba-xml/hide_emitters.xml");
    let scene = load_scene(path).unwrap_or_else(|e| panic!("{e}"));
    assert!(scene.lights.has_delta() && scene.render.hide_emitters == Some(true));
    for integrator in [
        IntegratorKind::Loop,
        IntegratorKind::RecursiveV0,
        IntegratorKind::Wavefront,
    ] {
        let one = exr_bytes(&scene, integrator, 1, 9);
        assert!(
            one == exr_bytes(&scene, integrator, 2, 9),
            "{} differs between 1 and 2 threads",
            integrator.name()
        );
        assert!(
            one != exr_bytes(&scene, integrator, 2, 10),
            "the seed must change the image"
        );
    }
}

/// Splatted filters (tent and Gaussian, whose splats cross tile borders): the same EXR for 1, 2
/// and 3 threads, for a render in passes (1 + 2 + 3 spp) and for one resumed from its 3-spp
/// film, on both integrators; another seed differs.
#[test]
fn splatting_is_the_same_for_any_threads_and_passes() {
    use radiant_render::control::RenderControl;
    use radiant_render::progressive::ProgressiveRender;
    use radiant_render::strategy::{PixelFilter, Reconstruction};
    let scene = cornell();
    for pixel_filter in [PixelFilter::TENT, PixelFilter::GAUSSIAN] {
        for integrator in [IntegratorKind::Loop, IntegratorKind::Wavefront] {
            let settings = |threads, seed| RenderSettings {
                strategy: Strategy {
                    pixel_filter,
                    reconstruction: Reconstruction::Splat,
                    ..Strategy::from_scene(&scene.render)
                },
                integrator,
                spp: 6,
                seed,
                threads,
                ..RenderSettings::default()
            };
            let one = settings(1, 9);
            let straight = film_bytes(&render(&scene, &one).unwrap(), &one);
            for threads in [2, 3] {
                let s = settings(threads, 9);
                let label = format!("{pixel_filter:?} {} {threads} threads", integrator.name());
                assert!(
                    film_bytes(&render(&scene, &s).unwrap(), &s) == straight,
                    "{label}"
                );
                let control = RenderControl::new();
                let mut passes = ProgressiveRender::new(&scene, &s).unwrap();
                for spp in [1, 2] {
                    assert!(passes.run_pass(spp, &control));
                }
                let mut resumed = ProgressiveRender::new(&scene, &s).unwrap();
                resumed.resume_from(&passes.film(), 3).unwrap();
                assert!(passes.run_pass(3, &control) && resumed.run_pass(3, &control));
                assert!(
                    film_bytes(&passes.film(), &s) == straight,
                    "{label}: passes"
                );
                assert!(
                    film_bytes(&resumed.film(), &s) == straight,
                    "{label}: resume"
                );
            }
            let other = settings(2, 10);
            assert!(film_bytes(&render(&scene, &other).unwrap(), &other) != straight);
        }
    }
}
