//! Training the SD-tree of a guided render (Müller, Gross and Novák 2017, §3.1 and §5.1):
//! iteration k renders 2ᵏ samples per pixel guided by the tree of iteration k − 1, recording
//! the incident radiance its paths find at every vertex ([`crate::guiding::path`]); the tree is
//! then trained on those records ([`SdTree::finish_iteration`]). Training iterations draw their
//! streams from a seed of their own ([`training_seed`]), so the tree is independent of the
//! image's samples.
//!
//! The image: only the samples rendered after training, guided by the final tree, form it —
//! the paper's simple scheme ("we only use the samples of the last iteration for the final
//! image"). Its alternative, inverse-variance weighting of the iterations' images, would need
//! per-iteration variance estimates and makes the weight a function of the samples (a small
//! bias); the films of the training iterations are not kept. With the default budget
//! ([`training_passes`] of the image's spp) training costs at most as many samples as the image,
//! so the image gets at least half the samples, as in the paper's doubling schedule where the
//! last iteration is about half the budget.
//!
//! Determinism: each thread records into its own [`PathRecorder`]; records are exact
//! fixed-point sums merged exactly, so the trained tree, and the image, are the same bits for
//! any thread count.

use crate::control::RenderControl;
use crate::film::tile_grid;
use crate::guiding::path::{Guided, PathRecorder};
use crate::guiding::{GuidingConfig, GuidingError, IterationReport, SdTree};
use crate::integrators::{camera_ray, path_loop};
use crate::settings::RenderSettings;
use crate::settings::TILE_SIZE;
use glam::Vec3;
use radiant_scene::Scene;
use rayon::prelude::*;

/// Bytes a tree node occupies: in the tree (a u32 child index and an f32 flux per quadtree
/// node) and in each thread's records (a 16-byte exact flux sum).
pub const TREE_BYTES_PER_NODE: usize = 8;
/// See [`TREE_BYTES_PER_NODE`].
pub const RECORD_BYTES_PER_NODE: usize = 16;
/// The most record sets a training iteration keeps per thread (the tiles are split into at
/// most this many runs per thread, each recording into its own set).
pub const RECORD_SETS_PER_THREAD: usize = 4;

/// The spp of the training iterations for a budget of `budget` spp: 1, 2, 4, … doubling
/// while their sum stays within the budget (none for a budget of 0).
pub fn training_passes(budget: u32) -> Vec<u32> {
    let mut passes = Vec::new();
    let (mut total, mut next) = (0u32, 1u32);
    while next <= budget - total {
        passes.push(next);
        total += next;
        next = match next.checked_mul(2) {
            Some(n) => n,
            None => break,
        };
    }
    passes
}

/// The seed of training iteration `iteration`'s streams under the render seed `seed`: never
/// `seed` itself, so no training stream is one of the image's.
pub fn training_seed(seed: u64, iteration: u32) -> u64 {
    seed ^ 0x9E37_79B9_7F4A_7C15u64.wrapping_mul(u64::from(iteration) + 1)
}

/// The SD-tree's bounds for `scene`: the box of its mesh vertices and spheres, grown by 0.1 %
/// of its extent, or a unit cube for an empty scene. (Points outside clamp to the nearest
/// cell, [`SdTree::leaf_at`].)
pub fn scene_bounds(scene: &Scene) -> (Vec3, Vec3) {
    let (mut min, mut max) = (Vec3::INFINITY, Vec3::NEG_INFINITY);
    for &p in scene.mesh.positions.iter().filter(|p| p.is_finite()) {
        (min, max) = (min.min(p), max.max(p));
    }
    for s in scene.bvh.spheres() {
        let r = Vec3::splat(s.radius);
        (min, max) = (min.min(s.center - r), max.max(s.center + r));
    }
    if !(min.is_finite() && max.is_finite() && min.cmple(max).all()) {
        return (Vec3::ZERO, Vec3::ONE);
    }
    let pad = (max - min).max_element().max(1e-3) * 1e-3;
    (min - Vec3::splat(pad), max + Vec3::splat(pad))
}

