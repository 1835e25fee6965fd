//! Shirley–Chiu concentric mapping of the square to the unit disk.

use super::quarter_sin_cos::quarter_sin_cos;
use core::f32::consts::{FRAC_1_PI, FRAC_PI_4};
use glam::Vec2;

/// A point uniformly distributed on the unit disk by the concentric map, which keeps
/// neighbouring squares neighbouring (Shirley & Chiu 1997, "A Low Distortion Map Between Disk and
/// Square"; pbrt-v4 §A.5.1).
///
/// The angle is θ = π/4 · y/x where |x| > |y| and π/2 − φ with φ = π/4 · x/y otherwise; there
/// sin θ = cos φ and cos θ = sin φ, so one [`quarter_sin_cos`] on [−π/4, π/4] serves both, and
/// the body has no branch or call (the wavefront integrator runs it SIMD across paths).
#[inline]
pub fn sample_concentric_disk(u: Vec2) -> Vec2 {
    let o = 2.0 * u - Vec2::ONE;
    let x_major = o.x.abs() > o.y.abs();
    let (r, phi) = if x_major {
        (o.x, FRAC_PI_4 * (o.y / o.x))
    } else {
        (o.y, FRAC_PI_4 * (o.x / o.y))
    };
    let (s, c) = quarter_sin_cos(phi);
    let (sin_theta, cos_theta) = if x_major { (s, c) } else { (c, s) };
    if o.x == 0.0 && o.y == 0.0 {
        Vec2::ZERO
    } else {
        Vec2::new(r * cos_theta, r * sin_theta)
    }
}

/// Density of [`sample_concentric_disk`] per unit area: 1/π inside the unit disk, 0 outside.
#[inline]
pub fn concentric_disk_pdf(p: Vec2) -> f32 {
    if p.length_squared() <= 1.0 {
        FRAC_1_PI
    } else {
        0.0
    }
}

/// The `u` that [`sample_concentric_disk`] maps to the disk point `p`.
///
/// Derivation: in the sector |x| ≥ |y| the forward map gives r = |a| and tan φ = tan(π/4 · b/a),
/// so a = sign(x)·r and b = a · (4/π)·atan(y/x); the other sector swaps the roles of x and y.
#[inline]
pub fn invert_concentric_disk(p: Vec2) -> Vec2 {
    let r = p.length();
    if r == 0.0 {
        return Vec2::splat(0.5);
    }
    let (a, b) = if p.x.abs() >= p.y.abs() {
        let a = r.copysign(p.x);
        (a, a * (p.y / p.x).atan() / FRAC_PI_4)
    } else {
        let b = r.copysign(p.y);
        (b * (p.x / p.y).atan() / FRAC_PI_4, b)
    };
    ((Vec2::new(a, b) + Vec2::ONE) * 0.5).clamp(Vec2::ZERO, Vec2::ONE)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{ChiSquareTest, DiskDomain};

    #[test]
    fn matches_its_pdf() {
        let outcome = ChiSquareTest::new(DiskDomain).run(
            |u| Some(sample_concentric_disk(u)),
            |p| concentric_disk_pdf(p) as f64,
        );
        assert!(outcome.passes(0.01, 1), "{outcome}");
        assert!((outcome.pdf_integral - 1.0).abs() < 1e-3, "{outcome}");
    }
}
