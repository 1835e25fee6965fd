//! The cylindrical (Lambert equal-area) map between unit directions and the unit square, the
//! domain of the guiding quadtree (Müller et al. 2017, §4: "we parameterise the sphere of
//! directions by cylindrical coordinates (cosθ, φ)").
//!
//! p.x = (cosθ + 1)/2 and p.y = φ/(2π), θ the polar angle from +z and φ the azimuth from +x
//! towards +y. By Archimedes' hat-box theorem dω = d(cosθ) dφ = 4π dp.x dp.y: the map preserves
//! area up to the constant [`CYLINDRICAL_JACOBIAN`], so a density per unit square area is a
//! density per steradian times 4π.

use crate::warp::{phi_to_unit, spherical_direction};
use core::f32::consts::{PI, TAU};
use glam::{Vec2, Vec3};

/// Steradians per unit area of the square: dω = 4π dp (Archimedes). A pdf per unit square area
/// divided by this is a pdf per steradian.
pub const CYLINDRICAL_JACOBIAN: f32 = 4.0 * PI;

/// The unit direction at square point `p` ∈ \[0,1\]²: cosθ = 2·p.x − 1, φ = 2π·p.y.
#[inline]
pub fn square_to_direction(p: Vec2) -> Vec3 {
    spherical_direction(2.0 * p.x - 1.0, TAU * p.y)
}

/// The square point of the unit direction `w`, in \[0,1\] × [0,1): the inverse of
/// [`square_to_direction`]. A NaN component of `w` gives a NaN coordinate (callers treat
/// non-finite directions as having zero density).
#[inline]
pub fn direction_to_square(w: Vec3) -> Vec2 {
    Vec2::new((0.5 * (w.z + 1.0)).clamp(0.0, 1.0), phi_to_unit(w.x, w.y))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{ChiSquareTest, SphereDomain};
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(20_000))]

        #[test]
        fn inverts(p in proptest::array::uniform2(0.0f32..1.0).prop_map(Vec2::from)) {
            let w = square_to_direction(p);
            prop_assert!((w.length() - 1.0).abs() < 1e-5, "{p} -> {w}");
            let back = direction_to_square(w);
            let dy = (p.y - back.y).abs();
            prop_assert!((p.x - back.x).abs() < 1e-4 && dy.min(1.0 - dy) < 1e-4, "{p} -> {back}");
        }
    }

    /// Uniform points of the square map to uniform directions iff the Jacobian is constant:
    /// the χ² test of the map against the uniform density 1/(4π) per steradian.
    #[test]
    fn uniform_square_gives_uniform_directions() {
        let outcome = ChiSquareTest::new(SphereDomain).run(
            |u| Some(square_to_direction(u)),
            |_| 1.0 / CYLINDRICAL_JACOBIAN as f64,
        );
        assert!(outcome.passes(0.01, 1), "{outcome}");
        assert!((outcome.pdf_integral - 1.0).abs() < 1e-4, "{outcome}");
    }

    #[test]
    fn poles_and_seam_are_finite() {
        for p in [
            Vec2::ZERO,
            Vec2::ONE,
            Vec2::new(0.5, 0.0),
            Vec2::new(1.0, 0.5),
        ] {
            let w = square_to_direction(p);
            assert!(
                w.is_finite() && (w.length() - 1.0).abs() < 1e-6,
                "{p} -> {w}"
            );
        }
        assert_eq!(direction_to_square(Vec3::Z).x, 1.0);
        assert_eq!(direction_to_square(-Vec3::Z).x, 0.0);
    }
}
