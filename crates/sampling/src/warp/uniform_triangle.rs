//! Uniform sampling of a triangle by area.

use glam::{Vec2, Vec3};

/// Barycentrics (b0, b1, b2) uniformly distributed over a triangle, by Heitz's low-distortion
/// square-to-triangle map (Heitz 2019, "A Low-Distortion Map Between Triangle and Square";
/// pbrt-v4 §6.5.1): for u.x < u.y, b0 = u.x/2 and b1 = u.y − b0; otherwise b1 = u.y/2 and
/// b0 = u.x − b1.
#[inline]
pub fn sample_uniform_triangle(u: Vec2) -> Vec3 {
    let (b0, b1) = if u.x < u.y {
        let b0 = 0.5 * u.x;
        (b0, u.y - b0)
    } else {
        let b1 = 0.5 * u.y;
        (u.x - b1, b1)
    };
    Vec3::new(b0, b1, (1.0 - b0 - b1).max(0.0))
}

/// The point of triangle (p0, p1, p2) at the barycentrics of [`sample_uniform_triangle`]`(u)`.
#[inline]
pub fn sample_triangle_point(u: Vec2, p0: Vec3, p1: Vec3, p2: Vec3) -> Vec3 {
    let b = sample_uniform_triangle(u);
    b.x * p0 + b.y * p1 + b.z * p2
}

/// Density of uniform triangle sampling per unit area: 1/A for the triangle (p0, p1, p2).
///
/// A zero-area (degenerate) triangle has no area density; 0 is returned, so the caller treats the
/// sample as one that carries no estimate (such a triangle has zero weight in any light table).
#[inline]
pub fn uniform_triangle_pdf(p0: Vec3, p1: Vec3, p2: Vec3) -> f32 {
    let area = 0.5 * (p1 - p0).cross(p2 - p0).length();
    if area > 0.0 && area.is_finite() {
        1.0 / area
    } else {
        0.0
    }
}

