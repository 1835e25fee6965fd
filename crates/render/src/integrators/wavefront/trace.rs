//! Stage 1: the closest hit of every path's ray, as one stream in row order.
//!
//! Rows are in slot order (compaction keeps it), so consecutive rays belong to the samples of
//! one pixel and its neighbours: camera rays, and the first bounces, are as coherent as a sort
//! would make them, without the sort's keys and passes (which cost more than they saved on the
//! bench scenes: `docs/benchmarks.md`, "render").

use super::paths::PathColumns;
use radiant_geometry::{Hit, Ray};
use radiant_scene::Scene;

/// Fills `hits` with the closest hit of each path's ray `[0, ∞)`, row for row.
pub fn trace_closest(scene: &Scene, paths: &PathColumns, hits: &mut Vec<Option<Hit>>) {
    let n = paths.len();
    crate::control::count_rays(n as u64);
    hits.clear();
    hits.extend(
        paths.origin[..n]
            .iter()
            .zip(&paths.direction[..n])
            .map(|(&o, &d)| scene.bvh.intersect(&Ray::new(o, d))),
    );
}
