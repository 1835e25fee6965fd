//! Stage 3b: the shading kernel, run over one material kind's bucket at a time: next-event
//! estimation into the shadow queue, then the continuation direction, throughput update and
//! Russian roulette.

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
        alive[i] = continue_row(scene, policy, strategy, s, paths, i);
    }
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
    paths.origin[i] = next.ray.origin;
    paths.direction[i] = next.ray.direction;
    paths.depth[i] += 1;
    true
}
