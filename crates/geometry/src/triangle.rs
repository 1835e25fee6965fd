//! The watertight ray/triangle test of Woop, Benthin and Wald, "Watertight Ray/Triangle
//! Intersection", JCGT 2(1), 2013.
//!
//! The ray is mapped onto the +z axis by an axis permutation and a shear that depend on the ray
//! only ([`WatertightRay`]). Each vertex, taken relative to the ray origin, is sheared into that
//! space and the three 2D edge functions `U, V, W` decide the hit. Two triangles sharing an edge
//! evaluate that edge's function on the same sheared vertices, so a ray can never slip between
//! them; when an edge function is exactly zero it is recomputed in f64 (section 4 of the paper),
//! which makes the sign decision exact.

use glam::Vec3;

/// The per-ray constants of the watertight test (paper, figure 2).
///
/// Invariants: `axes` is a permutation of `[0, 1, 2]` with `axes[2]` the dimension where
/// `|direction|` is largest; `shear = [dx/dz, dy/dz, 1/dz]` in permuted axes; `origin` is the ray
/// origin in permuted axes.
#[derive(Clone, Copy, Debug)]
pub struct WatertightRay {
    /// `[kx, ky, kz]`: which world axis becomes the sheared x, y and z.
    pub axes: [usize; 3],
    /// `[Sx, Sy, Sz]`.
    pub shear: [f32; 3],
    /// Ray origin in permuted axes.
    pub origin: [f32; 3],
}

impl WatertightRay {
    /// Precomputes the permutation and shear for a ray with a finite, non-zero direction.
    #[inline(always)]
    pub fn new(origin: Vec3, direction: Vec3) -> Self {
        let a = direction.abs();
        let d = direction.to_array();
        let o = origin.to_array();
        // kz, then kx = (kz + 1) % 3 and ky = (kz + 2) % 3, as constants per branch (no table,
        // no bounds checks).
        let (kz, mut kx, mut ky, dz) = if a.x > a.y {
            if a.x > a.z {
                (0, 1, 2, d[0])
            } else {
                (2, 0, 1, d[2])
            }
        } else if a.y > a.z {
            (1, 2, 0, d[1])
        } else {
            (2, 0, 1, d[2])
        };
        // Swapping x and y keeps the triangle winding, so the sign of det stays meaningful.
        if dz < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        let sz = 1.0 / dz;
        Self {
            axes: [kx, ky, kz],
            shear: [d[kx] * sz, d[ky] * sz, sz],
            origin: [o[kx], o[ky], o[kz]],
        }
    }
}

/// A hit of one triangle: distance and the barycentric weights of vertices 1 and 2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriangleHit {
    /// Distance along the ray.
    pub t: f32,
    /// Weight of the second vertex.
    pub u: f32,
    /// Weight of the third vertex.
    pub v: f32,
}

/// Tests one triangle whose vertices are given in the ray's permuted axes
/// (`a = [p0[kx], p0[ky], p0[kz]]`, and so on). Accepts `t` in `[tmin, tmax]`, both inclusive.
///
/// Exactly degenerate triangles can still pass this test through rounding; the BVH never stores
/// them (see [`is_degenerate`]).
#[inline(always)]
pub fn intersect_permuted(
    ray: &WatertightRay,
    a: [f32; 3],
    b: [f32; 3],
    c: [f32; 3],
    tmin: f32,
    tmax: f32,
) -> Option<TriangleHit> {
    let [sx, sy, sz] = ray.shear;
    let [ox, oy, oz] = ray.origin;
    // Vertices relative to the origin.
    let (az, bz, cz) = (a[2] - oz, b[2] - oz, c[2] - oz);
    let ax = (a[0] - ox) - sx * az;
    let ay = (a[1] - oy) - sy * az;
    let bx = (b[0] - ox) - sx * bz;
    let by = (b[1] - oy) - sy * bz;
    let cx = (c[0] - ox) - sx * cz;
    let cy = (c[1] - oy) - sy * cz;
    // Scaled barycentrics: the 2D edge functions.
    let mut u = cx * by - cy * bx;
    let mut v = ax * cy - ay * cx;
    let mut w = bx * ay - by * ax;
    if u == 0.0 || v == 0.0 || w == 0.0 {
        // f32 products of f32 values are exact in f64, so the sign of each difference is exact.
        let f = |p: f32, q: f32, r: f32, s: f32| (p as f64 * q as f64 - r as f64 * s as f64) as f32;
        u = f(cx, by, cy, bx);
        v = f(ax, cy, ay, cx);
        w = f(bx, ay, by, ax);
    }
    if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
        return None;
    }
    let det = u + v + w;
    if det == 0.0 {
        return None;
    }
    let t_scaled = u * (sz * az) + v * (sz * bz) + w * (sz * cz);
    // Divisions rather than one reciprocal: for tiny triangles det is subnormal and 1/det
    // overflows, while the quotients stay finite. A quotient that does overflow is no hit.
    let t = t_scaled / det;
    if !(t >= tmin && t <= tmax && t < f32::INFINITY) {
        return None;
    }
    Some(TriangleHit {
        t,
        u: v / det,
        v: w / det,
    })
}

