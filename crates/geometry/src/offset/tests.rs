//! Tests of the ray-origin offsets: no rehits of the own triangle, the error bounds.

use glam::{Vec3, vec3};
use rayon::prelude::*;

use super::*;
use crate::testing::{Mesh, Rng, icosphere};
use crate::triangle::{WatertightRay, intersect};
use crate::{BuildPreset, Bvh};

/// Scattered triangles of sizes 1e-4..1e4 at positions up to 1e5 from the origin, each at
/// least 1e-4 times its distance from the origin (so thousands of ulps across: smaller ones
/// would collapse to degenerate triangles in f32).
fn scattered(rng: &mut Rng, n: usize) -> Mesh {
    let mut mesh = Mesh::default();
    while mesh.indices.len() < n {
        let far = rng.below(6) as i32;
        let size = 10f32.powi((rng.below(9) as i32 - 4).max(far - 4));
        let centre = rng.vec3(-1.0, 1.0) * 10f32.powi(far);
        let p: Vec<Vec3> = (0..3)
            .map(|_| centre + size * rng.vec3(-1.0, 1.0))
            .collect();
        if !(p[1] - p[0]).cross(p[2] - p[0]).normalize().is_finite() {
            continue;
        }
        let first = mesh.positions.len() as u32;
        mesh.positions.extend(p);
        mesh.indices.push([first, first + 1, first + 2]);
    }
    mesh
}

#[test]
fn offset_rays_never_rehit_their_own_triangle() {
    let mut rng = Rng::new(11);
    let mesh = scattered(&mut rng, 2000);
    let bvh = Bvh::build(&mesh.positions, &mesh.indices, BuildPreset::Medium).unwrap();
    let failures: usize = (0..1_000_000usize)
        .into_par_iter()
        .chunks(8192)
        .map(|chunk| {
            let mut rng = Rng::new(chunk[0] as u64 ^ 0x5eed);
            chunk
                .iter()
                .filter(|&&case| {
                    let id = rng.below(mesh.indices.len());
                    let tri = mesh.triangle(id);
                    let n = (tri[1] - tri[0]).cross(tri[2] - tri[0]).normalize();
                    let (mut u, mut v) = (rng.f32(), rng.f32());
                    if u + v > 1.0 {
                        (u, v) = (1.0 - u, 1.0 - v);
                    }
                    let (p, p_error) = barycentric_point(tri, u, v);
                    // Half uniform directions, half grazing ones.
                    let mut d = rng.direction();
                    if case % 2 == 0 {
                        d = (d - d.dot(n) * n).normalize() + 1e-3 * rng.range(-1.0, 1.0) * n;
                    }
                    let side = if d.dot(n) < 0.0 { -n } else { n };
                    let origin = offset_ray_origin_with_error(p, p_error, side);
                    let ray = Ray::new(origin, d);
                    let wray = WatertightRay::new(ray.origin, ray.direction);
                    let direct = intersect(&wray, tri[0], tri[1], tri[2], 0.0, f32::INFINITY);
                    let via_bvh = bvh.intersect(&ray).is_some_and(|h| h.triangle == id as u32);
                    direct.is_some() || via_bvh
                })
                .count()
        })
        .sum();
    assert_eq!(failures, 0, "offset rays re-hit their own triangle");
}

#[test]
fn unoffset_rays_do_rehit_sometimes() {
    // Negative control for the test above: without the offset, self-hits occur.
    let mut rng = Rng::new(12);
    let mesh = scattered(&mut rng, 200);
    let rehits = (0..100_000)
        .filter(|_| {
            let tri = mesh.triangle(rng.below(mesh.indices.len()));
            let n = (tri[1] - tri[0]).cross(tri[2] - tri[0]).normalize();
            let d = rng.direction();
            let d = if d.dot(n) < 0.0 { -d } else { d };
            let wray = WatertightRay::new(rng.on_triangle(tri), d);
            intersect(&wray, tri[0], tri[1], tri[2], 0.0, f32::INFINITY).is_some()
        })
        .count();
    assert!(rehits > 100, "only {rehits} self-hits without offset");
}

#[test]
fn the_offset_scales_with_the_error_not_the_ulp_count() {
    // A 0.2-wide triangle at 1e5: one ulp there is 0.0078, 256 ulps are 2 units; the
    // error-bound offset is γ(7)·1e5·|n|₁ ≈ 0.04, a few ulps.
    let base = Vec3::splat(1e5);
    let tri = [base, base + vec3(0.2, 0.0, 0.0), base + vec3(0.0, 0.2, 0.0)];
    let (p, p_error) = barycentric_point(tri, 0.25, 0.25);
    let q = offset_ray_origin_with_error(p, p_error, Vec3::Z);
    assert!(q.z > p.z && q.z - p.z < 0.1, "{p} -> {q}");
    assert_eq!((q.x, q.y), (p.x, p.y));
}

#[test]
fn offset_moves_along_the_normal() {
    for p in [
        vec3(0.0, 0.0, 0.0),
        vec3(1e5, -3.0, 0.01),
        vec3(-7.0, 1e-9, 2e4),
    ] {
        let n = vec3(0.6, -0.8, 0.0);
        let q = offset_ray_origin(p, n);
        assert!((q - p).dot(n) > 0.0, "{p} -> {q}");
        assert_eq!(q.z, p.z, "no offset along z");
    }
}

