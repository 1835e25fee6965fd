//! Cosine-weighted sampling of the upper hemisphere (Malley's method).

use super::concentric_disk::{invert_concentric_disk, sample_concentric_disk};
use core::f32::consts::FRAC_1_PI;
use glam::{Vec2, Vec3};

/// A direction on z ≥ 0 with density cosθ/π: a concentric-disk point lifted to the hemisphere
/// (Malley's method, pbrt-v4 §A.5.3).
#[inline]
pub fn sample_cosine_hemisphere(u: Vec2) -> Vec3 {
    let d = sample_concentric_disk(u);
    let z = (1.0 - d.length_squared()).max(0.0).sqrt();
    Vec3::new(d.x, d.y, z)
}

/// Density of [`sample_cosine_hemisphere`] per steradian (solid angle): cosθ/π above the
/// horizon, 0 below it.
#[inline(always)]
pub fn cosine_hemisphere_pdf(w: Vec3) -> f32 {
    w.z.max(0.0) * FRAC_1_PI
}

/// The `u` that [`sample_cosine_hemisphere`] maps to the unit direction `w` (z ≥ 0): the
/// projection of `w` onto the disk, pulled back through the concentric map.
#[inline]
pub fn invert_cosine_hemisphere(w: Vec3) -> Vec2 {
    invert_concentric_disk(Vec2::new(w.x, w.y))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{ChiSquareTest, SphereDomain};

    #[test]
    fn matches_its_pdf() {
        let outcome = ChiSquareTest::new(SphereDomain).run(
            |u| Some(sample_cosine_hemisphere(u)),
            |w| cosine_hemisphere_pdf(w) as f64,
        );
        assert!(outcome.passes(0.01, 1), "{outcome}");
        assert!((outcome.pdf_integral - 1.0).abs() < 1e-3, "{outcome}");
    }

    /// Negative control: the cosine pdf scaled by 1.05 must be rejected by the same harness.
    #[test]
    fn rejects_a_scaled_pdf() {
        let outcome = ChiSquareTest::new(SphereDomain).run(
            |u| Some(sample_cosine_hemisphere(u)),
            |w| 1.05 * cosine_hemisphere_pdf(w) as f64,
        );
        assert!(!outcome.passes(0.01, 1), "{outcome}");
    }
}
