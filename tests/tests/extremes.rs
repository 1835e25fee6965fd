//! Numerical extremes: a light 1e-6 from a surface, roughness α = 1e-4, grazing cameras, and
//! scenes translated by 1e5. Each render must reject no sample (no NaN or inf reached the film)
//! and gain no energy: inside a furnace that emits 1 and reflects at most 0.8, the image mean may
//! not exceed 5 by more than 3 standard errors (nor any pixel by more than its Šidák-corrected
//! threshold).
//!
//! The floor-and-light scenes are also held to an analytic image mean ([`analytic_mean`]): the
//! square light 1e-6 above the floor emits Le = 5 and reflects nothing, so a camera ray that
//! meets an emitting face carries 5, one that meets the floor at q carries ρ·Le·F(q) (F the
//! view factor from q to the light's lower face, in closed form), and the rest 0. The film is
//! integrated in f64 on a fine grid of camera rays, intersected with the two planes here (not by
//! Radiant's geometry), and each render's mean must lie within 3σ (+ the grid's error) of it.

use glam::{DVec3, Vec2};
use radiant_render::compare::sidak_two_sided_z_threshold;
use radiant_render::{IntegratorKind, RenderSettings, Strategy, render};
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
    render_clean_with(scene, spp, IntegratorKind::Loop)
}

