//! The continuation of a path at a vertex: sample a direction, update the throughput β, and
//! play Russian roulette (pbrt-v4 §13.4.2–13.4.3; the lecture's loop). The loop and the
//! wavefront integrators share it, so they draw the same numbers in the same order.

use super::bsdf_dispatch;
use super::contact;
use super::direction::sample_direction;
use super::guided;
use super::surface::SurfaceHit;
use crate::strategy::Strategy;
use glam::Vec3;
use radiant_geometry::{Ray, offset_ray_origin_with_error};
use radiant_sampling::frame::Frame;
use radiant_sampling::guiding::Quadtree;
use radiant_sampling::roulette::{RouletteInput, RoulettePolicy, survives};
use radiant_sampling::sampler::Sampler;
use radiant_scene::Scene;
use radiant_scene::bsdf::BsdfSample;

/// A path that goes on from a vertex.
#[derive(Clone, Copy, Debug)]
pub struct Continuation {
    /// The next ray: from the vertex, offset past its error bound, along the sampled wi.
    pub ray: Ray,
    /// β after the sample's weight f·cos/pdf and roulette's division by q.
    pub beta: Vec3,
    /// Solid-angle density (sr⁻¹) of wi, for the MIS weight of emission found along it; at a
    /// mask, times its opacity α (Mitsuba's `MaskBSDF::sample` scales the nested sample's pdf
    /// by α, `super::mask`).
    pub pdf: f32,
    /// Whether no light technique can produce wi, so that emission found along it has MIS
    /// weight 1: wi came from a delta lobe (no density), or it is a transmission (wi below the
    /// surface: next-event estimation samples lights on the reflected side only).
    pub is_delta: bool,
    /// Vertices taken in place before the ray: the bounces in a coplanar contact's gap
    /// ([`super::contact::through_contact`]), 0 elsewhere. The ray is segment
    /// `depth + 1 + extra_depth`.
    pub extra_depth: u32,
}

/// Continue the path of throughput `beta` at vertex `s` (segment `depth` just traced): two
/// uniforms for the direction (and a third for the choice of lobe of the kinds that
/// [`bsdf_dispatch::uses_lobe_uniform`]), one for roulette. `None` when the path ends: no sample, a
/// direction on the wrong side of the geometric surface ([`spawn_ray`]), a zero weight, or
/// roulette.
#[inline]
pub fn continue_path(
    scene: &Scene,
    strategy: &Strategy,
    policy: RoulettePolicy,
    s: &SurfaceHit,
    beta: Vec3,
    depth: u32,
    sampler: &mut impl Sampler,
) -> Option<Continuation> {
    let u = sampler.next_2d();
    let u_lobe = bsdf_dispatch::lobe_uniform(s.material, sampler);
    let bs = sample_direction(
        strategy.direction,
        &scene.materials,
        s.material,
        s.wo_local,
        u,
        u_lobe,
    )?;
    let bs = crate::fault::direction_sample(strategy, s, bs);
    continue_with(scene, strategy, policy, s, beta, depth, sampler, bs)
}

/// [`continue_path`] at a guided vertex ([`guided::is_guided`]): the direction from the
/// mixture of `guide` and the direction strategy ([`guided::sample_guided`]), from one uniform
/// for the choice, two for the direction, then one for roulette. The continuation's `pdf` is
/// the mixture density, the BSDF-side density of the emission MIS weight at the next hit.
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn continue_path_guided(
    scene: &Scene,
    strategy: &Strategy,
    policy: RoulettePolicy,
    s: &SurfaceHit,
    guide: &Quadtree,
    beta: Vec3,
    depth: u32,
    sampler: &mut impl Sampler,
) -> Option<Continuation> {
    let u_choice = sampler.next_1d();
    let u = sampler.next_2d();
    let bs = guided::sample_guided(
        strategy,
        &scene.materials,
        s.material,
        &s.frame,
        s.wo_local,
        guide,
        u_choice,
        u,
    )?;
    continue_with(scene, strategy, policy, s, beta, depth, sampler, bs)
}

