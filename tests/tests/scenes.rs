//! Every scene in `scenes/` loads, with the triangle, light and material counts its design
//! (scenes/generate.py and its scene.toml) gives. Triangle counts are recounted here from the OBJ
//! text, independently of the loader.

use radiant_scene::{MaterialKind, load_scene};
use std::path::{Path, PathBuf};

struct Expected {
    lights: usize,
    diffuse: usize,
    rough_conductor: usize,
    conductor: usize,
}

fn expected(scene: &str) -> Expected {
    let e = |lights, diffuse, rough_conductor, conductor| Expected {
        lights,
        diffuse,
        rough_conductor,
        conductor,
    };
    match scene {
        // white, red, green, light (black diffuse that emits).
        "cornell-box" => e(1, 4, 0, 0),
        // four plates (rough conductors), four lights and the backdrop (diffuse).
        "veach-mis" => e(4, 5, 4, 0),
        "furnace" => e(1, 1, 0, 0),
        // white, red, green and 64 lights.
        "many-lights" => e(64, 67, 0, 0),
        other => panic!("scenes/{other} has no expected counts in tests/tests/scenes.rs"),
    }
}

fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes")
}

/// Triangles in the OBJ files of a scene folder: a face of n corners makes n − 2.
fn triangles_in_objs(dir: &Path) -> usize {
    let mut total = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "obj") {
            let text = std::fs::read_to_string(&path).unwrap();
            total += text
                .lines()
                .filter(|l| l.starts_with("f "))
                .map(|l| l.split_whitespace().count() - 3)
                .sum::<usize>();
        }
    }
    total
}

#[test]
fn every_scene_loads_with_its_counts() {
    let mut seen = 0;
    for entry in std::fs::read_dir(scenes_dir()).unwrap() {
        let dir = entry.unwrap().path();
        if !dir.join("scene.toml").exists() {
            continue;
        }
        let name = dir.file_name().unwrap().to_string_lossy().into_owned();
        let want = expected(&name);
        let scene = load_scene(dir.join("scene.toml")).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            scene.mesh.triangle_count(),
            triangles_in_objs(&dir),
            "{name}: triangles"
        );
        assert_eq!(scene.lights.len(), want.lights, "{name}: lights");
        let m = &scene.materials;
        assert_eq!(
            m.count(MaterialKind::Diffuse),
            want.diffuse,
            "{name}: diffuse"
        );
        assert_eq!(
            m.count(MaterialKind::RoughConductor),
            want.rough_conductor,
            "{name}: rough"
        );
        assert_eq!(
            m.count(MaterialKind::Conductor),
            want.conductor,
            "{name}: mirror"
        );
        assert!(
            scene.lights.power.iter().all(|p| p.is_finite() && *p > 0.0),
            "{name}"
        );
        seen += 1;
    }
    assert_eq!(seen, 4, "expected the four scenes of the scene issue");
}

#[test]
fn many_lights_powers_span_three_orders_of_magnitude() {
    let scene = load_scene(scenes_dir().join("many-lights/scene.toml")).unwrap();
    let p = &scene.lights.power;
    let (lo, hi) = p
        .iter()
        .fold((f32::MAX, 0.0f32), |(lo, hi), &x| (lo.min(x), hi.max(x)));
    assert!(p.len() >= 64 && hi / lo >= 1000.0 * 0.999, "{lo} .. {hi}");
}

#[test]
fn veach_mis_lights_have_equal_power() {
    let scene = load_scene(scenes_dir().join("veach-mis/scene.toml")).unwrap();
    let p = &scene.lights.power;
    for &x in p {
        // Tessellated spheres: equal up to the icosphere's area deficit, the same at every radius.
        assert!((x / p[0] - 1.0).abs() < 1e-3, "{p:?}");
    }
    let radii: Vec<f32> = scene.lights.area.iter().map(|a| a.sqrt()).collect();
    assert!(radii[3] / radii[0] > 25.0, "radii span: {radii:?}");
}