/// Tests one triangle given in world space (permutes, then calls [`intersect_permuted`]).
#[inline(always)]
pub fn intersect(
    ray: &WatertightRay,
    p0: Vec3,
    p1: Vec3,
    p2: Vec3,
    tmin: f32,
    tmax: f32,
) -> Option<TriangleHit> {
    let [kx, ky, kz] = ray.axes;
    let perm = |p: Vec3| [p[kx], p[ky], p[kz]];
    intersect_permuted(ray, perm(p0), perm(p1), perm(p2), tmin, tmax)
}

/// Whether a triangle has zero area: its edge cross product, computed in f64, is exactly zero.
///
/// Differences and products of f32 coordinates are exact in f64 unless the coordinates span more
/// than about 2^29 in magnitude, so this is an exact collinearity test for practical meshes.
/// Such triangles are accepted by the build and left out of the tree: they are never hit.
pub fn is_degenerate(p0: Vec3, p1: Vec3, p2: Vec3) -> bool {
    let (p0, p1, p2) = (p0.as_dvec3(), p1.as_dvec3(), p2.as_dvec3());
    (p1 - p0).cross(p2 - p0) == glam::DVec3::ZERO
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::vec3;

    fn hit(o: Vec3, d: Vec3, p: [Vec3; 3]) -> Option<TriangleHit> {
        intersect(
            &WatertightRay::new(o, d),
            p[0],
            p[1],
            p[2],
            0.0,
            f32::INFINITY,
        )
    }

    const TRI: [Vec3; 3] = [
        vec3(0.0, 0.0, 0.0),
        vec3(1.0, 0.0, 0.0),
        vec3(0.0, 1.0, 0.0),
    ];

    #[test]
    fn barycentrics_reconstruct_the_hit_point() {
        for (i, d) in [
            vec3(0.0, 0.0, -1.0),
            vec3(0.3, -0.2, 2.0),
            vec3(-0.1, 0.1, -0.5),
        ]
        .into_iter()
        .enumerate()
        {
            let target = vec3(0.2, 0.3, 0.0);
            let o = target - 3.0 * d;
            let h = hit(o, d, TRI).unwrap_or_else(|| panic!("case {i} missed"));
            let p = (1.0 - h.u - h.v) * TRI[0] + h.u * TRI[1] + h.v * TRI[2];
            assert!((p - target).length() < 1e-5, "case {i}: {p} vs {target}");
            assert!((h.t - 3.0).abs() < 1e-5, "case {i}: t = {}", h.t);
        }
    }

    #[test]
    fn misses_outside_behind_and_beyond_the_interval() {
        let d = vec3(0.0, 0.0, -1.0);
        assert!(
            hit(vec3(0.6, 0.6, 1.0), d, TRI).is_none(),
            "outside the hypotenuse"
        );
        assert!(
            hit(vec3(0.2, 0.2, -1.0), d, TRI).is_none(),
            "triangle behind the origin"
        );
        let r = WatertightRay::new(vec3(0.2, 0.2, 1.0), d);
        assert!(
            intersect(&r, TRI[0], TRI[1], TRI[2], 0.0, 0.5).is_none(),
            "beyond tmax"
        );
        assert!(
            intersect(&r, TRI[0], TRI[1], TRI[2], 1.5, 9.0).is_none(),
            "before tmin"
        );
        assert!(
            intersect(&r, TRI[0], TRI[1], TRI[2], 0.0, 1.0).is_some(),
            "tmax inclusive"
        );
    }

    #[test]
    fn shared_edge_is_hit_by_one_side_or_both() {
        // Two triangles sharing the diagonal of the unit square; aim at points on the diagonal.
        let q = [
            vec3(1.0, 0.0, 0.0),
            vec3(1.0, 1.0, 0.0),
            vec3(0.0, 1.0, 0.0),
        ];
        for i in 1..1000 {
            let s = i as f32 / 1000.0;
            let target = vec3(s, 1.0 - s, 0.0);
            let o = vec3(0.37, -0.21, 1.3);
            let d = target - o;
            assert!(
                hit(o, d, TRI).is_some() || hit(o, d, q).is_some(),
                "ray through the shared edge at s = {s} leaked"
            );
        }
    }

    #[test]
    fn degenerate_triangles_are_recognised() {
        let a = vec3(1.0, 2.0, 3.0);
        assert!(is_degenerate(a, a, vec3(4.0, 5.0, 6.0)));
        assert!(is_degenerate(a, 2.0 * a, 3.0 * a));
        assert!(!is_degenerate(TRI[0], TRI[1], TRI[2]));
        assert!(!is_degenerate(
            a,
            a + vec3(1e-6, 0.0, 0.0),
            a + vec3(0.0, 1e-6, 0.0)
        ));
    }
}
