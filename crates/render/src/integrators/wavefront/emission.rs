//! Stage 2: misses and emitter hits add their MIS-weighted emission; paths that go on are
//! handed to shading with their surface hit.

use super::paths::PathColumns;
use crate::shading::light_sampling::emission_weight;
use crate::shading::surface::{SurfaceHit, emitted, surface_hit};
use crate::strategy::Strategy;
use glam::Vec3;
use radiant_geometry::HitBatch;
use radiant_scene::Scene;

/// For every path: a miss adds β·background and ends; a hit adds β·Le·w of an emitting surface
/// (w the MIS weight of the direction-sampling technique, with the light pdf including its pick
/// probability: [`emission_weight`]) and ends at the maximum depth or on the back of a
/// one-sided material. The others keep `alive` set and get their surface hit in `surface`.
///
/// Row for row this is the first half of one iteration of the loop integrator's bounce loop,
/// with the same operations in the same order.
pub fn gather_emission(
    scene: &Scene,
    strategy: &Strategy,
    paths: &mut PathColumns,
    hits: &HitBatch,
    surface: &mut Vec<SurfaceHit>,
    alive: &mut Vec<bool>,
) {
    alive.clear();
    surface.clear();
    for i in 0..paths.len() {
        let Some(hit) = hits.get(i) else {
            if let Some(background) = scene.background {
                paths.radiance[i] += paths.beta[i] * background;
            }
            alive.push(false);
            surface.push(placeholder());
            continue;
        };
        let s = surface_hit(scene, paths.direction[i], &hit);
        if let Some(light) = s.light {
            let le = emitted(scene, &s);
            if le != Vec3::ZERO {
                let cos_light = s.ng.dot(s.wo);
                let distance = (s.p - paths.prev_p[i]).length();
                let w = emission_weight(
                    scene,
                    strategy,
                    light,
                    paths.prev_pdf[i],
                    paths.prev_delta[i],
                    distance,
                    cos_light,
                );
                paths.radiance[i] += paths.beta[i] * le * w;
            }
        }
        alive.push(paths.depth[i] < strategy.max_depth && s.reflects);
        surface.push(s);
    }
}

/// The surface row of a path that missed (never read).
fn placeholder() -> SurfaceHit {
    use radiant_sampling::frame::Frame;
    use radiant_scene::{MaterialKind, MaterialRef};
    SurfaceHit {
        p: Vec3::ZERO,
        p_error: Vec3::ZERO,
        ng: Vec3::Z,
        frame: Frame::from_normal(Vec3::Z),
        wo_local: Vec3::Z,
        wo: Vec3::Z,
        material: MaterialRef {
            kind: MaterialKind::Diffuse,
            index: 0,
        }
        .into(),
        reflects: false,
        light: None,
        front: true,
        triangle: 0,
    }
}