/// The `u` that [`sample_uniform_triangle`] maps to barycentrics `b` (b0 + b1 + b2 = 1).
#[inline]
pub fn invert_uniform_triangle(b: Vec3) -> Vec2 {
    let u = if b.x < b.y {
        Vec2::new(2.0 * b.x, b.y + b.x)
    } else {
        Vec2::new(b.x + b.y, 2.0 * b.y)
    };
    u.clamp(Vec2::ZERO, Vec2::ONE)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{ChiSquareOutcome, ChiSquareTest, TriangleDomain};
    use glam::DVec3;

    /// The χ² tests below form one family (the barycentric warp, four triangles through
    /// [`sample_triangle_point`], and its control on the first of them), Šidák-corrected to 1%:
    /// each must reach p ≥ 1 − 0.99^(1/6) ≈ 1.67e-3.
    const FAMILY: usize = 6;

    /// Triangles that exercise [`sample_triangle_point`] differently: a well-shaped one near the
    /// origin, a 1 : 300 sliver, a clockwise obtuse one, and a unit one 1000 units from the
    /// origin (its f32 points carry 6e-5 of rounding; at edges of 0.01 that rounding, 1/160 of an
    /// edge, is coarser than the 64 × 32 cells and the test rejects the grid, not the warp).
    const TRIANGLES: [[Vec3; 3]; 4] = [
        [
            Vec3::new(-1.3, 0.2, 0.5),
            Vec3::new(2.1, -0.7, 1.0),
            Vec3::new(0.4, 1.9, -0.8),
        ],
        [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(3.0, 0.0, 0.0),
            Vec3::new(1.0, 0.01, 0.0),
        ],
        [
            Vec3::new(0.0, 0.0, 2.0),
            Vec3::new(-4.0, 1.0, 2.0),
            Vec3::new(5.0, 0.5, 2.0),
        ],
        [
            Vec3::new(1000.0, -1000.0, 1000.0),
            Vec3::new(1001.0, -999.0, 1000.0),
            Vec3::new(1000.0, -1000.0, 1001.0),
        ],
    ];

    /// Twice the area of (p0, p1, p2) in f64, from the edge lengths (Heron's formula in
    /// Kahan's stable form), independent of the cross product the pdf uses.
    fn area_heron([p0, p1, p2]: [DVec3; 3]) -> f64 {
        let mut e = [(p1 - p0).length(), (p2 - p1).length(), (p0 - p2).length()];
        e.sort_by(|x, y| y.total_cmp(x));
        let [a, b, c] = e;
        0.25 * ((a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c)))
            .max(0.0)
            .sqrt()
    }

    /// The barycentrics of world point `p` in the triangle, in f64 (least squares in the
    /// triangle's plane), or `None` if `p` is off the triangle by more than the rounding of an
    /// f32 point (8 ulps of its largest coordinate, relative to the smallest altitude).
    fn barycentrics_of(p: Vec3, tri: [Vec3; 3]) -> Option<Vec3> {
        let [q0, q1, q2] = tri.map(|q| q.as_dvec3());
        let (e1, e2, d) = (q1 - q0, q2 - q0, p.as_dvec3() - q0);
        let (a11, a12, a22) = (e1.dot(e1), e1.dot(e2), e2.dot(e2));
        let (r1, r2) = (e1.dot(d), e2.dot(d));
        let det = a11 * a22 - a12 * a12;
        let b1 = (a22 * r1 - a12 * r2) / det;
        let b2 = (a11 * r2 - a12 * r1) / det;
        let b = DVec3::new(1.0 - b1 - b2, b1, b2);
        let longest = e1.length().max(e2.length()).max((q2 - q1).length());
        let altitude = 2.0 * area_heron([q0, q1, q2]) / longest;
        let scale = tri
            .iter()
            .map(|q| q.abs().max_element())
            .fold(0.0f32, f32::max) as f64;
        let tol = 8.0 * f32::EPSILON as f64 * scale / altitude;
        if b.min_element() < -tol {
            return None;
        }
        let b = b.max(DVec3::ZERO);
        Some((b / b.element_sum()).as_vec3())
    }

    /// χ² of points from `sample` on `tri`, binned by their barycentrics, against the area pdf
    /// [`uniform_triangle_pdf`], from the u stream `seed` (each case its own, so that the
    /// family's tests are independent as Šidák assumes).
    fn point_test(tri: [Vec3; 3], seed: u64, sample: impl Fn(Vec2) -> Vec3) -> ChiSquareOutcome {
        let [p0, p1, p2] = tri;
        let area = area_heron(tri.map(|q| q.as_dvec3()));
        let mut test = ChiSquareTest::new(TriangleDomain { area });
        test.seed = seed;
        test.run(
            |u| barycentrics_of(sample(u), tri).or(Some(Vec3::splat(-1.0))),
            |_| uniform_triangle_pdf(p0, p1, p2) as f64,
        )
    }

    /// The barycentric warp alone (it does not depend on the vertices: one test suffices).
    #[test]
    fn barycentrics_are_uniform() {
        let outcome = ChiSquareTest::new(TriangleDomain { area: 1.0 })
            .run(|u| Some(sample_uniform_triangle(u)), |_| 1.0);
        assert!(outcome.passes(0.01, FAMILY), "{outcome}");
        assert!((outcome.pdf_integral - 1.0).abs() < 1e-3, "{outcome}");
    }

    /// [`sample_triangle_point`], what light sampling draws, on four unlike triangles: the
    /// world points are uniform by area and the area pdf is 1/A (A by Heron's formula).
    #[test]
    fn points_match_their_pdf() {
        for (seed, tri) in (1..).zip(TRIANGLES) {
            let [p0, p1, p2] = tri;
            let outcome = point_test(tri, seed, |u| sample_triangle_point(u, p0, p1, p2));
            println!("{tri:?}: {outcome}");
            assert!(outcome.passes(0.01, FAMILY), "{tri:?}: {outcome}");
            assert!(
                (outcome.pdf_integral - 1.0).abs() < 1e-3,
                "{tri:?}: {outcome}"
            );
        }
    }

    /// Negative control: the classic wrong warp (b0 = 1 − u.x, b1 = u.x·(1 − u.y), no square
    /// root) puts points on the triangle with a density that grows towards p0; the same test
    /// rejects it.
    #[test]
    fn control_warp_without_square_root_is_rejected() {
        let [p0, p1, p2] = TRIANGLES[0];
        let outcome = point_test(TRIANGLES[0], 1, |u| {
            (1.0 - u.x) * p0 + u.x * (1.0 - u.y) * p1 + u.x * u.y * p2
        });
        println!("control: {outcome}");
        assert!(!outcome.passes(0.01, FAMILY), "{outcome}");
    }

    #[test]
    fn degenerate_triangle_has_zero_density() {
        let p = Vec3::new(1.0, 2.0, 3.0);
        assert_eq!(uniform_triangle_pdf(p, p, p + Vec3::X), 0.0);
    }
}
