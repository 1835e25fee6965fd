//! The continuation of a path at a vertex: sample a direction, update the throughput β, and
//! play Russian roulette (pbrt-v4 §13.4.2–13.4.3; the lecture's loop). The loop and the
//! wavefront integrators share it, so they draw the same numbers in the same order.

use super::bsdf_dispatch;
use super::direction::sample_direction;
use super::surface::SurfaceHit;
use crate::strategy::Strategy;
use glam::Vec3;
use radiant_geometry::{Ray, offset_ray_origin_with_error};
use radiant_sampling::roulette::{RouletteInput, RoulettePolicy, survives};
use radiant_sampling::sampler::Sampler;
use radiant_scene::Scene;

/// A path that goes on from a vertex.
#[derive(Clone, Copy, Debug)]
pub struct Continuation {
    /// The next ray: from the vertex, offset past its error bound, along the sampled wi.
    pub ray: Ray,
    /// β after the sample's weight f·cos/pdf and roulette's division by q.
    pub beta: Vec3,
    /// Solid-angle density (sr⁻¹) of wi, for the MIS weight of emission found along it.
    pub pdf: f32,
    /// Whether wi came from a delta lobe (no density).
    pub is_delta: bool,
}

/// Continue the path of throughput `beta` at vertex `s` (segment `depth` just traced): two
/// uniforms for the direction, one for roulette. `None` when the path ends: no sample, a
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
    let bs = sample_direction(
        strategy.direction,
        &scene.materials,
        s.material,
        s.wo_local,
        u,
    )?;
    let bs = crate::fault::direction_sample(strategy, s, bs);
    let (wi, n) = exit_side(s, bs.wi)?;
    if bs.weight == Vec3::ZERO {
        return None;
    }
    let beta = beta * bs.weight;
    let input = RouletteInput {
        albedo: bsdf_dispatch::albedo(&scene.materials, s.material, s.wo_local).max_element(),
        sampled_weight: bs.weight.max_element(),
        throughput: beta.max_element(),
        depth,
    };
    let q = policy.survival(&input);
    if !survives(q, sampler.next_1d()) {
        return None;
    }
    Some(Continuation {
        ray: Ray::new(offset_ray_origin_with_error(s.p, s.p_error, n), wi),
        beta: beta / q,
        pdf: bs.pdf,
        is_delta: bs.is_delta,
    })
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
    let wi = s.frame.to_world(wi_local);
    let cos_g = wi.dot(s.ng);
    if !(wi_local.z < 0.0) {
        (cos_g > 0.0).then_some((wi, s.ng))
    } else {
        (cos_g < 0.0 && bsdf_dispatch::transmits(s.material)).then_some((wi, -s.ng))
    }
}
