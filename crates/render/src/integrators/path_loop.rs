//! The loop form of the path tracer: one path per camera sample, with a throughput β, next-event
//! estimation, MIS, and Russian roulette (pbrt-v4 §13.4 `PathIntegrator`; the lecture's loop).
//!
//! One continuation ray serves both the indirect light and the BSDF technique of direct light:
//! emission it finds is weighted by MIS (the direct term only), and the light technique's sample
//! at each vertex carries the complementary weight.
//!
//! With guiding ([`radiance_guided`]) the continuation at a vertex without a delta lobe samples
//! the one-sample mixture of the SD-tree's guide and the direction strategy, and that mixture's
//! density is the BSDF-side density of both MIS weights ([`crate::shading::guided`]).
//!
//! Surfaces are built through the worker's [`TriangleTable`] ([`with_triangles`]), the memo of
//! per-triangle facts the wavefront integrator uses too.

use crate::guiding::path::{Guidance, NoGuidance};
use crate::shading::contact::resolve_hit;
use crate::shading::continuation::{continue_path, continue_path_guided};
use crate::shading::guided::is_guided;
use crate::shading::hidden::{is_hidden, past_hidden_emitters};
use crate::shading::light_sampling::{emission_weight, escaped_radiance, estimate_direct_guided};
use crate::shading::mask::{Passage, passage, tracks_validity};
use crate::shading::sphere_surface::sphere_surface_hit;
use crate::shading::surface::emitted;
use crate::shading::triangle_table::TriangleTable;
use crate::strategy::Strategy;
use glam::Vec3;
use radiant_geometry::Ray;
use radiant_sampling::sampler::Sampler;
use radiant_scene::Scene;
use std::cell::RefCell;

thread_local! {
    /// Each worker thread's triangle facts, reused across the tiles it renders.
    static TRIANGLES: RefCell<TriangleTable> = RefCell::new(TriangleTable::default());
}

/// Runs `f` with this thread's [`TriangleTable`], in a new generation for `scene` (one per
/// tile: the rows it derives serve all of the tile's samples).
pub fn with_triangles<R>(scene: &Scene, f: impl FnOnce(&mut TriangleTable) -> R) -> R {
    TRIANGLES.with(|table| {
        let mut table = table.borrow_mut();
        table.begin(scene);
        f(&mut table)
    })
}

/// The radiance arriving along the unit-direction camera ray `ray`.
#[inline]
pub fn radiance(scene: &Scene, strategy: &Strategy, ray: Ray, sampler: &mut impl Sampler) -> Vec3 {
    radiance_in(scene, strategy, ray, sampler, &mut TriangleTable::default())
}

/// [`radiance`] with its surfaces built through `triangles` (the same bits).
#[inline]
pub fn radiance_in(
    scene: &Scene,
    strategy: &Strategy,
    ray: Ray,
    sampler: &mut impl Sampler,
    triangles: &mut TriangleTable,
) -> Vec3 {
    trace_path(
        scene,
        strategy,
        ray,
        sampler,
        triangles,
        &mut NoGuidance,
        &mut |_, _| {},
    )
}

/// [`radiance_in`] guided by `guidance` ([`crate::guiding::path`]): at a guided vertex
/// ([`crate::shading::guided::is_guided`]) with a quadtree from it, the continuation samples
/// the guide mixture and next-event estimation weights by the mixture density; while training,
/// `guidance` is told every contribution and vertex. With [`NoGuidance`] this is
/// [`radiance_in`], the same bits.
#[inline]
pub fn radiance_guided<'t>(
    scene: &Scene,
    strategy: &Strategy,
    ray: Ray,
    sampler: &mut impl Sampler,
    triangles: &mut TriangleTable,
    guidance: &mut impl Guidance<'t>,
) -> Vec3 {
    trace_path(
        scene,
        strategy,
        ray,
        sampler,
        triangles,
        guidance,
        &mut |_, _| {},
    )
}

/// [`radiance`], calling `observe(depth, β)` with the throughput of every path that survives a
/// bounce (after roulette's division by q), for tests of the estimator's internals.
pub fn radiance_observed(
    scene: &Scene,
    strategy: &Strategy,
    ray: Ray,
    sampler: &mut impl Sampler,
    observe: &mut impl FnMut(u32, Vec3),
) -> Vec3 {
    let mut triangles = TriangleTable::default();
    trace_path(
        scene,
        strategy,
        ray,
        sampler,
        &mut triangles,
        &mut NoGuidance,
        observe,
    )
}