/// The rest of a continuation once its direction sample `bs` is drawn: the exit side, β, and
/// roulette (one uniform). The one tail of [`continue_path`] and [`continue_path_guided`].
/// A direction into a coplanar contact's gap first takes the gap's bounces in place
/// ([`contact::through_contact`]); the ray then leaves from where the walk leaves the gap.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn continue_with(
    scene: &Scene,
    strategy: &Strategy,
    policy: RoulettePolicy,
    s: &SurfaceHit,
    beta: Vec3,
    depth: u32,
    sampler: &mut impl Sampler,
    bs: BsdfSample,
) -> Option<Continuation> {
    let (wi, n) = exit_side(s, bs.wi)?;
    let weight = s.perturbed_value(bs.weight, bs.wi);
    if weight == Vec3::ZERO {
        return None;
    }
    let albedo = bsdf_dispatch::albedo(&scene.materials, s.material, s.wo_local);
    if let Some(partner) = contact::gap_entered(scene, s, wi) {
        let exit =
            contact::through_contact(scene, strategy, s, depth, partner, wi, weight, sampler)?;
        let (q, beta) = roulette_step(policy, beta, exit.weight, albedo, depth);
        if !survives(q, sampler.next_1d()) {
            return None;
        }
        let x = &exit.surface;
        return Some(Continuation {
            ray: Ray::new(
                offset_ray_origin_with_error(x.p, x.p_error, exit.n),
                exit.wi,
            ),
            beta,
            pdf: s.opacity * bs.pdf,
            is_delta: true,
            extra_depth: exit.vertices,
        });
    }
    let (q, beta) = roulette_step(policy, beta, weight, albedo, depth);
    if !survives(q, sampler.next_1d()) {
        return None;
    }
    Some(Continuation {
        ray: Ray::new(offset_ray_origin_with_error(s.p, s.p_error, n), wi),
        beta,
        pdf: s.opacity * bs.pdf,
        is_delta: bs.is_delta || bs.wi.z < 0.0,
        extra_depth: 0,
    })
}

/// The throughput update and roulette of a continuation (pbrt-v4 §13.4.3): a path of
/// throughput `beta` at a vertex of directional albedo `albedo` (segment `depth` just traced)
/// sampled a direction of weight f·cos/pdf = `weight`; returns roulette's survival probability
/// q under `policy` and β·weight/q, the throughput if the path survives. Always inlined, and
/// selects only once `policy` is constant (the continuation kernel calls it per lane).
#[inline(always)]
pub fn roulette_step(
    policy: RoulettePolicy,
    beta: Vec3,
    weight: Vec3,
    albedo: Vec3,
    depth: u32,
) -> (f32, Vec3) {
    let beta = beta * weight;
    let input = RouletteInput {
        albedo: albedo.max_element(),
        sampled_weight: weight.max_element(),
        throughput: beta.max_element(),
        depth,
    };
    let q = policy.survival(&input);
    (q, beta / q)
}

/// The ray leaving `s` along the sampled local direction `wi_local`, its origin offset past the
/// hit's error bound to the side it leaves through ([`exit_side`]).
#[inline]
pub fn spawn_ray(s: &SurfaceHit, wi_local: Vec3) -> Option<Ray> {
    let (wi, n) = exit_side(s, wi_local)?;
    Some(Ray::new(
        offset_ray_origin_with_error(s.p, s.p_error, n),
        wi,
    ))
}

/// The world direction of the sampled local `wi_local` and the geometric normal of the side it
/// leaves through, or `None` when the geometric normal disagrees with the shading frame about
/// that side (a light leak through the shading normal).
///
/// A reflection (wi_local.z > 0) must leave on the viewer's side, wi·ng > 0: normal ng. A
/// transmission (wi_local.z < 0, only from kinds that [`bsdf_dispatch::transmits`]) must leave
/// on the far side, wi·ng < 0: normal −ng, so the spawned ray starts below the surface. For
/// other kinds this costs the one sign test on wi_local.z beyond the old `wi·ng > 0`.
#[inline]
pub fn exit_side(s: &SurfaceHit, wi_local: Vec3) -> Option<(Vec3, Vec3)> {
    let transmits = bsdf_dispatch::transmits(s.material);
    let (exits, wi, n) = exit_side_parts(&s.frame, s.ng, wi_local, transmits);
    exits.then_some((wi, n))
}

/// [`exit_side`] without a branch, for shading frame `frame`, viewer-side geometric normal `ng`
/// and whether the BSDF `transmits`: `(exits, wi, n)`, `exits` being its `Some`. Always inlined
/// (the continuation kernel calls it per lane).
#[inline(always)]
pub fn exit_side_parts(
    frame: &Frame,
    ng: Vec3,
    wi_local: Vec3,
    transmits: bool,
) -> (bool, Vec3, Vec3) {
    let wi = frame.to_world(wi_local);
    let cos_g = wi.dot(ng);
    let reflects = !(wi_local.z < 0.0);
    let exits = if reflects {
        cos_g > 0.0
    } else {
        (cos_g < 0.0) & transmits
    };
    (exits, wi, if reflects { ng } else { -ng })
}
