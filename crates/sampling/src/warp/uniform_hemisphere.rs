//! Uniform sampling of the upper hemisphere (z ≥ 0).

use super::spherical::{phi_to_unit, spherical_direction};
use core::f32::consts::{FRAC_1_PI, TAU};
use glam::{Vec2, Vec3};

/// A direction uniformly distributed on the hemisphere z ≥ 0: cosθ = u.x, φ = 2π·u.y
/// (pbrt-v4 §A.5.2).
#[inline]
pub fn sample_uniform_hemisphere(u: Vec2) -> Vec3 {
    spherical_direction(u.x, TAU * u.y)
}

/// Density of [`sample_uniform_hemisphere`] per steradian (solid angle): 1/(2π) for z ≥ 0,
/// and 0 below the horizon.
#[inline(always)]
pub fn uniform_hemisphere_pdf(w: Vec3) -> f32 {
    if w.z >= 0.0 { 0.5 * FRAC_1_PI } else { 0.0 }
}

/// The `u` that [`sample_uniform_hemisphere`] maps to the unit direction `w` (z ≥ 0).
#[inline]
pub fn invert_uniform_hemisphere(w: Vec3) -> Vec2 {
    Vec2::new(w.z.clamp(0.0, 1.0), phi_to_unit(w.x, w.y))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{ChiSquareTest, SphereDomain};

    #[test]
    fn matches_its_pdf() {
        let outcome = ChiSquareTest::new(SphereDomain).run(
            |u| Some(sample_uniform_hemisphere(u)),
            |w| uniform_hemisphere_pdf(w) as f64,
        );
        assert!(outcome.passes(0.01, 1), "{outcome}");
        assert!((outcome.pdf_integral - 1.0).abs() < 1e-3, "{outcome}");
    }

    /// Negative control: a warp fed a biased u (u^1.1) must be rejected by the same harness.
    #[test]
    fn rejects_a_biased_u() {
        let biased = |u: Vec2| Some(sample_uniform_hemisphere(Vec2::new(u.x.powf(1.1), u.y)));
        let outcome =
            ChiSquareTest::new(SphereDomain).run(biased, |w| uniform_hemisphere_pdf(w) as f64);
        assert!(!outcome.passes(0.01, 1), "{outcome}");
    }
}
