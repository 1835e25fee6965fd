//! Stage 3b: the shading kernel, run over one material kind's bucket at a time: next-event
//! estimation into the shadow queue, then the continuation direction, throughput update and
//! Russian roulette.

use super::paths::PathColumns;
use super::shadow::ShadowQueue;
use crate::shading::bsdf_dispatch;
use crate::shading::direction::sample_direction;
use crate::shading::light_sampling::{light_shadow_ray, sample_lights};
use crate::shading::surface::SurfaceHit;
use crate::strategy::Strategy;
use glam::Vec3;
use radiant_geometry::offset_ray_origin_with_error;
use radiant_sampling::roulette::{RouletteInput, RoulettePolicy, survives};
use radiant_sampling::sampler::Sampler;
use radiant_scene::Scene;

/// What shading leaves for the direct-light step of one vertex.
///
/// Invariant: for a row shaded this bounce, `beta` is the path's throughput at the vertex
/// (before the continuation's weight) and `direct` starts at zero; the shadow stage adds the
/// vertex's unoccluded light samples to `direct`, and the path then gains `beta · direct`.
#[derive(Clone, Debug, Default)]
pub struct VertexColumns {
    /// β at the vertex.
    pub beta: Vec<Vec3>,
    /// Σ unoccluded light-sample contributions at the vertex.
    pub direct: Vec<Vec3>,
}

impl VertexColumns {
    /// Makes room for `n` rows (values are set by shading).
    pub fn resize(&mut self, n: usize) {
        self.beta.resize(n, Vec3::ZERO);
        self.direct.resize(n, Vec3::ZERO);
    }
}

/// Shades the rows `rows` (all of one material kind): for each, queues its light samples, then
/// samples the continuation (the loop integrator's second half of a bounce, operation for
/// operation, drawing the same numbers from the path's stream). A path that ends here has
/// `alive` cleared; one that goes on gets its next ray, throughput, depth and MIS state.
#[allow(clippy::too_many_arguments)]
pub fn shade_bucket(
    scene: &Scene,
    strategy: &Strategy,
    policy: RoulettePolicy,
    rows: &[u32],
    surface: &[SurfaceHit],
    paths: &mut PathColumns,
    alive: &mut [bool],
    vertex: &mut VertexColumns,
    queue: &mut ShadowQueue,
) {
    for &row in rows {
        let i = row as usize;
        let s = &surface[i];
        vertex.beta[i] = paths.beta[i];
        vertex.direct[i] = Vec3::ZERO;
        let sampler = &mut paths.sampler[i];
        sample_lights(scene, strategy, s, sampler, |ls| {
            queue.push(row, &light_shadow_ray(s, &ls), ls.contribution);
        });
        alive[i] = continue_path(scene, policy, strategy, s, paths, i);
    }
}

/// The continuation of path `i` at `s`: direction sample, β update, roulette. Returns whether
/// the path goes on.
#[inline]
fn continue_path(
    scene: &Scene,
    policy: RoulettePolicy,
    strategy: &Strategy,
    s: &SurfaceHit,
    paths: &mut PathColumns,
    i: usize,
) -> bool {
    let sampler = &mut paths.sampler[i];
    let u = sampler.next_2d();
    let Some(bs) = sample_direction(
        strategy.direction,
        &scene.materials,
        s.material,
        s.wo_local,
        u,
    ) else {
        return false;
    };
    let wi = s.frame.to_world(bs.wi);
    if !(wi.dot(s.ng) > 0.0) || bs.weight == Vec3::ZERO {
        return false;
    }
    let beta = paths.beta[i] * bs.weight;
    paths.beta[i] = beta;
    let input = RouletteInput {
        albedo: bsdf_dispatch::albedo(&scene.materials, s.material, s.wo_local).max_element(),
        sampled_weight: bs.weight.max_element(),
        throughput: beta.max_element(),
        depth: paths.depth[i],
    };
    let q = policy.survival(&input);
    if !survives(q, sampler.next_1d()) {
        return false;
    }
    paths.beta[i] = beta / q;
    paths.prev_pdf[i] = bs.pdf;
    paths.prev_delta[i] = bs.is_delta;
    paths.prev_p[i] = s.p;
    paths.origin[i] = offset_ray_origin_with_error(s.p, s.p_error, s.ng);
    paths.direction[i] = wi;
    paths.depth[i] += 1;
    true
}
