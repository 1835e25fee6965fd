//! Triangle lights sampled by solid angle (`LightMeasure::SolidAngle`, Arvo 1995, where
//! pbrt-v4's rule says it pays) against sampling by area (`LightMeasure::Area`).
//!
//! - The density a light sample reports is the one `emission_weight` takes for a
//!   direction-sampled ray that hits the same point (`triangle_light_pdf`), under both measures;
//!   the control pairs a solid-angle sample with the area rule's density and is told apart.
//! - χ² of the directions `sample_light` draws (one light, every uniform) at a point 0.3 below a
//!   big light of three triangles of unequal area, against `triangle_light_pdf`; the control
//!   leaves out the triangle's pick probability A_t/A in the density and is rejected.
//! - Renders by both measures (light sampling alone, and MIS) agree pixel by pixel with an
//!   area-sampled reference at 4× the samples, on that scene and the Cornell box; the control,
//!   solid-angle sampling whose density omits A_t/A (`Fault::OmitTrianglePick`), is rejected.

use glam::{Vec2, Vec3};
use radiant_geometry::{Ray, offset_ray_origin_with_error};
use radiant_render::IntegratorKind;
use radiant_render::compare::{sidak_level, z_test_films};
use radiant_render::film::Film;
use radiant_render::render::{RenderSettings, render};
use radiant_render::shading::light_sampling::{
    LightSampleUniforms, emission_weight, sample_light, triangle_light_pdf, triangle_solid_angle,
};
use radiant_render::shading::surface::{SurfaceHit, surface_hit};
use radiant_render::strategy::{DirectLighting, Fault, LightMeasure, Strategy};
use radiant_sampling::sampler::{IndependentSampler, Sampler};
use radiant_sampling::testing::{ChiSquareTest, SphereDomain};
use radiant_scene::load::MemoryFiles;
use radiant_scene::{Scene, load_scene, load_scene_from};
use std::path::Path;

/// A diffuse floor (y = 0, 4 × 4) under a one-sided light facing down at y = 0.3 that covers
/// [−1, 1]² in three triangles of areas 2, 0.5 and 1.5 (pick probabilities 1/2, 1/8, 3/8).
fn near_light_scene() -> Scene {
    let obj = "\
mtllib s.mtl
o floor
v -2 0 -2
v -2 0 2
v 2 0 2
v 2 0 -2
usemtl white
f 1 2 3 4
o light
v -1 0.3 -1
v 1 0.3 -1
v 1 0.3 1
v -1 0.3 1
v 0.5 0.3 1
usemtl lamp
f 5 6 7
f 5 7 9
f 5 9 8
";
    let mtl = "newmtl white\nKd 0.6 0.6 0.6\nnewmtl lamp\nKd 0 0 0\nKe 3 2 1\n";
    let toml = "[camera]\nposition = [0, 0.2, 2.5]\nlook_at = [0, 0, 0]\nfov = 50\n\
                resolution = [8, 6]\n\n[render]\nspp = 4\nmax_depth = 2\n\n\
                [[mesh]]\nfile = \"s.obj\"\n";
    let mut files = MemoryFiles::default();
    files
        .insert("s/scene.toml", toml)
        .insert("s/s.obj", obj)
        .insert("s/s.mtl", mtl);
    load_scene_from(Path::new("s/scene.toml"), &files).unwrap_or_else(|e| panic!("{e}"))
}

fn cornell_box() -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/cornell-box/scene.toml");
    load_scene(path).unwrap()
}

fn strategy(direct: DirectLighting, light_measure: LightMeasure) -> Strategy {
    Strategy {
        direct,
        light_measure,
        ..Strategy::default()
    }
}

/// The surface hit of the ray from `from` along `d` (which must hit something).
fn hit_from(scene: &Scene, from: Vec3, d: Vec3) -> SurfaceHit {
    let d = d.normalize();
    let hit = scene
        .bvh
        .intersect(&Ray::new(from, d))
        .expect("the ray hits");
    surface_hit(scene, d, &hit)
}

/// The offset origin light samples at `s` are measured from (`sample_light`'s).
fn origin(s: &SurfaceHit) -> Vec3 {
    offset_ray_origin_with_error(s.p, s.p_error, s.ng)
}

/// The emission side's density of the direction `w` from the origin `o` of `s`: the first hit
/// along it, if it is on `light`, and `triangle_light_pdf` there (pick probability 1).
fn emission_pdf(scene: &Scene, strategy: &Strategy, light: u32, o: Vec3, w: Vec3) -> f64 {
    let Some(hit) = scene.bvh.intersect(&Ray::new(o, w)) else {
        return 0.0;
    };
    let at = surface_hit(scene, w, &hit);
    if at.light != Some(light) {
        return 0.0;
    }
    triangle_light_pdf(scene, strategy, light, 1.0, o, &at) as f64
}

