//! Stage 3: the shading of one path at its hit: next-event estimation into the shadow queue,
//! then the continuation direction, throughput update and Russian roulette, all through the
//! shared scalar dispatch on the material kind (so every kind is handled).

use super::continue_lanes::ContinueLanes;
use super::light_lanes::{LaneBsdf, LaneWeighting, LightLanes};
use super::paths::PathColumns;
use super::shadow::ShadowQueue;
use crate::shading::continuation::continue_path;
use crate::shading::light_sampling::{light_shadow_ray, sample_lights, uses_light_sampling};
use crate::shading::mask::{Passage, passage};
use crate::shading::surface::SurfaceHit;
use crate::strategy::Strategy;
use glam::Vec3;
use radiant_sampling::roulette::RoulettePolicy;
use radiant_sampling::sampler::Sampler;
use radiant_scene::{MaterialKind, Scene};

/// What shading leaves for the direct-light step of one vertex.
///
/// Invariant: for a row shaded this bounce, `direct` starts at zero; the shadow stage adds the
/// vertex's unoccluded light samples to `direct`, and the path then gains `β · direct`, β being
/// the wave's `beta` at the vertex (shading writes only the next bounce's rows, so the wave's
/// β is the vertex's until the bounce ends).
#[derive(Clone, Debug, Default)]
pub struct VertexColumns {
    /// Σ unoccluded light-sample contributions at the vertex.
    pub direct: Vec<Vec3>,
    /// The rows shaded this bounce, in shading order.
    pub shaded: Vec<u32>,
}

impl VertexColumns {
    /// Zeroes `direct` for `n` rows (one fill, not a store per shaded row) and forgets the
    /// shaded rows.
    pub fn reset(&mut self, n: usize) {
        self.shaded.clear();
        self.direct.clear();
        self.direct.resize(n, Vec3::ZERO);
    }
}

/// The lanes diffuse and GGX rough-conductor vertices are valued in (see
/// [`shade_row`]).
#[derive(Clone, Debug)]
pub struct DiffuseLanes {
    /// Light samples of diffuse vertices.
    pub light: LightLanes,
    /// Light samples of rough-conductor vertices that [`LightLanes::takes_rough`].
    pub rough_light: LightLanes,
    /// Continuations of diffuse vertices.
    pub next: ContinueLanes,
    /// Continuations of rough-conductor vertices that [`LightLanes::takes_rough`].
    pub rough_next: ContinueLanes,
    /// Whether continuations go to `next` (not when directions are sampled uniformly, which is
    /// not the Lambertian BSDF's own sampling).
    pub continue_in_lanes: bool,
    /// Whether light samples go to `light` and `rough_light`: not in a scene with delta lights
    /// or an environment map, which the lanes do not value (their vertices' light samples are valued by the scalar
    /// [`sample_lights`], the loop's code, so the film stays the loop's bit for bit).
    pub light_in_lanes: bool,
}

impl Default for DiffuseLanes {
    fn default() -> Self {
        Self {
            light: LightLanes::new(LaneBsdf::Lambert),
            rough_light: LightLanes::new(LaneBsdf::Ggx),
            next: ContinueLanes::new(false),
            rough_next: ContinueLanes::new(true),
            continue_in_lanes: false,
            light_in_lanes: true,
        }
    }
}