/// Why training stopped early.
#[derive(Clone, Debug, PartialEq)]
pub enum TrainingStop {
    /// The node cap refused an iteration's training: the tree of the iteration before it is
    /// kept and guides the image.
    NodeCap {
        /// The iteration refused.
        iteration: u32,
        /// The cap.
        max_nodes: usize,
    },
    /// The control was cancelled.
    Cancelled,
}

/// A trained tree and what training did.
#[derive(Clone, Debug)]
pub struct TrainedGuide {
    /// The tree that guides the image.
    pub tree: SdTree,
    /// One report per completed iteration.
    pub iterations: Vec<IterationReport>,
    /// Spp rendered in training.
    pub spp: u32,
    /// Why training ended before its budget, if it did.
    pub stopped: Option<TrainingStop>,
}

impl TrainedGuide {
    /// The untrained tree over `scene` (uniform guide everywhere).
    pub fn untrained(scene: &Scene, config: GuidingConfig) -> Result<Self, GuidingError> {
        let (min, max) = scene_bounds(scene);
        Ok(Self {
            tree: SdTree::new(min, max, config)?,
            iterations: Vec::new(),
            spp: 0,
            stopped: None,
        })
    }

    /// Statistics in the style of `radiant info`: one `key: value` line each.
    pub fn summary(&self, threads: usize) -> String {
        let nodes = self.tree.node_count();
        let mib = |bytes: usize| bytes as f64 / (1u64 << 20) as f64;
        let mut out = format!(
            "guiding: sd-tree, {} training iterations, {} spp\n\
             guiding tree: {} spatial nodes, {} leaves, {} nodes in all (cap {})\n\
             guiding memory: {:.2} MiB tree, {:.2} MiB per record set (at most {} sets \
             per thread, {} threads)",
            self.iterations.len(),
            self.spp,
            self.tree.spatial_node_count(),
            self.tree.leaf_count(),
            nodes,
            self.tree.config().max_nodes,
            mib(nodes * TREE_BYTES_PER_NODE),
            mib(nodes * RECORD_BYTES_PER_NODE),
            RECORD_SETS_PER_THREAD,
            threads,
        );
        if let Some(last) = self.iterations.last() {
            out += &format!(
                "\nguiding last iteration: {} records ({} rejected)",
                last.records, last.rejected
            );
        }
        match self.stopped {
            Some(TrainingStop::NodeCap {
                iteration,
                max_nodes,
            }) => {
                out += &format!(
                    "\nguiding: training stopped at iteration {iteration}: the tree would need \
                     more than its cap of {max_nodes} nodes ({:.2} MiB); the image is guided \
                     by the tree of the iteration before",
                    mib(max_nodes * TREE_BYTES_PER_NODE)
                );
            }
            Some(TrainingStop::Cancelled) => out += "\nguiding: training cancelled",
            None => {}
        }
        out
    }

    /// Run one training iteration of `spp` samples per pixel on `pool` and train the tree on
    /// it. Returns `Ok(false)`, the tree unchanged, if `control` was cancelled or the node cap
    /// refused the step (recorded in [`Self::stopped`]).
    pub fn iterate(
        &mut self,
        scene: &Scene,
        settings: &RenderSettings,
        spp: u32,
        pool: &rayon::ThreadPool,
        control: Option<&RenderControl>,
    ) -> Result<bool, GuidingError> {
        let iteration = self.tree.iteration();
        let Some(records) = record_iteration(scene, settings, &self.tree, spp, pool, control)
        else {
            self.stopped = Some(TrainingStop::Cancelled);
            return Ok(false);
        };
        let records = records.into_records()?;
        match self.tree.finish_iteration(std::slice::from_ref(&records)) {
            Ok(report) => {
                self.iterations.push(report);
                self.spp += spp;
                Ok(true)
            }
            Err(GuidingError::NodeCap { max_nodes }) => {
                self.stopped = Some(TrainingStop::NodeCap {
                    iteration,
                    max_nodes,
                });
                Ok(false)
            }
            Err(e) => Err(e),
        }
    }

