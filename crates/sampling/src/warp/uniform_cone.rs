//! Uniform sampling of the cone of directions within θ_max of +z.

use super::spherical::phi_to_unit;
use core::f32::consts::TAU;
use glam::{Vec2, Vec3};

/// A direction uniformly distributed in the cone cosθ ≥ `cos_theta_max` about +z:
/// cosθ = (1 − u.x) + u.x·cosθ_max, φ = 2π·u.y (pbrt-v4 §A.5.4).
///
/// sin²θ is formed as (1 − cosθ)(1 + cosθ) from `1 − cosθ = u.x·(1 − cosθ_max)`, which keeps
/// narrow cones (cosθ_max → 1) accurate in f32.
#[inline]
pub fn sample_uniform_cone(u: Vec2, cos_theta_max: f32) -> Vec3 {
    let one_minus_cos = u.x * (1.0 - cos_theta_max);
    let cos_theta = 1.0 - one_minus_cos;
    let sin_theta = (one_minus_cos * (2.0 - one_minus_cos)).max(0.0).sqrt();
    let (sin_phi, cos_phi) = (TAU * u.y).sin_cos();
    Vec3::new(sin_theta * cos_phi, sin_theta * sin_phi, cos_theta)
}

/// Density of [`sample_uniform_cone`] per steradian (solid angle): 1/(2π(1 − cosθ_max)) inside
/// the cone and 0 outside. A degenerate cone (`cos_theta_max` ≥ 1) has +inf density on its axis:
/// the caller must treat that as a sample that carries no estimate.
#[inline]
pub fn uniform_cone_pdf(w: Vec3, cos_theta_max: f32) -> f32 {
    if w.z < cos_theta_max {
        return 0.0;
    }
    let solid_angle = TAU * (1.0 - cos_theta_max);
    if solid_angle > 0.0 {
        1.0 / solid_angle
    } else {
        f32::INFINITY
    }
}

/// The `u` that [`sample_uniform_cone`] maps to the unit direction `w` inside the cone.
#[inline]
pub fn invert_uniform_cone(w: Vec3, cos_theta_max: f32) -> Vec2 {
    let width = 1.0 - cos_theta_max;
    let ux = if width > 0.0 {
        (1.0 - w.z) / width
    } else {
        0.0
    };
    Vec2::new(ux.clamp(0.0, 1.0), phi_to_unit(w.x, w.y))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{ChiSquareTest, SphereDomain, sidak_cases};
    use proptest::prelude::*;

    const CASES: u32 = 6;

    proptest! {
        #![proptest_config(sidak_cases(CASES))]
        /// Cone apertures from almost a point to past the hemisphere.
        #[test]
        fn matches_its_pdf(cos_theta_max in -0.9f32..0.995) {
            let outcome = ChiSquareTest::new(SphereDomain).run(
                |u| Some(sample_uniform_cone(u, cos_theta_max)),
                |w| uniform_cone_pdf(w, cos_theta_max) as f64,
            );
            prop_assert!(outcome.passes(0.01, CASES as usize), "{}", outcome);
            prop_assert!((outcome.pdf_integral - 1.0).abs() < 1e-3, "{}", outcome);
        }
    }
}