/// Shading points (a ray's first hit) of the near-light scene and the Cornell box.
fn shading_points() -> Vec<(&'static str, Scene, Vec<SurfaceHit>)> {
    let near = near_light_scene();
    let down = Vec3::new(0.0, -1.0, 0.0);
    let near_points = [
        (0.0, 0.0),
        (0.9, 0.9),
        (-0.7, 0.95),
        (1.5, -1.5),
        (1.9, 1.9),
    ]
    .map(|(x, z)| hit_from(&near, Vec3::new(x, 0.1, z), down))
    .to_vec();
    let cornell = cornell_box();
    let cornell_points = [
        (Vec3::new(0.1, 0.3, 0.45), down),
        (Vec3::new(0.278, 0.45, 0.3), Vec3::X),
        (Vec3::new(0.278, 0.54, 0.3), -Vec3::X),
        (Vec3::new(0.278, 0.3, 0.3), Vec3::Z),
    ]
    .map(|(from, d)| hit_from(&cornell, from, d))
    .to_vec();
    vec![
        ("near", near, near_points),
        ("cornell", cornell, cornell_points),
    ]
}

#[test]
fn the_light_sample_density_is_the_emission_side_density_under_both_measures() {
    let mut sampler = IndependentSampler::new(0, 0, 0x50_4446);
    for (name, scene, points) in shading_points() {
        for measure in [LightMeasure::Area, LightMeasure::SolidAngle] {
            let st = strategy(DirectLighting::MisBalance, measure);
            let (mut compared, mut by_solid_angle, mut worst) = (0, 0, 0.0f64);
            // The control: solid-angle samples against the area rule's density.
            let area = strategy(DirectLighting::MisBalance, LightMeasure::Area);
            let mut control_worst = 0.0f64;
            for s in &points {
                let o = origin(s);
                for _ in 0..2000 {
                    let u = LightSampleUniforms::draw(&mut sampler);
                    let Some(ls) = sample_light(&scene, &st, s, 0, 1.0, &u) else {
                        continue;
                    };
                    let w = (ls.p - o).normalize();
                    let hit = scene.bvh.intersect(&Ray::new(o, w)).expect("the light");
                    let at = surface_hit(&scene, w, &hit);
                    if at.light != Some(0) {
                        continue; // occluded: no emission-side hit to compare with
                    }
                    let corners = scene.mesh.corners(at.triangle as usize);
                    by_solid_angle += usize::from(triangle_solid_angle(&st, corners, o).is_some());
                    let pdf = triangle_light_pdf(&scene, &st, 0, 1.0, o, &at);
                    let rel = ((pdf - ls.pdf) / ls.pdf).abs() as f64;
                    worst = worst.max(rel);
                    assert!(rel < 1e-4, "{name} {measure:?}: {} vs {pdf}", ls.pdf);
                    // emission_weight with the direction technique at the same density: 1/2.
                    let weight = emission_weight(&scene, &st, 0, ls.pdf, false, o, &at);
                    assert!(
                        (weight - 0.5).abs() < 1e-4,
                        "{name} {measure:?}: w = {weight}"
                    );
                    let wrong = triangle_light_pdf(&scene, &area, 0, 1.0, o, &at);
                    control_worst = control_worst.max(((wrong - ls.pdf) / ls.pdf).abs() as f64);
                    compared += 1;
                }
            }
            println!(
                "{name} {measure:?}: {compared} compared, {by_solid_angle} by solid angle, \
                 largest relative difference {worst:.2e}, control {control_worst:.2e}"
            );
            assert!(compared > 1000, "{name} {measure:?}: {compared}");
            match measure {
                LightMeasure::Area => assert_eq!(by_solid_angle, 0),
                LightMeasure::SolidAngle => {
                    assert!(by_solid_angle > 0, "{name}: no solid-angle sample");
                    assert!(control_worst > 1e-2, "{name}: control {control_worst}");
                }
            }
        }
    }
}