    /// Train with the passes of [`training_passes`]`(budget)`, stopping early at the node cap
    /// or a cancel.
    pub fn train(
        &mut self,
        scene: &Scene,
        settings: &RenderSettings,
        budget: u32,
        pool: &rayon::ThreadPool,
        control: Option<&RenderControl>,
    ) -> Result<(), GuidingError> {
        for spp in training_passes(budget) {
            if !self.iterate(scene, settings, spp, pool, control)? {
                break;
            }
        }
        Ok(())
    }
}

/// The records of one training iteration: `spp` guided samples of every pixel, streams keyed by
/// [`training_seed`], tiles in parallel on `pool`, each rayon job recording into its own
/// [`PathRecorder`], merged exactly. `None` if `control` was cancelled before a tile.
fn record_iteration(
    scene: &Scene,
    settings: &RenderSettings,
    tree: &SdTree,
    spp: u32,
    pool: &rayon::ThreadPool,
    control: Option<&RenderControl>,
) -> Option<PathRecorder> {
    let [width, height] = scene.camera.resolution;
    let tiles = tile_grid(width, height, TILE_SIZE);
    let seed = training_seed(settings.seed, tree.iteration());
    let strategy = &settings.strategy;
    // At most RECORD_SETS_PER_THREAD record sets per thread: each is as large as the tree's
    // building quadtrees (RECORD_BYTES_PER_NODE a node).
    let min_len = tiles
        .len()
        .div_ceil(RECORD_SETS_PER_THREAD * pool.current_num_threads().max(1));
    pool.install(|| {
        tiles
            .par_iter()
            .with_min_len(min_len.max(1))
            .try_fold(
                || PathRecorder::new(tree),
                |mut recorder, bounds| {
                    if control.is_some_and(RenderControl::is_cancelled) {
                        return None;
                    }
                    path_loop::with_triangles(scene, |triangles| {
                        for y in bounds.y..bounds.y + bounds.height {
                            for x in bounds.x..bounds.x + bounds.width {
                                let pixel = y as u64 * width as u64 + x as u64;
                                for s in 0..spp {
                                    let mut sampler = strategy.path_sampler(pixel, s as u64, seed);
                                    let ray = camera_ray(scene, strategy, x, y, &mut sampler);
                                    let mut guided = Guided {
                                        tree,
                                        recorder: Some(&mut recorder),
                                    };
                                    path_loop::radiance_guided(
                                        scene,
                                        strategy,
                                        ray,
                                        &mut sampler,
                                        triangles,
                                        &mut guided,
                                    );
                                }
                            }
                        }
                    });
                    Some(recorder)
                },
            )
            .try_reduce(|| PathRecorder::new(tree), |a, b| Some(a.merge(b)))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn training_passes_double_within_the_budget() {
        assert_eq!(training_passes(0), Vec::<u32>::new());
        assert_eq!(training_passes(1), vec![1]);
        assert_eq!(training_passes(2), vec![1]);
        assert_eq!(training_passes(3), vec![1, 2]);
        assert_eq!(training_passes(62), vec![1, 2, 4, 8, 16]);
        assert_eq!(training_passes(63), vec![1, 2, 4, 8, 16, 32]);
        assert_eq!(training_passes(64), vec![1, 2, 4, 8, 16, 32]);
        let big = training_passes(u32::MAX);
        assert_eq!(big.len(), 32);
        assert_eq!(big.iter().map(|&s| s as u64).sum::<u64>(), u32::MAX as u64);
    }

    #[test]
    fn training_seeds_differ_from_the_image_seed() {
        for seed in [0, 1, u64::MAX] {
            for k in 0..40 {
                assert_ne!(training_seed(seed, k), seed);
                assert_ne!(training_seed(seed, k), training_seed(seed, k + 1));
            }
        }
    }
}
