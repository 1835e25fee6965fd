//! Vector helpers of the local shading frame (normal = +z).

use glam::Vec3;

/// The mirror reflection of `w` about the unit normal `m`: 2(w·m)m − w. Both point away from
/// the surface.
#[inline(always)]
pub fn reflect(w: Vec3, m: Vec3) -> Vec3 {
    2.0 * w.dot(m) * m - w
}

/// The mirror direction of `wo` about the local normal +z: (−wo.x, −wo.y, wo.z).
#[inline]
pub fn mirror(wo: Vec3) -> Vec3 {
    Vec3::new(-wo.x, -wo.y, wo.z)
}

/// The half vector m = (wo + wi)/|wo + wi| of a reflection (Walter et al. 2007, eq. 13) with
/// the cosine wo·m = wi·m = |wo + wi|/2 (for unit wo, wi), or `None` when wo + wi vanishes
/// (wi = −wo), where m is undefined.
///
/// The cosine is formed symmetrically from |wo + wi| rather than as wo·m: when wo and wi are
/// nearly opposite (both grazing), the rounding of m makes wo·m and wi·m differ by far more than
/// their size, and F(wo·m) would break reciprocity.
#[inline]
pub fn half_vector(wo: Vec3, wi: Vec3) -> Option<(Vec3, f32)> {
    let (m, cos, defined) = half_vector_parts(wo, wi);
    defined.then_some((m, cos))
}

/// [`half_vector`] without a branch: `(m, wo·m, defined)`, where m and wo·m are meaningless
/// (NaN or infinite, never a trap) unless `defined`, for callers that select on `defined`.
#[inline(always)]
pub fn half_vector_parts(wo: Vec3, wi: Vec3) -> (Vec3, f32, bool) {
    let h = wo + wi;
    let len = h.length();
    (h * len.recip(), 0.5 * len, len > 0.0)
}
