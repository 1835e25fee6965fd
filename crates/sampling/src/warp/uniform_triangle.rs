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
    use crate::testing::{ChiSquareTest, TriangleDomain, sidak_cases};
    use proptest::prelude::*;

    const CASES: u32 = 4;

    fn vertex() -> impl Strategy<Value = [f32; 3]> {
        proptest::array::uniform3(-10.0f32..10.0)
    }

    proptest! {
        #![proptest_config(sidak_cases(CASES))]
        /// Random triangles: the barycentric samples are uniform by area, and the area pdf is 1/A.
        #[test]
        fn matches_its_pdf(a in vertex(), b in vertex(), c in vertex()) {
            let (p0, p1, p2) = (Vec3::from(a), Vec3::from(b), Vec3::from(c));
            let area = 0.5 * (p1 - p0).cross(p2 - p0).length();
            prop_assume!(area > 1e-2);
            let outcome = ChiSquareTest::new(TriangleDomain { area: area as f64 }).run(
                |u| Some(sample_uniform_triangle(u)),
                |_| uniform_triangle_pdf(p0, p1, p2) as f64,
            );
            prop_assert!(outcome.passes(0.01, CASES as usize), "{}", outcome);
            prop_assert!((outcome.pdf_integral - 1.0).abs() < 1e-3, "{}", outcome);
        }
    }

    #[test]
    fn degenerate_triangle_has_zero_density() {
        let p = Vec3::new(1.0, 2.0, 3.0);
        assert_eq!(uniform_triangle_pdf(p, p, p + Vec3::X), 0.0);
    }
}
