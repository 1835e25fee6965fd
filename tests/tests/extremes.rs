//! Numerical extremes: a light 1e-6 from a surface, roughness α = 1e-4, grazing cameras, and
//! scenes translated by 1e5. Each render must reject no sample (no NaN or inf reached the film)
//! and gain no energy: inside a furnace that emits 1 and reflects at most 0.8, no pixel mean may
//! exceed 5 by more than 3 standard errors.

use radiant_render::{RenderSettings, Strategy, render};
use radiant_scene::load::MemoryFiles;
use radiant_scene::{Scene, load_scene_from};
use std::path::Path;

const FLOOR_AND_LIGHT: &str = "\
mtllib m.mtl
o floor
v -1 0 -1
v -1 0 1
v 1 0 1
v 1 0 -1
usemtl white
f 1 2 3 4
o light
v -0.3 1e-6 -0.3
v 0.3 1e-6 -0.3
v 0.3 1e-6 0.3
v -0.3 1e-6 0.3
usemtl light
f 5 6 7 8
";

const MTL: &str = "newmtl white\nKd 0.8 0.8 0.8\nnewmtl light\nKd 0 0 0\nKe 5 5 5\n";

fn furnace_obj() -> Vec<u8> {
    std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/furnace/furnace.obj"))
        .unwrap()
}

fn furnace_mtl() -> Vec<u8> {
    std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/furnace/furnace.mtl"))
        .unwrap()
}

fn load(toml: &str, obj: &[u8], mtl: &[u8], mtl_name: &str) -> Scene {
    let mut files = MemoryFiles::default();
    files
        .insert("x/scene.toml", toml)
        .insert("x/m.obj", obj)
        .insert(format!("x/{mtl_name}"), mtl);
    load_scene_from(Path::new("x/scene.toml"), &files).unwrap_or_else(|e| panic!("{e}"))
}

/// Renders and checks that no sample was rejected; returns the film.
fn render_clean(scene: &Scene, spp: u32) -> radiant_render::film::Film {
    let settings = RenderSettings {
        strategy: Strategy::from_scene(&scene.render),
        spp,
        seed: 4,
        ..RenderSettings::default()
    };
    let film = render(scene, &settings).unwrap();
    assert_eq!(
        film.total_rejected(),
        0,
        "non-finite samples reached the film"
    );
    for y in 0..film.height() {
        for x in 0..film.width() {
            assert!(film.mean(x, y).is_finite(), "pixel ({x}, {y})");
        }
    }
    film
}

/// No pixel of a furnace may exceed Le / (1 − ρ) = 5 by more than 3σ.
fn assert_no_energy_gain(film: &radiant_render::film::Film) {
    for y in 0..film.height() {
        for x in 0..film.width() {
            let (m, v) = (film.mean(x, y), film.variance_of_mean(x, y).unwrap());
            for c in 0..3 {
                assert!(
                    m[c] <= 5.0 + 3.0 * v[c].sqrt() + 1e-9,
                    "pixel ({x}, {y}): {} ± {}",
                    m[c],
                    v[c].sqrt()
                );
            }
        }
    }
}

fn camera(position: &str, look_at: &str, res: u32) -> String {
    format!(
        "[camera]\nposition = {position}\nlook_at = {look_at}\nfov = 60\nresolution = [{res}, {res}]\n"
    )
}

#[test]
fn light_a_micron_above_a_surface() {
    let toml = camera("[0, 2, 2]", "[0, 0, 0]", 24) + "\n[[mesh]]\nfile = \"m.obj\"\n";
    let scene = load(&toml, FLOOR_AND_LIGHT.as_bytes(), MTL.as_bytes(), "m.mtl");
    let film = render_clean(&scene, 16);
    // The light faces down onto the floor 1e-6 below: from above the camera sees its back (black)
    // and the floor around it lit by nothing else, so the image must be dark but finite.
    assert!(film.image_mean().max_element() < 1.0);
}

#[test]
fn grazing_cameras() {
    for (position, look_at) in [
        ("[0, 1e-4, 3]", "[0, 0, -3]"),
        ("[0, 1e-7, 0.5]", "[0, 1e-7, -3]"),
        ("[3, 0.01, 0]", "[-3, 0, 0]"),
    ] {
        let toml = camera(position, look_at, 16)
            + "\n[[mesh]]\nfile = \"m.obj\"\n\n[materials.light]\nemission = [5, 5, 5]\ntwo_sided = true\n";
        let scene = load(&toml, FLOOR_AND_LIGHT.as_bytes(), MTL.as_bytes(), "m.mtl");
        render_clean(&scene, 16);
    }
}

#[test]
fn alpha_1e_minus_4_furnace_gains_no_energy() {
    let toml = camera("[0, 0, 0]", "[0, 0, -1]", 12)
        + "\n[render]\nmax_depth = 200\n\n[[mesh]]\nfile = \"m.obj\"\n\n[materials.furnace]\ntype = \"rough_conductor\"\nalpha = 1e-4\nspecular_reflectance = [0.8, 0.8, 0.8]\nemission = [1, 1, 1]\n";
    let scene = load(&toml, &furnace_obj(), &furnace_mtl(), "furnace.mtl");
    let film = render_clean(&scene, 64);
    assert_no_energy_gain(&film);
}

/// Known issue (issue 5, open): the image mean here is 1.36, not 5. At 1e5 one ulp is 0.0078,
/// and `offset_ray_origin`'s 256 ulps per unit normal (Wächter & Binder's constant) push a new
/// ray's origin up to 2 units off a sphere of radius 1, so most continuation and shadow rays
/// start outside the furnace. An offset scaled to the hit point's actual error bound (pbrt-v4's
/// pError) would fix it; until then this test checks what the issue asks: no NaN or inf, and no
/// energy gain.
#[test]
fn furnace_translated_by_1e5_gains_no_energy() {
    let toml = camera("[100000, 100000, 100000]", "[100000, 100000, 99999]", 12)
        + "\n[[mesh]]\nfile = \"m.obj\"\ntransform = { translate = [100000, 100000, 100000] }\n";
    let scene = load(&toml, &furnace_obj(), &furnace_mtl(), "furnace.mtl");
    let film = render_clean(&scene, 64);
    assert_no_energy_gain(&film);
}

#[test]
fn floor_and_light_translated_by_1e5() {
    let toml = camera("[100000, 100002, 100002]", "[100000, 100000, 100000]", 16)
        + "\n[[mesh]]\nfile = \"m.obj\"\ntransform = { translate = [100000, 100000, 100000] }\n\n[materials.light]\nemission = [5, 5, 5]\ntwo_sided = true\n";
    let scene = load(&toml, FLOOR_AND_LIGHT.as_bytes(), MTL.as_bytes(), "m.mtl");
    render_clean(&scene, 16);
}