/// [`render_clean`] with `integrator`.
fn render_clean_with(
    scene: &Scene,
    spp: u32,
    integrator: IntegratorKind,
) -> radiant_render::film::Film {
    let settings = RenderSettings {
        strategy: Strategy::from_scene(&scene.render),
        spp,
        seed: 4,
        integrator,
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

/// Height of the light above the floor in `FLOOR_AND_LIGHT`, the floor's half width, Le and ρ
/// (`MTL`).
const H: f64 = 1e-6;
const FLOOR_HALF: f64 = 1.0;
const LE: f64 = 5.0;
const RHO: f64 = 0.8;

/// The view factor from a floor point to the part of the plane y = h above [0, a] × [0, b]
/// (from the point), for signed a and b: the closed form for a rectangle with a corner over the
/// point (Howell's catalogue, C-14: (1/2π)[A/√(1+A²)·atan(B/√(1+A²)) + (A ↔ B)], A = a/h, B = b/h),
/// odd in each extent.
fn corner_factor(a: f64, b: f64, h: f64) -> f64 {
    let (x, y) = (a.abs() / h, b.abs() / h);
    let term = |x: f64, y: f64| x / (1.0 + x * x).sqrt() * (y / (1.0 + x * x).sqrt()).atan();
    a.signum() * b.signum() * (term(x, y) + term(y, x)) / (2.0 * core::f64::consts::PI)
}

/// The view factor from floor point (x, z) to the light's lower face, at height h with half
/// width `half`.
fn light_factor(x: f64, z: f64, (h, half): (f64, f64)) -> f64 {
    let (x0, x1, z0, z1) = (-half - x, half - x, -half - z, half - z);
    let f = |a, b| corner_factor(a, b, h);
    f(x1, z1) - f(x0, z1) - f(x1, z0) + f(x0, z0)
}

/// The radiance along the ray from `o` (relative to the scene's origin) in direction `d`: the
/// light's faces at y = h, |x|, |z| ≤ half (the lower one emits; the upper one too if
/// `two_sided`), else the floor at y = 0 lit by the light's lower face, else 0.
fn analytic_radiance(o: DVec3, d: DVec3, light: (f64, f64), two_sided: bool) -> f64 {
    let inside = |p: DVec3, half: f64| p.x.abs() <= half && p.z.abs() <= half;
    let h = light.0;
    let t_light = (h - o.y) / d.y;
    if t_light > 0.0 && inside(o + t_light * d, light.1) {
        let from_below = o.y < h;
        return if from_below || two_sided { LE } else { 0.0 };
    }
    let t_floor = -o.y / d.y;
    if t_floor > 0.0 {
        let q = o + t_floor * d;
        if inside(q, FLOOR_HALF) && o.y > 0.0 {
            return RHO * LE * light_factor(q.x, q.z, light);
        }
    }
    0.0
}

/// The exact image mean of a floor-and-light scene translated by `at`, its light at height h
/// with the half width its f32 vertices hold (0.3 at the origin, 0.296875 at 1e5), integrated
/// over the film with `grid` × `grid` camera rays per pixel (box filter: uniform in the pixel).
fn analytic_mean(scene: &Scene, at: DVec3, h: f64, two_sided: bool, grid: u32) -> f64 {
    let light = scene.mesh.triangle_count() - 1;
    let half = scene.mesh.corners(light)[1].x as f64 - at.x;
    let light = (h, half);
    let camera = &scene.camera;
    let [w, rows] = camera.resolution;
    let o = camera.position.as_dvec3() - at;
    let mut sum = 0.0;
    for py in 0..rows * grid {
        for px in 0..w * grid {
            let film = Vec2::new(
                (px as f32 + 0.5) / grid as f32,
                (py as f32 + 0.5) / grid as f32,
            );
            sum += analytic_radiance(o, camera.direction(film).as_dvec3(), light, two_sided);
        }
    }
    sum / f64::from(w * rows * grid * grid)
}

/// Whether the film's grey image mean is within 3σ + `slack` of the analytic mean.
fn assert_analytic(film: &radiant_render::film::Film, exact: f64, slack: f64, label: &str) {
    let (mean, se) = (
        film.image_mean().element_sum() / 3.0,
        film.image_mean_standard_error().unwrap().element_sum() / 3.0,
    );
    println!("{label}: mean {mean:.6} ± {se:.6}, analytic {exact:.6}");
    assert!(
        (mean - exact).abs() <= 3.0 * se + slack,
        "{label}: mean {mean} ± {se}, analytic {exact}"
    );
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
    // Analytic: the floor outside the light sees its lower face only edge-on (F ≤ H²/(4r²) at a
    // distance r from its edge), so the image mean is ~1e-7.
    let exact = analytic_mean(&scene, DVec3::ZERO, H, false, 64);
    assert_analytic(&film, exact, 1e-4, "a micron above");
    // Control: the light's back emitting too (a two-sided light, seen from above) fails the
    // same comparison.
    let toml = toml + "\n[materials.light]\nemission = [5, 5, 5]\ntwo_sided = true\n";
    let scene = load(&toml, FLOOR_AND_LIGHT.as_bytes(), MTL.as_bytes(), "m.mtl");
    let lit = render_clean(&scene, 16);
    let (mean, se) = (
        lit.image_mean().element_sum() / 3.0,
        lit.image_mean_standard_error().unwrap().element_sum() / 3.0,
    );
    println!("control, two-sided: {mean:.4} ± {se:.4}");
    assert!((mean - exact).abs() > 3.0 * se + 1e-4, "{mean} ± {se}");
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
        // 1024 spp: the light covers 8.5e-5 of the third camera's film, about 22 of its
        // 262 144 camera samples (at 64 spp, 1.4: no hit at all, a zero mean with a zero
        // error, for one seed in four).
        let film = render_clean(&scene, 1024);
        let exact = analytic_mean(&scene, DVec3::ZERO, H, true, 256);
        assert_analytic(
            &film,
            exact,
            2e-3 * exact + 1e-4,
            &format!("grazing from {position}"),
        );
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
/// gain no energy and its mean must be within 3σ of 5, two-sided, and within 1%: the bound of
/// the furnace at the origin, with both integrators.
///
/// Measured at 32 × 32 pixels and 128 spp (standard error 0.011): 5.0045 (+0.4σ). It was 4.968
/// (−2.9σ) while light sampling measured its densities from the hit point and direction
/// sampling from the offset origin: the two MIS techniques then estimated integrals that differ
/// by O(offset / distance) for nearby light points (BSDF sampling alone gave 4.998 at both
/// places). Light sampling now measures from the offset origin too.
#[test]
fn furnace_translated_by_1e5_gives_five() {
    let toml = camera("[100000, 100000, 100000]", "[100000, 100000, 99999]", 32)
        + "\n[[mesh]]\nfile = \"m.obj\"\ntransform = { translate = [100000, 100000, 100000] }\n";
    let scene = load(&toml, &furnace_obj(), &furnace_mtl(), "furnace.mtl");
    for integrator in [IntegratorKind::Loop, IntegratorKind::Wavefront] {
        let film = render_clean_with(&scene, 128, integrator);
        assert_no_energy_gain(&film);
        let (mean, se) = (
            film.image_mean().element_sum() / 3.0,
            film.image_mean_standard_error().unwrap().element_sum() / 3.0,
        );
        println!("{}: image mean {mean:.4} ± {se:.4}", integrator.name());
        assert!(
            mean <= 5.0 + 3.0 * se && (mean - 5.0).abs() <= 0.05,
            "image mean {mean} ± {se}, exact 5"
        );
        assert!(
            (mean - 5.0).abs() <= 3.0 * se,
            "{}: image mean {mean} ± {se}, exact 5",
            integrator.name()
        );
    }
}

#[test]
fn floor_and_light_translated_by_1e5() {
    let toml = camera("[100000, 100002, 100002]", "[100000, 100000, 100000]", 16)
        + "\n[[mesh]]\nfile = \"m.obj\"\ntransform = { translate = [100000, 100000, 100000] }\n\n[materials.light]\nemission = [5, 5, 5]\ntwo_sided = true\n";
    let scene = load(&toml, FLOOR_AND_LIGHT.as_bytes(), MTL.as_bytes(), "m.mtl");
    render_clean(&scene, 16);
    // At 1e5 the light's 1e-6 rounds away (one ulp is 0.0078): light and floor are coplanar in
    // f32 and which one a ray sees is a tie, so there is no analytic image. Lifted to 0.0625 (8
    // ulps), the scene has one, and the render must meet it, as at the origin.
    let lifted = FLOOR_AND_LIGHT.replace("1e-6", "0.0625");
    let scene = load(&toml, lifted.as_bytes(), MTL.as_bytes(), "m.mtl");
    let film = render_clean(&scene, 64);
    let exact = analytic_mean(&scene, DVec3::splat(1e5), 0.0625, true, 64);
    assert_analytic(
        &film,
        exact,
        2e-3 * exact + 1e-4,
        "floor and light 0.0625 apart at 1e5",
    );
    let at_origin = toml.replace("100000", "0").replace("100002", "2");
    let scene = load(&at_origin, lifted.as_bytes(), MTL.as_bytes(), "m.mtl");
    let film = render_clean(&scene, 64);
    let exact = analytic_mean(&scene, DVec3::ZERO, 0.0625, true, 64);
    assert_analytic(&film, exact, 2e-3 * exact + 1e-4, "the same at the origin");
}
