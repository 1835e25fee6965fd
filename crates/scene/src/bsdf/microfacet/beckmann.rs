//! The Beckmann distribution, its Smith masking (rational approximation), and sampling of
//! D(m)·cosθm.

use core::f32::consts::{FRAC_1_PI, TAU};
use glam::{Vec2, Vec3};

/// Exponents beyond this give D < e^-80/(πα²cos⁴θ), far below anything a render resolves;
/// D is set to 0 there so that exp(−∞)/cos⁴θ (0/0 at m.z → 0) is never formed.
const MAX_EXPONENT: f32 = 80.0;

/// Beckmann D(m) = exp(−tan²θm/α²) / (π α² cos⁴θm) (Walter et al. 2007, eq. 25; Mitsuba 3's
/// `MicrofacetDistribution::eval`), with tan²θm = (m_x² + m_y²)/m_z².
///
/// Where the exponent exceeds [`MAX_EXPONENT`] it returns 0; below it cos²θm ≥ 1/(1 + 80α²),
/// so the quotient is finite.
#[inline]
pub(super) fn d(alpha: f32, m: Vec3) -> f32 {
    if !(m.z > 0.0) {
        return 0.0;
    }
    let a2 = alpha * alpha;
    let cos2 = m.z * m.z;
    let exponent = (m.x * m.x + m.y * m.y) / (a2 * cos2);
    if !(exponent <= MAX_EXPONENT) {
        return 0.0;
    }
    (-exponent).exp() * FRAC_1_PI / (a2 * cos2 * cos2)
}

/// G1(v)/cosθv for Beckmann, v.z > 0, from Walter et al. 2007, eq. 27's rational approximation
/// of the Smith G1 (relative error < 0.35%, the form Mitsuba 3's `smith_g1` uses, so results
/// match it): with a = 1/(α tanθv),
/// G1 = (3.535a + 2.181a²)/(1 + 2.276a + 2.577a²) for a < 1.6, else 1.
///
/// Divided through by cosθv: for a < 1.6, G1/cosθv = (3.535 + 2.181a)/(α sinθv (1 + 2.276a +
/// 2.577a²)), since a/cosθv = 1/(α sinθv); there sinθv > cosθv/(1.6α) > 0, and the value stays
/// finite as cosθv → 0.
#[inline]
pub(super) fn g1_over_cos(alpha: f32, v: Vec3) -> f32 {
    let sin = (v.x * v.x + v.y * v.y).sqrt();
    let a = v.z / (alpha * sin);
    if !(a < 1.6) {
        return 1.0 / v.z;
    }
    (3.535 + 2.181 * a) / (alpha * sin * (1.0 + 2.276 * a + 2.577 * a * a))
}

/// A normal with density D(m)·cosθm per steradian (Walter et al. 2007, eq. 28):
/// tan²θm = −α² ln(1 − u.x), φm = 2π u.y. ln(1 − u.x) is `ln_1p(−u.x)`, finite for u.x < 1.
#[inline]
pub(super) fn sample(alpha: f32, u: Vec2) -> Vec3 {
    let tan2 = -alpha * alpha * (-u.x).ln_1p();
    let cos = (1.0 + tan2).sqrt().recip();
    let sin = (tan2 * cos * cos).max(0.0).sqrt();
    let (sin_phi, cos_phi) = (TAU * u.y).sin_cos();
    Vec3::new(sin * cos_phi, sin * sin_phi, cos)
}
