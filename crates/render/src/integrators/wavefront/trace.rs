//! Stage 1: the closest hit of every path's ray, as one stream.

use super::paths::PathColumns;
use radiant_geometry::{HitBatch, Ray};
use radiant_scene::Scene;

/// Fills `hits` with the closest hit of each path's ray `[0, ∞)` (row for row).
pub fn trace_closest(scene: &Scene, paths: &PathColumns, hits: &mut HitBatch) {
    clear_hits(hits);
    for (&o, &d) in paths.origin.iter().zip(&paths.direction) {
        let hit = scene.bvh.intersect(&Ray::new(o, d));
        match hit {
            Some(h) => {
                hits.t.push(h.t);
                hits.triangle.push(h.triangle);
                hits.u.push(h.u);
                hits.v.push(h.v);
            }
            None => {
                hits.t.push(f32::INFINITY);
                hits.triangle.push(HitBatch::MISS);
                hits.u.push(0.0);
                hits.v.push(0.0);
            }
        }
    }
}

fn clear_hits(hits: &mut HitBatch) {
    hits.t.clear();
    hits.triangle.clear();
    hits.u.clear();
    hits.v.clear();
}
