//! Ray origins that do not re-hit their own surface, from a conservative bound on the hit
//! point's rounding error: pbrt-v4 (Pharr, Jakob, Humphreys), §6.8.5 "Bounding intersection
//! point error" and §6.8.6 "Robust spawned ray origins".
//!
//! A surface point reconstructed from barycentrics, p = b0·p0 + b1·p1 + b2·p2, lies within
//! `p_error` (per coordinate, absolute) of the triangle's plane, with
//! p_error = γ(7) · (|b0·p0| + |b1·p1| + |b2·p2|) (pbrt-v4 eq. 6.20; γn = nε / (1 − nε) with
//! ε = 2⁻²⁴, Higham 2002). Moving p along the unit geometric normal n by
//! d = |n|·p_error, then one more float away from the surface in each coordinate, puts the new
//! origin strictly on n's side of the plane, so the ray cannot re-hit its own triangle. The
//! offset scales with the point's actual error: ~4·10⁻⁷ of the coordinates' magnitude (a few
//! ulps), where a fixed 256-ulp offset (Wächter and Binder 2019) moves a point at 10⁵ by 2 units.

use glam::Vec3;

use crate::Ray;

/// How far short of its target a [`shadow_ray`] stops, relative to the segment length.
pub const SHADOW_EPSILON: f32 = 1e-5;

/// γn = nε / (1 − nε) with ε = 2⁻²⁴ (half an f32 ulp at 1): the relative error bound of n
/// chained f32 roundings (Higham 2002, Lemma 3.1; pbrt-v4 §6.8.1).
pub const fn gamma(n: u32) -> f32 {
    let n_epsilon = n as f32 * (f32::EPSILON * 0.5);
    n_epsilon / (1.0 - n_epsilon)
}

/// The point at barycentrics (u, v) of the triangle `corners` (weights 1 − u − v, u, v) and the
/// error bound a ray spawned there must clear, per coordinate (absolute, world units):
/// - γ(7) · Σ|bi·pi|, the reconstruction's rounding error (pbrt-v4 §6.8.5, eq. 6.20), plus
/// - the watertight triangle test's own error in t, which Radiant's test does not reject the way
///   pbrt-v4's does (pbrt-v4 §6.8.4 requires t > δt). Bounding pbrt's δt for a ray that starts
///   on the triangle (every corner within the longest edge L of the origin, and a reported hit
///   inside the triangle, so each edge function is at most the determinant
///   det ≥ 2A·|n·d|) gives δt·|n·d| ≤ ε·(18·L + 66·L³ / A): a point nearer the plane than that
///   can see its own triangle again. The term is added to every coordinate (so |n|·bound grows
///   by at least it). For an equilateral triangle it is about 10⁻⁵·L; it grows for slivers.
///
/// Degenerate triangles (A = 0) are never hit, so no ray spawns from them; their second term is
/// 0 rather than infinite.
#[inline]
pub fn barycentric_point(corners: [Vec3; 3], u: f32, v: f32) -> (Vec3, Vec3) {
    let [p0, p1, p2] = corners;
    let b0 = 1.0 - u - v;
    let p = b0 * p0 + u * p1 + v * p2;
    let magnitude = (b0 * p0).abs() + (u * p1).abs() + (v * p2).abs();
    let reconstruction = gamma(7) * magnitude;
    (
        p,
        reconstruction + Vec3::splat(triangle_test_error(corners)),
    )
}

/// ε · (18·L + 66·L³ / A), the bound on how near its own plane a ray origin on the triangle
/// still lets the watertight test report the triangle (see [`barycentric_point`]); L is the
/// longest edge and A the area, in f32 (their own rounding is far inside the factors). Zero for
/// a degenerate triangle.
#[inline]
pub fn triangle_test_error(corners: [Vec3; 3]) -> f32 {
    let [p0, p1, p2] = corners;
    let (e0, e1, e2) = (p1 - p0, p2 - p1, p0 - p2);
    let longest = e0.length().max(e1.length()).max(e2.length());
    let area = 0.5 * e0.cross(-e2).length();
    if !(area > 0.0) {
        return 0.0;
    }
    let epsilon = 0.5 * f32::EPSILON;
    epsilon * (18.0 * longest + 66.0 * longest * (longest / area) * longest)
}