#[test]
fn shadow_rays_inside_a_convex_mesh_are_never_blocked() {
    let mesh = icosphere(3).transformed(10.0, Vec3::splat(1e3));
    let bvh = Bvh::build(&mesh.positions, &mesh.indices, BuildPreset::Medium).unwrap();
    let mut rng = Rng::new(5);
    for _ in 0..100_000 {
        let sample = |rng: &mut Rng| {
            let t = mesh.triangle(rng.below(mesh.indices.len()));
            (
                rng.on_triangle(t),
                (t[1] - t[0]).cross(t[2] - t[0]).normalize(),
            )
        };
        let ((a, na), (b, nb)) = (sample(&mut rng), sample(&mut rng));
        let ray = shadow_ray(a, na, b, nb);
        assert!(!bvh.occluded(&ray), "{a} -> {b}: {:?}", bvh.intersect(&ray));
    }
}

#[test]
fn shadow_rays_are_blocked_by_an_occluder_and_stop_short() {
    let positions = [
        vec3(-5.0, -5.0, 0.0),
        vec3(5.0, -5.0, 0.0),
        vec3(0.0, 5.0, 0.0),
    ];
    let bvh = Bvh::build(&positions, &[[0, 1, 2]], BuildPreset::Medium).unwrap();
    let up = Vec3::Z;
    let blocked = shadow_ray(vec3(0.0, 0.0, -1.0), up, vec3(0.1, 0.0, 1.0), up);
    assert!(bvh.occluded(&blocked));
    // Ending on the triangle itself: the target's own surface does not block.
    let to_surface = shadow_ray(vec3(0.0, 0.0, 2.0), up, vec3(0.5, 0.5, 0.0), up);
    assert!(
        !bvh.occluded(&to_surface),
        "{:?}",
        bvh.intersect(&to_surface)
    );
    assert!(to_surface.tmax < 1.0);
}

/// Edge values of the float steps: signed zeros, the subnormal range, the largest finite, the
/// infinities and NaN.
const STEP_EDGES: [f32; 15] = [
    0.0,
    -0.0,
    f32::from_bits(1),
    -f32::from_bits(1),
    f32::from_bits(0x007f_ffff),
    f32::MIN_POSITIVE,
    -f32::MIN_POSITIVE,
    1.0,
    -1.0,
    3.5e7,
    f32::MAX,
    f32::MIN,
    f32::INFINITY,
    f32::NEG_INFINITY,
    f32::NAN,
];

#[test]
fn the_float_steps_are_ieee_next_up_and_next_down() {
    for x in STEP_EDGES {
        assert_eq!(next_float_up(x).to_bits(), x.next_up().to_bits(), "{x}");
        assert_eq!(next_float_down(x).to_bits(), x.next_down().to_bits(), "{x}");
    }
    // The values the standard defines, spelled out.
    assert_eq!(next_float_up(0.0).to_bits(), 1);
    assert_eq!(next_float_up(-0.0).to_bits(), 1);
    assert_eq!(next_float_down(0.0).to_bits(), 0x8000_0001);
    assert_eq!(
        next_float_up(-f32::from_bits(1)).to_bits(),
        (-0.0f32).to_bits()
    );
    assert_eq!(next_float_up(f32::MAX), f32::INFINITY);
    assert_eq!(next_float_down(f32::MIN), f32::NEG_INFINITY);
    assert_eq!(next_float_up(f32::INFINITY), f32::INFINITY);
    assert_eq!(next_float_down(f32::NEG_INFINITY), f32::NEG_INFINITY);
    assert_eq!(next_float_down(f32::INFINITY), f32::MAX);
    assert!(next_float_up(f32::NAN).is_nan() && next_float_down(f32::NAN).is_nan());
    // Negative control: a step up is not a step down.
    assert_ne!(next_float_up(1.0), 1.0f32.next_down());
}

#[test]
fn the_offset_steps_by_the_normals_sign_and_not_along_zero_components() {
    // Zero error: only the one-float step, up where n > 0, down where n < 0, none where n is ±0.
    let p = vec3(1.0, -2.0, 0.5);
    let q = offset_ray_origin_with_error(p, Vec3::ZERO, vec3(0.6, -0.8, -0.0));
    assert_eq!(q, vec3(1.0f32.next_up(), (-2.0f32).next_down(), 0.5));
    // At the origin the step lands on the smallest subnormals, of n's sign.
    let q = offset_ray_origin_with_error(Vec3::ZERO, Vec3::ZERO, vec3(0.0, 1.0, -1.0));
    assert_eq!(q.to_array().map(f32::to_bits), [0, 1, 0x8000_0001]);
    // −0 moved by the (zero) offset d·n = +0 is +0 (IEEE: −0 + +0 = +0), then y steps up.
    let q = offset_ray_origin_with_error(Vec3::splat(-0.0), Vec3::ZERO, Vec3::Y);
    assert_eq!(q.to_array().map(f32::to_bits), [0, 1, 0]);
}

#[test]
fn facing_flips_only_a_normal_facing_away() {
    let n = vec3(0.0, 0.6, 0.8);
    assert_eq!(facing(n, vec3(1.0, 1.0, 0.0)), n);
    assert_eq!(facing(n, vec3(0.0, -1.0, 0.0)), -n);
    // A zero or NaN dot product keeps n (the `< 0` test is false).
    assert_eq!(facing(n, vec3(1.0, 0.0, 0.0)), n);
    assert_eq!(facing(n, vec3(f32::NAN, 0.0, 0.0)), n);
    assert_eq!(facing(n, vec3(0.0, -f32::INFINITY, 0.0)), -n);
}
