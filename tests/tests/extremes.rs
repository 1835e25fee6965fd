//! Numerical extremes: a light 1e-6 from a surface, roughness α = 1e-4, grazing cameras, and
//! scenes translated by 1e5. Each render must reject no sample (no NaN or inf reached the film)
//! and gain no energy: inside a furnace that emits 1 and reflects at most 0.8, the image mean may
//! not exceed 5 by more than 3 standard errors (nor any pixel by more than its Šidák-corrected
//! threshold).

use radiant_render::compare::sidak_two_sided_z_threshold;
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

/// No energy gain in a furnace whose exact radiance is Le / (1 − ρ) = 5: the image mean may not
/// exceed 5 by more than 3 standard errors, and no pixel-channel by more than the Šidák-corrected
/// threshold at α = 0.01 over all pixel-channels (a plain 3σ per pixel would fail ~0.13% of
/// them by chance: 4 of the 3072 of a 32 × 32 image).
fn assert_no_energy_gain(film: &radiant_render::film::Film) {
    let (mean, se) = (film.image_mean(), film.image_mean_standard_error().unwrap());
    for c in 0..3 {
        assert!(
            mean[c] <= 5.0 + 3.0 * se[c] + 1e-9,
            "image mean {} ± {}",
            mean[c],
            se[c]
        );
    }
    let z = sidak_two_sided_z_threshold(0.01, 3 * film.pixel_count());
    for y in 0..film.height() {
        for x in 0..film.width() {
            let (m, v) = (film.mean(x, y), film.variance_of_mean(x, y).unwrap());
            for c in 0..3 {
                assert!(
                    m[c] <= 5.0 + z * v[c].sqrt() + 1e-9,
                    "pixel ({x}, {y}): {} ± {} (threshold {z:.2}σ)",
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

/// The furnace moved 1e5 from the origin, where one ulp is 0.0078 (0.8% of the sphere's radius):
/// spawned rays are offset by the hit point's error bound (γ(7) · Σ|bi·pi| ≈ 0.04 per
/// coordinate, pbrt-v4 §6.8.6), not by a fixed 256 ulps (2 units, which put most continuation
/// and shadow rays outside the radius-1 sphere and gave an image mean of 1.36). The image must
/// gain no energy (mean ≤ 5 + 3σ) and its mean must be within 1% of 5.
///
/// Measured at 32 × 32 pixels and 128 spp (standard error 0.011): 4.968 at 1e5 against 5.005
/// for the same samples at the origin. The remaining −0.7% is the O(offset / distance) mismatch
/// between the two MIS techniques' densities for nearby light points, which start from the hit
/// point (light sampling) and from the offset origin (BSDF sampling) respectively: it vanishes
/// with the offset (at 1e3 the same render gives 5.004), and BSDF sampling alone gives the
/// identical 4.998 at both places.
#[test]
fn furnace_translated_by_1e5_gives_five() {
    let toml = camera("[100000, 100000, 100000]", "[100000, 100000, 99999]", 32)
        + "\n[[mesh]]\nfile = \"m.obj\"\ntransform = { translate = [100000, 100000, 100000] }\n";
    let scene = load(&toml, &furnace_obj(), &furnace_mtl(), "furnace.mtl");
    let film = render_clean(&scene, 128);
    assert_no_energy_gain(&film);
    let (mean, se) = (
        film.image_mean().element_sum() / 3.0,
        film.image_mean_standard_error().unwrap().element_sum() / 3.0,
    );
    assert!(
        mean <= 5.0 + 3.0 * se && (mean - 5.0).abs() <= 0.05,
        "image mean {mean} ± {se}, exact 5"
    );
}

#[test]
fn floor_and_light_translated_by_1e5() {
    let toml = camera("[100000, 100002, 100002]", "[100000, 100000, 100000]", 16)
        + "\n[[mesh]]\nfile = \"m.obj\"\ntransform = { translate = [100000, 100000, 100000] }\n\n[materials.light]\nemission = [5, 5, 5]\ntwo_sided = true\n";
    let scene = load(&toml, FLOOR_AND_LIGHT.as_bytes(), MTL.as_bytes(), "m.mtl");
    render_clean(&scene, 16);
}
