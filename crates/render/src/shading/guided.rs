//! Guided direction sampling (Müller, Gross and Novák 2017, "Practical Path Guiding", §4–5):
//! at a guided vertex the continuation direction comes from the guide (the sampling quadtree of
//! the SD-tree leaf holding the vertex) with probability α = [`GUIDE_FRACTION`], else from the
//! direction strategy (the BSDF's own sampling by default). The estimator divides by the
//! one-sample mixture density ([`mixture_pdf`], Veach 1997 §9.2.4's one-sample model), which is
//! also the BSDF-side density in the MIS weights of next-event estimation and of emission the
//! continuation finds, so the two techniques' weights still sum to 1.
//!
//! Which vertices are guided ([`is_guided`]): materials without a delta lobe. The guide cannot
//! find a delta's direction, and a mixture of a delta lobe with a guide would need the delta's
//! selection probability in the mixture; such vertices sample their BSDF as without guiding
//! (unbiased either way, as every technique covers the BSDF's support).
//!
//! Densities are per steradian throughout; the quadtree works in world directions, the BSDF in
//! the local shading frame.

use super::bsdf_dispatch;
use super::direction::{direction_pdf, sample_direction};
use super::hit_material::HitMaterial;
use crate::strategy::Strategy;
use glam::{Vec2, Vec3};
use radiant_sampling::frame::Frame;
use radiant_sampling::guiding::Quadtree;
use radiant_scene::MaterialTable;
use radiant_scene::bsdf::BsdfSample;

/// α: the probability of drawing a guided vertex's direction from the guide (the paper's
/// fixed 50 % BSDF-sampling fraction, §5).
pub const GUIDE_FRACTION: f32 = 0.5;

/// Whether a vertex of material `m` samples from the guide mixture: no delta lobe, and no
/// transmission (the guide mixture here covers the reflected side only), i.e. not
/// [`bsdf_dispatch::bsdf_sampled_only`].
#[inline(always)]
pub fn is_guided(m: HitMaterial) -> bool {
    !bsdf_dispatch::bsdf_sampled_only(m)
}

/// The one-sample mixture density α·p_guide + (1 − α)·p_bsdf (both per sr), α =
/// [`GUIDE_FRACTION`]: the density of [`sample_guided`]'s direction, and the BSDF-side density
/// of MIS at a guided vertex. The one formula of both.
#[inline(always)]
pub fn mixture_pdf(p_guide: f32, p_bsdf: f32) -> f32 {
    GUIDE_FRACTION * p_guide + (1.0 - GUIDE_FRACTION) * p_bsdf
}

/// The BSDF-side density of the local direction `wi_local` (world `wi`) at a vertex of material
/// `m`: the mixture with `guide` when there is one (a guided vertex), else the direction
/// strategy's own ([`direction_pdf`]).
#[inline(always)]
pub fn bsdf_side_pdf(
    strategy: &Strategy,
    table: &MaterialTable,
    m: HitMaterial,
    wo_local: Vec3,
    wi_local: Vec3,
    wi: Vec3,
    guide: Option<&Quadtree>,
) -> f32 {
    let p_bsdf = direction_pdf(strategy.direction, table, m, wo_local, wi_local);
    match guide {
        Some(q) => mixture_pdf(q.pdf(wi), p_bsdf),
        None => p_bsdf,
    }
}

/// A continuation direction at a guided vertex (material `m`, shading frame `frame`) from the
/// mixture of `guide` and the direction strategy: `u_choice` < α picks the guide, which draws
/// from `u`; otherwise the strategy draws from `u`. The sample's `pdf` is the mixture density
/// and its weight f·cosθ/pdf; `None` for a direction below the shading surface (these
/// materials only reflect, so f = 0 there) or of zero density.
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn sample_guided(
    strategy: &Strategy,
    table: &MaterialTable,
    m: HitMaterial,
    frame: &Frame,
    wo_local: Vec3,
    guide: &Quadtree,
    u_choice: f32,
    u: Vec2,
) -> Option<BsdfSample> {
    debug_assert!(is_guided(m));
    let (wi_local, f_cos, p_guide, p_bsdf) = if u_choice < GUIDE_FRACTION {
        let gs = guide.sample(u);
        let wi_local = frame.to_local(gs.wi);
        if !(wi_local.z > 0.0) {
            return None;
        }
        let f_cos = bsdf_dispatch::eval(table, m, wo_local, wi_local) * wi_local.z;
        let p_bsdf = direction_pdf(strategy.direction, table, m, wo_local, wi_local);
        (wi_local, f_cos, guide.pdf(gs.wi), p_bsdf)
    } else {
        // Guided kinds never take the lobe uniform (`is_guided` excludes the rough dielectric).
        debug_assert!(!bsdf_dispatch::uses_lobe_uniform(m));
        let bs = sample_direction(strategy.direction, table, m, wo_local, u, 0.0)?;
        // f·cosθ from the strategy's own weight f·cosθ/p (p > 0 for a non-delta sample).
        let f_cos = bs.weight * bs.pdf;
        (bs.wi, f_cos, guide.pdf(frame.to_world(bs.wi)), bs.pdf)
    };
    let pdf = crate::fault::guided_pdf(strategy, p_guide, mixture_pdf(p_guide, p_bsdf));
    if !(pdf > 0.0 && pdf.is_finite()) {
        return None;
    }
    let weight = f_cos / pdf;
    weight.is_finite().then_some(BsdfSample {
        wi: wi_local,
        weight,
        pdf,
        is_delta: false,
    })
}