/// χ² of the directions `sample_light` draws from the floor point under the light's corner
/// (0.9, 0, 0.9) against `pdf_strategy`'s emission-side density.
fn direction_chi2(
    measure: LightMeasure,
    pdf_strategy: Strategy,
) -> radiant_sampling::testing::ChiSquareOutcome {
    let scene = near_light_scene();
    let s = hit_from(&scene, Vec3::new(0.9, 0.1, 0.9), -Vec3::Y);
    let o = origin(&s);
    let st = strategy(DirectLighting::Light, measure);
    let mut triangle_u = IndependentSampler::new(0, 0, 0x0074_7269);
    ChiSquareTest::new(SphereDomain).with_samples(400_000).run(
        |point: Vec2| {
            let u = LightSampleUniforms {
                select: 0.0,
                triangle: triangle_u.next_f64(),
                point,
            };
            sample_light(&scene, &st, &s, 0, 1.0, &u).map(|ls| (ls.p - o).normalize())
        },
        |w| emission_pdf(&scene, &pdf_strategy, 0, o, w),
    )
}

#[test]
fn light_sample_directions_follow_their_density() {
    // Two tests at 1% Šidák-corrected; the control is not counted.
    for measure in [LightMeasure::Area, LightMeasure::SolidAngle] {
        let outcome = direction_chi2(measure, strategy(DirectLighting::Light, measure));
        println!("{measure:?}: {outcome}");
        assert!(outcome.passes(0.01, 2), "{measure:?}: {outcome}");
    }
    // Negative control: the density without the triangle's pick probability A_t/A.
    let control = Strategy {
        fault: Fault::OmitTrianglePick,
        ..strategy(DirectLighting::Light, LightMeasure::SolidAngle)
    };
    let outcome = direction_chi2(LightMeasure::SolidAngle, control);
    println!("control: {outcome}");
    assert!(!outcome.passes(0.01, 2), "control: {outcome}");
}

const SPP: u32 = 1024;
const REFERENCE_SPP: u32 = 4 * SPP;
/// Films z-tested against each scene's reference (four per scene, two scenes), each at
/// 1 − 0.99^(1/8) (Šidák again over pixel-channels inside `z_test_films`).
const FILMS: usize = 8;
const MIN_PASS_FRACTION: f64 = 0.99;

fn film(
    scene: &Scene,
    strategy: Strategy,
    integrator: IntegratorKind,
    spp: u32,
    seed: u64,
) -> Film {
    let settings = RenderSettings {
        strategy: Strategy {
            max_depth: 3,
            ..strategy
        },
        integrator,
        spp,
        seed,
        ..RenderSettings::default()
    };
    let film = render(scene, &settings).unwrap();
    assert_eq!(film.total_rejected(), 0);
    film
}

#[test]
fn renders_by_either_measure_agree_and_the_omitted_triangle_pick_is_rejected() {
    let mut cornell = cornell_box();
    cornell.camera = cornell.camera.with_resolution([6, 6]).unwrap();
    for (name, scene) in [("near", near_light_scene()), ("cornell", cornell)] {
        let reference = film(
            &scene,
            strategy(DirectLighting::Light, LightMeasure::Area),
            IntegratorKind::Loop,
            REFERENCE_SPP,
            1,
        );
        let cases = [
            (
                DirectLighting::Light,
                LightMeasure::SolidAngle,
                IntegratorKind::Loop,
            ),
            (
                DirectLighting::Light,
                LightMeasure::SolidAngle,
                IntegratorKind::Wavefront,
            ),
            (
                DirectLighting::MisBalance,
                LightMeasure::SolidAngle,
                IntegratorKind::Loop,
            ),
            (
                DirectLighting::MisPower,
                LightMeasure::Area,
                IntegratorKind::Loop,
            ),
        ];
        for (i, (direct, measure, integrator)) in cases.into_iter().enumerate() {
            let f = film(
                &scene,
                strategy(direct, measure),
                integrator,
                SPP,
                10 + i as u64,
            );
            let outcome = z_test_films(&f, &reference, sidak_level(0.01, FILMS)).unwrap();
            println!("{name} {direct:?} {measure:?} {integrator:?}: {outcome:?}");
            assert!(
                outcome.pass_fraction() >= MIN_PASS_FRACTION,
                "{name} {direct:?} {measure:?} {integrator:?}: {outcome:?}"
            );
        }
        let control = Strategy {
            fault: Fault::OmitTrianglePick,
            ..strategy(DirectLighting::Light, LightMeasure::SolidAngle)
        };
        let f = film(&scene, control, IntegratorKind::Loop, SPP, 20);
        let outcome = z_test_films(&f, &reference, sidak_level(0.01, FILMS)).unwrap();
        println!("{name} control: {outcome:?}");
        assert!(
            outcome.pass_fraction() < MIN_PASS_FRACTION,
            "{name}: {outcome:?}"
        );
    }
}