/// Shades path `i` of `paths` at `s`: queues its light samples, then samples the continuation
/// (the loop integrator's second half of a bounce, operation for operation, drawing the same
/// numbers from the path's stream). A path that goes on is appended to `next` with its next
/// ray, throughput, depth and MIS state; returns its row there, `None` if the path ends.
///
/// With `lanes`, a diffuse
/// vertex's light samples go to the light lanes and (unless directions are sampled uniformly)
/// its continuation to the continuation lanes, to be valued by their kernels; the function then
/// returns `None` and the continuation lanes set the path's row later. A GGX rough conductor
/// that [`LightLanes::takes_rough`] does the same with the rough light and continuation lanes.
/// Other vertices, and every normal-mapped or masked one ([`SurfaceHit::perturbed`],
/// [`SurfaceHit::opacity`]), are valued here. At a masked vertex the mask's choice
/// ([`passage`]) follows the light samples; `passed` is set when the path went through.
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn shade_row(
    scene: &Scene,
    strategy: &Strategy,
    policy: RoulettePolicy,
    i: usize,
    s: &SurfaceHit,
    paths: &mut PathColumns,
    next: &mut PathColumns,
    vertex: &mut VertexColumns,
    queue: &mut ShadowQueue,
    lanes: Option<&mut DiffuseLanes>,
    passed: &mut bool,
) -> Option<u32> {
    vertex.shaded.push(i as u32);
    let sampler = &mut paths.stream(i);
    // A normal-mapped or masked vertex is valued here, by the scalar functions that carry its
    // perturbation factor and opacity; the lanes' kernels value plain BSDFs only.
    let lanes = lanes.filter(|_| !s.perturbed && s.opacity == 1.0);
    let diffuse = s.material.kind == MaterialKind::Diffuse;
    let rough = match lanes {
        Some(_) if !diffuse => LightLanes::takes_rough(scene, strategy, s),
        _ => None,
    };
    match (lanes, rough) {
        (Some(lanes), _) if diffuse => {
            let rho = scene.materials.diffuse[s.material.index as usize].albedo;
            if !lanes.light_in_lanes {
                queue_light_samples(scene, strategy, i, s, sampler, queue);
            } else if uses_light_sampling(scene, strategy, s) {
                make_room(scene, strategy, &mut lanes.light, queue);
                lanes
                    .light
                    .push_vertex(scene, strategy, i as u32, s, rho, sampler);
            }
            if lanes.continue_in_lanes {
                lanes.next.push_vertex(paths, i, s, rho);
                return None;
            }
        }
        (Some(lanes), Some(m)) => {
            if !lanes.light_in_lanes {
                queue_light_samples(scene, strategy, i, s, sampler, queue);
            } else if uses_light_sampling(scene, strategy, s) {
                let light = &mut lanes.rough_light;
                make_room(scene, strategy, light, queue);
                light.push_rough_vertex(scene, strategy, i as u32, s, m, sampler);
            }
            if lanes.continue_in_lanes {
                lanes.rough_next.push_rough_vertex(paths, i, s, m);
                return None;
            }
        }
        _ => queue_light_samples(scene, strategy, i, s, sampler, queue),
    }
    let (beta, depth) = (paths.beta[i], paths.depth[i]);
    if s.opacity < 1.0 {
        // The mask's choice after its light samples, as the loop makes it.
        if let Some(row) = mask_choice(policy, i, s, paths, next, passed) {
            return row;
        }
    }
    let c = continue_path(
        scene,
        strategy,
        policy,
        s,
        beta,
        depth,
        &mut paths.stream(i),
    )?;
    let row = next.push_continued(paths, i, &c.ray, c.beta, c.pdf, c.is_delta, c.ray.origin);
    next.depth[row as usize] += c.extra_depth;
    Some(row)
}

/// The choice at path `i`'s masked vertex `s` ([`passage`]): `None` for the nested BSDF,
/// else what [`shade_row`] returns (the pass-through's row in `next`, or `None` when roulette
/// ended it), `passed` set. Out of line, so that unmasked scenes' code is as before.
#[cold]
#[inline(never)]
fn mask_choice(
    policy: RoulettePolicy,
    i: usize,
    s: &SurfaceHit,
    paths: &mut PathColumns,
    next: &mut PathColumns,
    passed: &mut bool,
) -> Option<Option<u32>> {
    let (beta, depth) = (paths.beta[i], paths.depth[i]);
    let direction = paths.rays.get(i).direction;
    let through = match passage(policy, s, direction, beta, depth, &mut paths.stream(i)) {
        Passage::Nested => return None,
        Passage::Through(c) => {
            Some(next.push_continued(paths, i, &c.ray, c.beta, c.pdf, true, c.ray.origin))
        }
        Passage::Ends => None,
    };
    *passed = true;
    Some(through)
}

/// The scalar light samples of path `i`'s vertex `s` ([`sample_lights`]), each queued with its
/// shadow ray.
#[inline]
fn queue_light_samples(
    scene: &Scene,
    strategy: &Strategy,
    i: usize,
    s: &SurfaceHit,
    sampler: &mut impl Sampler,
    queue: &mut ShadowQueue,
) {
    sample_lights(scene, strategy, s, sampler, |ls| {
        queue.push(i as u32, light_shadow_ray(s, &ls), ls.contribution);
    });
}

/// Flushes `light` into `queue` if one more vertex's samples might not fit.
#[inline]
fn make_room(scene: &Scene, strategy: &Strategy, light: &mut LightLanes, queue: &mut ShadowQueue) {
    if light.nearly_full(scene) {
        light.flush(LaneWeighting::of(strategy), queue);
    }
}
