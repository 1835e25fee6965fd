//! Stage 1: the closest hit of every path's ray, as one stream through the geometry crate's
//! batch API ([`radiant_geometry::Bvh::intersect_batch`]) over the wave's SoA ray columns.
//!
//! Rows are in slot order for camera rays, and shading keeps its own order when it appends the
//! paths that go on (row order on a one-kind scene, kind by kind otherwise), so consecutive rays
//! mostly belong to the samples of one pixel and its neighbours: camera rays, and the first
//! bounces, are as coherent as a sort would make them, without the sort's keys and passes (which cost more than they saved on the
//! bench scenes: `docs/benchmarks-history.md`, "render").

use super::paths::PathColumns;
use crate::shading::contact::resolve_hit;
use radiant_geometry::HitBatch;
use radiant_scene::Scene;

/// Fills `hits` with the closest hit of each path's ray, row for row.
pub fn trace_closest(scene: &Scene, paths: &PathColumns, hits: &mut HitBatch) {
    crate::control::count_rays(paths.len() as u64);
    scene.intersect_batch(&paths.rays, hits);
    if scene.contacts().is_empty() {
        return;
    }
    // Coplanar contacts: the loop's `resolve_hit` on each hit, row by row.
    for i in 0..hits.len() {
        if let Some(hit) = hits.get(i) {
            let h = resolve_hit(scene, &paths.rays.get(i), hit);
            (hits.t[i], hits.triangle[i], hits.u[i], hits.v[i]) = (h.t, h.triangle, h.u, h.v);
        }
    }
}