/// The path of camera ray `ray`, its surfaces built through `triangles`; `observe` as in
/// [`radiance_observed`], `guidance` as in [`radiance_guided`].
#[inline]
fn trace_path<'t>(
    scene: &Scene,
    strategy: &Strategy,
    mut ray: Ray,
    sampler: &mut impl Sampler,
    triangles: &mut TriangleTable,
    guidance: &mut impl Guidance<'t>,
    observe: &mut impl FnMut(u32, Vec3),
) -> Vec3 {
    let policy = strategy.roulette();
    let (mut l, mut beta) = (Vec3::ZERO, Vec3::ONE);
    let (mut prev_pdf, mut prev_delta) = (1.0f32, true);
    // The previous vertex's ray origin: the light pdf of an emitter hit is measured from it, as
    // light sampling at that vertex measured its own (see `sample_light`), so that the two MIS
    // weights of one light point sum to 1.
    let mut prev_p = ray.origin;
    // The segment being traced; a continuation through a coplanar contact's gap skips the
    // vertices it took in place (`Continuation::extra_depth`).
    let mut depth = 1;
    // Whether the path's radiance counts (Mitsuba's `valid_ray`, `shading::mask`): from the
    // start unless the scene's masks make it `track` which paths are valid.
    let track = tracks_validity(scene, strategy);
    let mut valid = !track;
    while depth <= strategy.max_depth {
        crate::control::count_rays(1);
        let Some(hit) = scene.intersect(&ray) else {
            let w = ray.direction;
            if let Some(le) = escaped_radiance(scene, strategy, depth, w, prev_pdf, prev_delta) {
                l += beta * le;
                guidance.add(beta * le);
            }
            break;
        };
        let hit = resolve_hit(scene, &ray, hit);
        let mut s = match hit.sphere() {
            None => triangles.surface_hit(scene, ray.direction, &hit),
            Some(k) => sphere_surface_hit(scene, ray.origin, ray.direction, k, &hit),
        };
        // Reassigned only when hidden: the common path does not move the surface.
        if is_hidden(strategy, depth, &s) {
            match past_hidden_emitters(scene, triangles, ray.direction, &s) {
                Some(behind) => s = behind,
                None => break,
            }
        }
        if let Some(light) = s.light {
            let le = emitted(scene, &s);
            if le != Vec3::ZERO {
                let w = emission_weight(scene, strategy, light, prev_pdf, prev_delta, prev_p, &s);
                l += beta * le * w;
                guidance.add(beta * le * w);
            }
        }
        if track && s.light.is_some() {
            valid = true;
        }
        if depth == strategy.max_depth || !s.reflects {
            // At the maximum depth, or on a surface that does not reflect towards the viewer:
            // the path ends, unless a mask lets it through (`shading::mask`: no light sample,
            // the BSDF being black there).
            if depth == strategy.max_depth || s.opacity == 1.0 {
                valid |= depth < strategy.max_depth;
                break;
            }
            match passage(policy, &s, ray.direction, beta, depth, sampler) {
                Passage::Through(c) => {
                    (prev_pdf, prev_delta, prev_p) = (c.pdf, true, c.ray.origin);
                    (ray, beta) = (c.ray, c.beta);
                    depth += 1;
                    continue;
                }
                Passage::Nested => valid = true,
                Passage::Ends => {}
            }
            break;
        }
        let guide = if is_guided(s.material) {
            guidance.guide_at(s.p)
        } else {
            None
        };
        let direct = beta * estimate_direct_guided(scene, strategy, &s, guide, sampler);
        l += direct;
        guidance.add(direct);
        // A mask's choice, after its light samples as in Mitsuba (`shading::mask`); unmasked
        // hits pay the one compare.
        if s.opacity < 1.0 {
            match passage(policy, &s, ray.direction, beta, depth, sampler) {
                Passage::Through(c) => {
                    (prev_pdf, prev_delta, prev_p) = (c.pdf, true, c.ray.origin);
                    (ray, beta) = (c.ray, c.beta);
                    depth += 1;
                    continue;
                }
                Passage::Ends => break,
                Passage::Nested => {}
            }
        }
        valid = true;
        let next = match guide {
            None => continue_path(scene, strategy, policy, &s, beta, depth, sampler),
            Some(q) => continue_path_guided(scene, strategy, policy, &s, q, beta, depth, sampler),
        };
        let Some(next) = next else {
            break;
        };
        beta = next.beta;
        guidance.leave(s.p, next.ray.direction, next.pdf, next.is_delta, beta);
        observe(depth, beta);
        (prev_pdf, prev_delta, prev_p) = (next.pdf, next.is_delta, next.ray.origin);
        ray = next.ray;
        depth += 1 + next.extra_depth;
    }
    guidance.end_path();
    // Mitsuba's `valid_ray` (`shading::mask`): only paths through masks can end invalid.
    if valid { l } else { Vec3::ZERO }
}
