//! One worker's wave: the path columns, the per-bounce scratch columns and queues, and the
//! bounce loop that runs the stages until the tile's budget is spent.

use super::budget::Budget;
use super::camera::refill;
use super::emission::{add_background, add_emission};
use super::paths::PathColumns;
use super::shade::{VertexColumns, shade_row};
use super::shadow::ShadowQueue;
use super::trace::trace_closest;
use crate::shading::surface::{surface_hit, surface_hit_on};
use crate::shading::triangle_facts::TriangleTable;
use crate::strategy::Strategy;
use glam::Vec3;
use radiant_geometry::Hit;
use radiant_scene::Scene;
use std::ops::Range;

/// Paths in flight per wave. Small, so that a wave's columns (about 200 bytes a path with its
/// hit, vertex and shadow rows) stay in the core's 32 KB L1 data cache from stage to stage:
/// against 256 paths, 64 take the same instructions and a third of the L1 misses on the Cornell
/// box (callgrind, `docs/benchmarks.md`).
pub const WAVE_SIZE: usize = 64;

/// Meshes up to this many triangles have their triangle facts memoised per run (under 3 MB
/// a worker); larger ones build every surface from the scene.
pub const MAX_TABLE_TRIANGLES: usize = 1 << 16;

/// A wave and its scratch space, reused from tile to tile (nothing is allocated per path).
#[derive(Debug, Default)]
pub struct Wave {
    paths: PathColumns,
    hits: Vec<Option<Hit>>,
    alive: Vec<bool>,
    vertex: VertexColumns,
    shadow: ShadowQueue,
    /// The scene's triangle facts, memoised in this run when `use_table`.
    triangles: TriangleTable,
    /// Whether surfaces are built from `triangles` rather than from the scene.
    use_table: bool,
    /// Per-slot radiance of the tile's budget.
    results: Vec<Vec3>,
}

impl Wave {
    /// Runs the samples in slots `slots` of `budget` and returns their radiance, slot
    /// `slots.start` first.
    pub fn run(
        &mut self,
        scene: &Scene,
        strategy: &Strategy,
        seed: u64,
        budget: &Budget,
        slots: Range<u32>,
    ) -> &[Vec3] {
        self.results.clear();
        self.results.resize(slots.len(), Vec3::ZERO);
        self.paths.clear();
        self.use_table = scene.mesh.triangle_count() <= MAX_TABLE_TRIANGLES;
        if self.use_table {
            self.triangles.begin(scene);
        }
        let first = slots.start;
        let mut pending = slots;
        loop {
            refill(
                scene,
                strategy,
                seed,
                budget,
                &mut pending,
                WAVE_SIZE,
                &mut self.paths,
            );
            if self.paths.is_empty() {
                break;
            }
            trace_closest(scene, &self.paths, &mut self.hits);
            self.shade(scene, strategy);
            self.shadow.resolve(scene, &mut self.vertex.direct);
            for &row in &self.vertex.shaded {
                let i = row as usize;
                self.paths.radiance[i] += self.vertex.beta[i] * self.vertex.direct[i];
            }
            let results = &mut self.results;
            self.paths
                .compact(&self.alive, |slot, l| results[(slot - first) as usize] = l);
        }
        &self.results
    }

    /// Stages 2 and 3 fused, row by row: each hit's surface is built once (from the stored
    /// triangle facts when the run has them), adds its emission
    /// and is shaded while it is in registers (no per-bounce surface column is written and read
    /// back). Sets `alive` for the paths that go on.
    fn shade(&mut self, scene: &Scene, strategy: &Strategy) {
        let policy = strategy.roulette();
        let n = self.paths.len();
        self.alive.clear();
        self.alive.resize(n, false);
        self.vertex.reset(n);
        self.shadow.clear();
        for i in 0..n {
            let Some(hit) = self.hits[i] else {
                add_background(scene, &mut self.paths, i);
                continue;
            };
            let d = self.paths.direction[i];
            let s = if self.use_table {
                let facts = self.triangles.get(scene, hit.triangle as usize);
                surface_hit_on(scene, d, &hit, facts)
            } else {
                surface_hit(scene, d, &hit)
            };
            if add_emission(scene, strategy, &mut self.paths, i, &s) {
                self.alive[i] = shade_row(
                    scene,
                    strategy,
                    policy,
                    i,
                    &s,
                    &mut self.paths,
                    &mut self.vertex,
                    &mut self.shadow,
                );
            }
        }
    }
}
