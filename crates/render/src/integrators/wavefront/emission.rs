//! Stage 2: misses and emitter hits add their MIS-weighted emission.

use super::paths::PathColumns;
use crate::shading::light_sampling::{emission_weight, escaped_radiance, something_escapes};
use crate::shading::surface::{SurfaceHit, emitted};
use crate::strategy::Strategy;
use glam::Vec3;
use radiant_scene::Scene;

/// A miss of path `i`: adds β times what it finds leaving the scene (the background and the
/// MIS-weighted environment map, [`escaped_radiance`], the loop's function); the path then
/// ends.
#[inline]
pub fn add_background(scene: &Scene, strategy: &Strategy, paths: &mut PathColumns, i: usize) {
    // Most scenes have neither: they read none of the path's columns.
    if !something_escapes(scene) {
        return;
    }
    let (depth, prev_pdf, prev_delta) = (paths.depth[i], paths.prev_pdf[i], paths.prev_delta[i]);
    let w = paths.rays.get(i).direction;
    if let Some(le) = escaped_radiance(scene, strategy, depth, w, prev_pdf, prev_delta) {
        paths.radiance[i] += paths.beta[i] * le;
    }
}

/// A hit of path `i` at `s`: adds β·Le·w of an emitting surface (w the MIS weight of the
/// direction-sampling technique, with the light pdf including its pick probability:
/// [`emission_weight`]). Returns whether the path goes on to be shaded: not at the maximum
/// depth, nor on the back of a one-sided material (unless it is masked: the path may pass
/// through, [`crate::shading::mask`]).
///
/// This is the first half of one iteration of the loop integrator's bounce loop, with the same
/// operations in the same order.
#[inline]
pub fn add_emission(
    scene: &Scene,
    strategy: &Strategy,
    paths: &mut PathColumns,
    i: usize,
    s: &SurfaceHit,
) -> bool {
    if let Some(light) = s.light {
        let le = emitted(scene, s);
        if le != Vec3::ZERO {
            let w = emission_weight(
                scene,
                strategy,
                light,
                paths.prev_pdf[i],
                paths.prev_delta[i],
                paths.prev_p[i],
                s,
            );
            paths.radiance[i] += paths.beta[i] * le * w;
        }
    }
    paths.depth[i] < strategy.max_depth && (s.reflects || s.opacity < 1.0)
}
