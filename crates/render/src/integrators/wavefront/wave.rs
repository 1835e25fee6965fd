//! One worker's wave: the path columns, the per-bounce scratch columns and queues, and the
//! bounce loop that runs the five stages until the tile's budget is spent.

use super::budget::Budget;
use super::camera::refill;
use super::emission::gather_emission;
use super::order::Bounds;
use super::paths::PathColumns;
use super::shade::{VertexColumns, shade_bucket};
use super::shadow::ShadowQueue;
use super::sort::KindBuckets;
use super::trace::{TraceScratch, trace_closest};
use crate::shading::surface::SurfaceHit;
use crate::strategy::Strategy;
use glam::Vec3;
use radiant_geometry::HitBatch;
use radiant_scene::{MaterialKind, Scene};
use std::ops::Range;

/// Paths in flight per wave. Large enough that the stages run long loops over columns, small
/// enough that a wave's columns stay in the core's L2 cache.
pub const WAVE_SIZE: usize = 2048;

/// A wave and its scratch space, reused from tile to tile (nothing is allocated per path).
#[derive(Debug, Default)]
pub struct Wave {
    paths: PathColumns,
    hits: HitBatch,
    surface: Vec<SurfaceHit>,
    alive: Vec<bool>,
    buckets: KindBuckets,
    trace: TraceScratch,
    vertex: VertexColumns,
    shadow: ShadowQueue,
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
        let policy = strategy.roulette();
        let first = slots.start;
        let mut pending = slots;
        let bounds = Bounds::of(&scene.mesh.positions);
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
            trace_closest(scene, &bounds, &self.paths, &mut self.hits, &mut self.trace);
            gather_emission(
                scene,
                strategy,
                &mut self.paths,
                &self.hits,
                &mut self.surface,
                &mut self.alive,
            );
            self.buckets.sort(&self.alive, &self.surface);
            self.vertex.resize(self.paths.len());
            self.shadow.clear();
            for kind in MaterialKind::ALL {
                shade_bucket(
                    scene,
                    strategy,
                    policy,
                    self.buckets.of(kind),
                    &self.surface,
                    &mut self.paths,
                    &mut self.alive,
                    &mut self.vertex,
                    &mut self.shadow,
                );
            }
            self.shadow
                .resolve(scene, &bounds, &mut self.trace, &mut self.vertex.direct);
            for &row in &self.buckets.rows {
                let i = row as usize;
                self.paths.radiance[i] += self.vertex.beta[i] * self.vertex.direct[i];
            }
            let results = &mut self.results;
            self.paths
                .compact(&self.alive, |slot, l| results[(slot - first) as usize] = l);
        }
        &self.results
    }
}
