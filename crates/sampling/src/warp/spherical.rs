//! Spherical coordinates shared by the direction warps.

use core::f32::consts::TAU;
use glam::Vec3;

/// The unit direction with polar cosine `cos_theta` about +z and azimuth `phi` (radians).
///
/// `sin θ` is computed as `sqrt(max(0, 1 − cos²θ))`, so `cos_theta` slightly outside [−1, 1]
/// from rounding still gives a finite vector.
#[inline]
pub fn spherical_direction(cos_theta: f32, phi: f32) -> Vec3 {
    let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
    let (sin_phi, cos_phi) = phi.sin_cos();
    Vec3::new(sin_theta * cos_phi, sin_theta * sin_phi, cos_theta)
}

/// The azimuth of `(x, y)` as a fraction of a turn, in [0, 1): the inverse of `phi = 2π·u`.
#[inline]
pub fn phi_to_unit(x: f32, y: f32) -> f32 {
    let phi = y.atan2(x);
    let turn = if phi < 0.0 { phi + TAU } else { phi } / TAU;
    // atan2 of a point just below the +x axis gives 2π − tiny, which rounds to exactly 1.
    if turn >= 1.0 { 0.0 } else { turn }
}
