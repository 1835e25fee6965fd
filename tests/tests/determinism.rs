//! The same scene, strategy, seed and spp give a bit-identical EXR with 1 and with 2 threads, for
//! each integrator; a different seed gives a different file (so the comparison can fail).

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
    let film = render(scene, &settings).unwrap();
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
    write_film_exr(&path, &film, &metadata, FilmChannels::MeanAndStatistics).unwrap();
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