/// The error bound assumed for a point given without one: γ(7) · |p| per coordinate. It equals
/// [`barycentric_point`]'s bound whenever the three corners share the sign of each coordinate
/// (then Σ|bi·pi| = |Σ bi·pi|), and underestimates it for a large triangle whose coordinate
/// changes sign near p; use [`offset_ray_origin_with_error`] where the bound is known.
#[inline]
pub fn assumed_error(p: Vec3) -> Vec3 {
    gamma(7) * p.abs()
}

/// Moves the surface point `p`, within `p_error` (absolute, per coordinate) of its surface, off
/// that surface along the unit geometric normal `n`: by d = |n|·p_error along n, then to the
/// next float away from the surface in each coordinate n has a component in (pbrt-v4 §6.8.6,
/// `OffsetRayOrigin`; rounding by n's sign rather than the offset's also moves a point whose
/// bound is 0, so the origin is never exactly on the plane, where the t ≥ 0 test would accept
/// t = 0).
///
/// `n` is the unit geometric normal on the side the new ray leaves through (flip it for rays
/// going below the surface). `p`, `p_error` and `n` must be finite.
#[inline]
pub fn offset_ray_origin_with_error(p: Vec3, p_error: Vec3, n: Vec3) -> Vec3 {
    let d = n.abs().dot(p_error);
    let offset = d * n;
    let moved = p + offset;
    let away = |q: f32, direction: f32| {
        if direction > 0.0 {
            q.next_up()
        } else if direction < 0.0 {
            q.next_down()
        } else {
            q
        }
    };
    Vec3::new(away(moved.x, n.x), away(moved.y, n.y), away(moved.z, n.z))
}

/// [`offset_ray_origin_with_error`] with the error bound [`assumed_error`] of `p`, for points
/// whose bound is not known.
#[inline]
pub fn offset_ray_origin(p: Vec3, n: Vec3) -> Vec3 {
    offset_ray_origin_with_error(p, assumed_error(p), n)
}

/// The ray that tests visibility between the surface points `from` (geometric normal `n_from`)
/// and `to` (geometric normal `n_to`), each with the error bound [`assumed_error`]; see
/// [`shadow_ray_with_error`].
pub fn shadow_ray(from: Vec3, n_from: Vec3, to: Vec3, n_to: Vec3) -> Ray {
    shadow_ray_with_error(
        from,
        assumed_error(from),
        n_from,
        to,
        assumed_error(to),
        n_to,
    )
}

/// The ray that tests visibility between the surface points `from` (error bound `from_error`,
/// geometric normal `n_from`) and `to` (`to_error`, `n_to`).
///
/// Both end points are moved off their surfaces with [`offset_ray_origin_with_error`], each
/// normal flipped to face the other end (the target's towards the already offset origin); the
/// ray's direction is the unnormalised segment and it stops at `t = 1 - SHADOW_EPSILON`, just
/// short of the target. Normals need not be oriented.
pub fn shadow_ray_with_error(
    from: Vec3,
    from_error: Vec3,
    n_from: Vec3,
    to: Vec3,
    to_error: Vec3,
    n_to: Vec3,
) -> Ray {
    let d = to - from;
    let facing = |n: Vec3, towards: Vec3| if n.dot(towards) < 0.0 { -n } else { n };
    let origin = offset_ray_origin_with_error(from, from_error, facing(n_from, d));
    // The side is taken towards the *offset* origin: when both points lie in one plane, `d . n`
    // is only rounding noise and the offset decides, so both ends move to the same side.
    let target = offset_ray_origin_with_error(to, to_error, facing(n_to, origin - to));
    Ray::with_interval(origin, target - origin, 0.0, 1.0 - SHADOW_EPSILON)
}

#[cfg(test)]
mod tests {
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
}
