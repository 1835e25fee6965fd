//! The GGX (Trowbridge–Reitz) distribution, its Smith masking, and visible-normal sampling.

use core::f32::consts::{FRAC_1_PI, TAU};
use glam::{Vec2, Vec3};

/// GGX D(m) = α² / (π cos⁴θm (α² + tan²θm)²) (Walter et al. 2007, eq. 33), written as
/// α² / (π (α² cos²θm + sin²θm)²) with sin²θm = m_x² + m_y², so no tangent is formed: at
/// α = 1e-4 the peak is 1/(πα²) ≈ 3.2e7 and the denominator ≥ α⁴ = 1e-16 stays a normal f32.
/// A select, not a branch, so that lane kernels inline it.
#[inline(always)]
pub(super) fn d(alpha: f32, m: Vec3) -> f32 {
    let a2 = alpha * alpha;
    let t = a2 * m.z * m.z + (m.x * m.x + m.y * m.y);
    let d = a2 * FRAC_1_PI / (t * t);
    if m.z > 0.0 { d } else { 0.0 }
}

/// Smith Λ for GGX, Λ(v) = (−1 + √(1 + α² tan²θv))/2 (Walter et al. 2007, eq. 34 with
/// G1 = 1/(1 + Λ); Heitz 2014, "Understanding the Masking-Shadowing Function in
/// Microfacet-Based BRDFs").
#[cfg(test)]
pub(super) fn lambda(alpha: f32, v: Vec3) -> f32 {
    let tan2 = (v.x * v.x + v.y * v.y) / (v.z * v.z);
    0.5 * (-1.0 + (1.0 + alpha * alpha * tan2).sqrt())
}

/// G1(v)/cosθv for GGX, v.z > 0: G1 = 2/(1 + √(1 + α² tan²θv)) (Walter et al. 2007, eq. 34)
/// multiplied through by cosθv, i.e. 2/(cosθv + √(cos²θv + α² sin²θv)). Bounded by 2/α·…,
/// finite at grazing, and 1 at normal incidence.
#[inline(always)]
pub(super) fn g1_over_cos(alpha: f32, v: Vec3) -> f32 {
    let sin2 = v.x * v.x + v.y * v.y;
    2.0 / (v.z + (v.z * v.z + alpha * alpha * sin2).sqrt())
}

/// A normal drawn from the visible normals D_wo(m) of GGX for wo.z > 0 (Heitz 2018, "Sampling
/// the GGX Distribution of Visible Normals", JCGT 7(4), listing 1): stretch wo to the
/// hemisphere configuration, sample the projected hemisphere by a disk point warped towards
/// the visible half, reproject, and unstretch.
#[inline]
pub(super) fn sample_visible(alpha: f32, wo: Vec3, u: Vec2) -> Vec3 {
    let (sin_phi, cos_phi) = visible_disk_angle(u.y);
    sample_visible_at(alpha, wo, u.x, sin_phi, cos_phi)
}

/// The sine and cosine of `sample_visible`'s disk angle φ = 2π·u.y (libm: a lane kernel
/// forms them outside its loop and passes them to [`sample_visible_at`]).
#[inline]
pub fn visible_disk_angle(u_y: f32) -> (f32, f32) {
    (TAU * u_y).sin_cos()
}

/// `sample_visible` (GGX's [`sample_m`](super::MicrofacetDistribution::sample_m)) given u.x
/// and the sine and cosine of the disk angle ([`visible_disk_angle`]): the rest of Heitz's listing 1, without branches (its two tests
/// are selects), so that a lane kernel can run it inside its loop, with the same bits.
#[inline(always)]
pub fn sample_visible_at(alpha: f32, wo: Vec3, u_x: f32, sin_phi: f32, cos_phi: f32) -> Vec3 {
    // The disk point's radius.
    let r = u_x.sqrt();
    // Section 3.2: the view direction in the hemisphere (α = 1) configuration.
    let vh = Vec3::new(alpha * wo.x, alpha * wo.y, wo.z).normalize_or(Vec3::Z);
    // Section 4.1: an orthonormal basis about vh (any tangent at normal incidence).
    let lensq = vh.x * vh.x + vh.y * vh.y;
    let t1 = if lensq > 0.0 {
        Vec3::new(-vh.y, vh.x, 0.0) * lensq.sqrt().recip()
    } else {
        Vec3::X
    };
    let t2 = vh.cross(t1);
    // Section 4.2: a uniform disk point, warped onto the projected visible hemisphere.
    let p1 = r * cos_phi;
    let s = 0.5 * (1.0 + vh.z);
    let p2 = (1.0 - s) * (1.0 - p1 * p1).max(0.0).sqrt() + s * (r * sin_phi);
    // Section 4.3: reprojection onto the hemisphere.
    let nh = p1 * t1 + p2 * t2 + (1.0 - p1 * p1 - p2 * p2).max(0.0).sqrt() * vh;
    // Section 3.4: back to the ellipsoid (α) configuration.
    Vec3::new(alpha * nh.x, alpha * nh.y, nh.z.max(0.0)).normalize_or(Vec3::Z)
}
