//! Uniform sampling of the whole unit sphere.

use super::spherical::{phi_to_unit, spherical_direction};
use core::f32::consts::{FRAC_1_PI, TAU};
use glam::{Vec2, Vec3};

/// A direction uniformly distributed on the unit sphere: cosθ = 1 − 2·u.x, φ = 2π·u.y
/// (pbrt-v4 §A.5.2).
#[inline]
pub fn sample_uniform_sphere(u: Vec2) -> Vec3 {
    spherical_direction(1.0 - 2.0 * u.x, TAU * u.y)
}

/// Density of [`sample_uniform_sphere`] per steradian (solid angle): 1/(4π) everywhere.
#[inline]
pub fn uniform_sphere_pdf(_w: Vec3) -> f32 {
    0.25 * FRAC_1_PI
}

/// The `u` that [`sample_uniform_sphere`] maps to the unit direction `w`.
#[inline]
pub fn invert_uniform_sphere(w: Vec3) -> Vec2 {
    Vec2::new(((1.0 - w.z) * 0.5).clamp(0.0, 1.0), phi_to_unit(w.x, w.y))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{ChiSquareTest, SphereDomain};

    #[test]
    fn matches_its_pdf() {
        let outcome = ChiSquareTest::new(SphereDomain).run(
            |u| Some(sample_uniform_sphere(u)),
            |w| uniform_sphere_pdf(w) as f64,
        );
        assert!(outcome.passes(0.01, 1), "{outcome}");
        assert!((outcome.pdf_integral - 1.0).abs() < 1e-3, "{outcome}");
    }
}
