//! The furnace split into lights of unequal power, with an exact answer.
//!
//! `scenes/furnace`'s closed sphere, its faces grouped by the height z of their centroids into
//! three shapes, each a light: part i emits Le_i and reflects diffusely with albedo
//! ρ_i = 1 − Le_i / 5. Then L = 5 is the fixed point of the rendering equation everywhere, for
//! any closed surface: L(x, ωo) = Le(x) + ρ(x)/π · ∫ 5 cosθ dω = Le(x) + 5 ρ(x) = 5. The parts'
//! powers Φ_i = π·A_i·Le_i differ by a factor of ~70, so uniform, power and all-light selection
//! are different estimators of the same value.
//!
//! With at most d segments per path the error is e_d(x) = ρ(x) · (mean of e_{d−1} seen from x),
//! e_0 = 5 ρ, so it is at most 5 · max(ρ)^(d+1) = 5 · 0.8^(d+1) (1e-3 relative at d = 30, below
//! f32 rounding at d = 60).

use radiant_scene::load::MemoryFiles;
use radiant_scene::{Scene, load_scene_from};
use std::fmt::Write;
use std::path::Path;

/// The exact radiance everywhere.
pub const EXACT: f64 = 5.0;

/// The parts: faces whose centroid z is below `z_below` (first match), their Le (grey) and
/// albedo 1 − Le/5. The camera looks along −z with a 60° field of view, so it sees only the
/// first part. Their areas are about 0.2, 0.75 and 0.05 of the sphere: Φ ≈ 0.2 : 3.4 : 0.05.
pub const PARTS: [(f64, f64); 3] = [(-0.6, 1.0), (0.9, 4.5), (f64::INFINITY, 1.0)];

/// The split furnace at `resolution`, built from `scenes/furnace/furnace.obj` in memory.
pub fn split_furnace(resolution: [u32; 2]) -> Scene {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/furnace");
    let obj = std::fs::read_to_string(dir.join("furnace.obj")).unwrap();
    let vertices: Vec<[f64; 3]> = obj
        .lines()
        .filter_map(|l| l.strip_prefix("v "))
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2]]
        })
        .collect();
    let mut groups = vec![String::new(); PARTS.len()];
    for face in obj.lines().filter(|l| l.starts_with("f ")) {
        let z: f64 = face[2..]
            .split_whitespace()
            .map(|i| vertices[i.parse::<usize>().unwrap() - 1][2])
            .sum::<f64>()
            / 3.0;
        let part = PARTS.iter().position(|&(below, _)| z < below).unwrap();
        writeln!(groups[part], "{face}").unwrap();
    }
    let mut text = String::from("mtllib split.mtl\n");
    let mut mtl = String::new();
    for v in &vertices {
        writeln!(text, "v {} {} {}", v[0], v[1], v[2]).unwrap();
    }
    for (i, (faces, &(_, le))) in groups.iter().zip(&PARTS).enumerate() {
        assert!(!faces.is_empty(), "part {i} has no faces");
        write!(text, "o part{i}\nusemtl part{i}\n{faces}").unwrap();
        let rho = 1.0 - le / EXACT;
        writeln!(
            mtl,
            "newmtl part{i}\nKd {rho} {rho} {rho}\nKe {le} {le} {le}"
        )
        .unwrap();
    }
    let toml = format!(
        "[camera]\nposition = [0.0, 0.0, 0.0]\nlook_at = [0.0, 0.0, -1.0]\nfov = 60\n\
         resolution = [{}, {}]\n\n[render]\nspp = 16\nmax_depth = 1000\n\n\
         [[mesh]]\nfile = \"split.obj\"\n",
        resolution[0], resolution[1]
    );
    let mut files = MemoryFiles::default();
    files
        .insert("/split/scene.toml", toml)
        .insert("/split/split.obj", text)
        .insert("/split/split.mtl", mtl);
    let scene = load_scene_from(Path::new("/split/scene.toml"), &files).unwrap();
    assert_eq!(scene.lights.len(), PARTS.len());
    scene
}
