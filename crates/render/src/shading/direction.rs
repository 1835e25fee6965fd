//! The direction sampling strategies: uniform, cosine, or the BSDF's own.

use super::bsdf_dispatch;
use super::hit_material::HitMaterial;
use crate::strategy::DirectionSampling;
use glam::{Vec2, Vec3};
use radiant_sampling::warp::{
    cosine_hemisphere_pdf, sample_cosine_hemisphere, sample_uniform_hemisphere,
    uniform_hemisphere_pdf,
};
use radiant_scene::bsdf::BsdfSample;
use radiant_scene::{MaterialKind, MaterialTable};

/// A continuation direction under `strategy`, with weight f·cos/pdf, from the uniforms `u`
/// (and `u_lobe`, [`bsdf_dispatch::sample`]'s). Materials with a delta lobe are always sampled
/// by their BSDF: no other technique can find the delta's direction (a mixed material's sample
/// says whether it came from the delta); so are transmitting ones, whose far side the
/// hemispherical strategies do not reach ([`bsdf_dispatch::bsdf_sampled_only`]). Cosine sampling of a diffuse
/// material is the BSDF's own sampling (the same density), so it is delegated to it and the
/// weight is exactly ρ, with no f·cos/pdf rounding (the lecture's analog case).
#[inline]
pub fn sample_direction(
    strategy: DirectionSampling,
    table: &MaterialTable,
    m: HitMaterial,
    wo: Vec3,
    u: Vec2,
    u_lobe: f32,
) -> Option<BsdfSample> {
    let wi = match strategy {
        _ if bsdf_dispatch::bsdf_sampled_only(m) => {
            return bsdf_dispatch::sample(table, m, wo, u, u_lobe);
        }
        DirectionSampling::Bsdf => return bsdf_dispatch::sample(table, m, wo, u, u_lobe),
        DirectionSampling::Cosine
            if matches!(
                m.kind,
                MaterialKind::Diffuse | MaterialKind::TexturedDiffuse
            ) =>
        {
            return bsdf_dispatch::sample(table, m, wo, u, u_lobe);
        }
        DirectionSampling::Uniform => sample_uniform_hemisphere(u),
        DirectionSampling::Cosine => sample_cosine_hemisphere(u),
    };
    let pdf = direction_pdf(strategy, table, m, wo, wi);
    if !(pdf > 0.0) || wi.z <= 0.0 {
        return None;
    }
    let weight = bsdf_dispatch::eval(table, m, wo, wi) * (wi.z / pdf);
    Some(BsdfSample {
        wi,
        weight,
        pdf,
        is_delta: false,
    })
}

/// The solid-angle density with which `strategy` picks wi: 0 for pure delta materials; for a
/// material with a delta lobe beside others, or one that transmits, the BSDF's own density of
/// its non-delta samples (that is the technique [`sample_direction`] uses for it, whatever
/// `strategy`).
#[inline]
pub fn direction_pdf(
    strategy: DirectionSampling,
    table: &MaterialTable,
    m: HitMaterial,
    wo: Vec3,
    wi: Vec3,
) -> f32 {
    if bsdf_dispatch::is_delta(m) {
        return 0.0;
    }
    if bsdf_dispatch::bsdf_sampled_only(m) {
        return bsdf_dispatch::pdf(table, m, wo, wi);
    }
    match strategy {
        DirectionSampling::Bsdf => bsdf_dispatch::pdf(table, m, wo, wi),
        DirectionSampling::Uniform => uniform_hemisphere_pdf(wi),
        DirectionSampling::Cosine => cosine_hemisphere_pdf(wi),
    }
}
