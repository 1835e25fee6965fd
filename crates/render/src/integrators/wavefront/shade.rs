//! Stage 3: the shading of one path at its hit: next-event estimation into the shadow queue,
//! then the continuation direction, throughput update and Russian roulette, all through the
//! shared scalar dispatch on the material kind (so every kind is handled).

use super::paths::PathColumns;
use super::shadow::ShadowQueue;
use crate::shading::continuation::continue_path;
use crate::shading::light_sampling::{light_shadow_ray, sample_lights};
use crate::shading::surface::SurfaceHit;
use crate::strategy::Strategy;
use glam::Vec3;
use radiant_sampling::roulette::RoulettePolicy;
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
    /// The rows shaded this bounce, in shading order.
    pub shaded: Vec<u32>,
}

impl VertexColumns {
    /// Makes room for `n` rows (values are set by shading) and forgets the shaded rows.
    pub fn reset(&mut self, n: usize) {
        self.shaded.clear();
        self.beta.resize(n, Vec3::ZERO);
        self.direct.resize(n, Vec3::ZERO);
    }
}

/// Shades path `i` at `s`: queues its light samples, then samples the continuation (the loop
/// integrator's second half of a bounce, operation for operation, drawing the same numbers from
/// the path's stream). Returns whether the path goes on; one that does gets its next ray,
/// throughput, depth and MIS state.
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn shade_row(
    scene: &Scene,
    strategy: &Strategy,
    policy: RoulettePolicy,
    i: usize,
    s: &SurfaceHit,
    paths: &mut PathColumns,
    vertex: &mut VertexColumns,
    queue: &mut ShadowQueue,
) -> bool {
    vertex.beta[i] = paths.beta[i];
    vertex.direct[i] = Vec3::ZERO;
    vertex.shaded.push(i as u32);
    let sampler = &mut paths.sampler[i];
    sample_lights(scene, strategy, s, sampler, |ls| {
        queue.push(i as u32, light_shadow_ray(s, &ls), ls.contribution);
    });
    continue_row(scene, policy, strategy, s, paths, i)
}

/// The continuation of path `i` at `s` ([`continue_path`]) written back into its row. Returns
/// whether the path goes on.
#[inline]
fn continue_row(
    scene: &Scene,
    policy: RoulettePolicy,
    strategy: &Strategy,
    s: &SurfaceHit,
    paths: &mut PathColumns,
    i: usize,
) -> bool {
    let sampler = &mut paths.sampler[i];
    let depth = paths.depth[i];
    let Some(next) = continue_path(scene, strategy, policy, s, paths.beta[i], depth, sampler)
    else {
        return false;
    };
    paths.beta[i] = next.beta;
    paths.prev_pdf[i] = next.pdf;
    paths.prev_delta[i] = next.is_delta;
    paths.prev_p[i] = s.p;
    paths.set_ray(i, &next.ray);
    paths.depth[i] += 1;
    true
}
