//! The spatio-directional tree of Müller, Gross and Novák 2017 (§3.2–3.3): a binary tree over
//! the scene's bounding cube, each split halving a cell along x, y, z in turn by depth, whose
//! leaves each hold two directional quadtrees: the *sampling* one, trained on the previous
//! iteration's records and read by every render thread, and the *building* one, the structure
//! into which the current iteration records flux.
//!
//! After iteration k ([`SdTree::finish_iteration`]): each leaf's building quadtree is trained
//! from the merged records and becomes its sampling quadtree; a leaf that received more than
//! c·√(2ᵏ) records is split, both halves inheriting its sampling quadtree and half its count,
//! and so on while the count exceeds the threshold; then each leaf's next building quadtree
//! is its sampling quadtree refined by ρ ([`Quadtree::refined`]).
//!
//! Sharing and determinism: during an iteration the tree is read-only (`&self`: lookup,
//! sampling and recording are all `&self`), so one tree is shared by every render thread;
//! each thread or tile records into its own [`GuideRecords`]. Records are exact fixed-point
//! sums, so merging them in any grouping and order gives the same bits, and the training step
//! is a sequential function of the merged records: the trained tree is identical for any thread
//! count (tested by `tests::training_is_identical_for_any_thread_count`).

use super::config::GuidingConfig;
use super::error::GuidingError;
use super::records::GuideRecords;
use glam::{Vec2, Vec3};
use radiant_sampling::guiding::{GuideSample, Quadtree, RefineParams};

/// Spatial depth limit: 20 halvings per axis, far below f32's resolution of the bounds and
/// reached only by counts above c·√(2ᵏ)·2⁶⁰.
const MAX_SPATIAL_DEPTH: u32 = 60;

/// A spatial leaf: its cell and its two quadtrees.
#[derive(Clone, Debug, PartialEq)]
struct SpatialLeaf {
    min: Vec3,
    max: Vec3,
    /// Trained on the previous iteration; what [`SdTree::sample`] and [`SdTree::pdf`] use.
    sampling: Quadtree,
    /// The structure this iteration's records go into (flux zero).
    building: Quadtree,
    /// Start of this leaf's block of `building.node_count()` sums in [`GuideRecords`].
    offset: usize,
}

/// The SD-tree.
///
/// Spatial nodes are flat arrays: node 0 is the root; `first_child[n]` is 0 for a leaf, else
/// the index of n's lower child (the half below the midpoint along axis depth mod 3), the upper
/// child following it; `leaf[n]` is the index into the leaves of a leaf node.
#[derive(Clone, Debug, PartialEq)]
pub struct SdTree {
    config: GuidingConfig,
    /// Lower corner of the root cube.
    min: Vec3,
    /// Upper corner of the root cube (min + the bounds' largest extent on every axis).
    max: Vec3,
    first_child: Vec<u32>,
    leaf: Vec<u32>,
    leaves: Vec<SpatialLeaf>,
    /// Iterations trained so far: the next [`SdTree::finish_iteration`] ends iteration k.
    iteration: u32,
    /// Incremented by every training step; records carry the generation they were made for.
    generation: u64,
}

/// What one training step did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct IterationReport {
    /// The iteration k that was ended (0-based).
    pub iteration: u32,
    /// Records accepted in it.
    pub records: u64,
    /// Records rejected (negative or non-finite flux or direction).
    pub rejected: u64,
    /// The spatial split threshold c·√(2ᵏ) that was applied, rounded down.
    pub split_threshold: u64,
    /// Spatial leaves after the step.
    pub leaves: usize,
    /// All nodes after the step (spatial plus sampling and building quadtrees).
    pub nodes: usize,
}

/// `x` clamped to [lo, hi], NaN to `lo`.
#[inline(always)]
fn clamp_nan_low(x: f32, lo: f32, hi: f32) -> f32 {
    if x > lo { x.min(hi) } else { lo }
}

/// The midpoint of [lo, hi] that splits a cell: the one formula of [`SdTree::leaf_at`] and the
/// cells of split leaves.
#[inline(always)]
fn midpoint(lo: f32, hi: f32) -> f32 {
    0.5 * (lo + hi)
}

fn quadtree_params(config: &GuidingConfig, max_nodes: usize) -> RefineParams {
    RefineParams {
        rho: config.rho,
        max_depth: config.max_quadtree_depth,
        max_nodes,
    }
}

impl SdTree {
    /// The untrained tree over the axis-aligned bounds [min, max], grown to a cube (its largest
    /// extent on every axis) so that halving along x, y, z in turn keeps cells near-cubic
    /// (as the authors' implementation does). One leaf, sampled uniformly, recording into the
    /// uniform refinement of an untrained quadtree.
    pub fn new(min: Vec3, max: Vec3, config: GuidingConfig) -> Result<Self, GuidingError> {
        let bad_bounds = || GuidingError::BadBounds {
            min: min.to_array(),
            max: max.to_array(),
        };
        if !(min.is_finite() && max.is_finite() && min.cmple(max).all()) {
            return Err(bad_bounds());
        }
        let side = (max - min).max_element();
        let cube_max = min + Vec3::splat(side);
        if !(side > 0.0) || !cube_max.is_finite() || !cube_max.cmpgt(min).all() {
            return Err(bad_bounds());
        }
        let good_config = config.rho > 0.0
            && config.rho <= 1.0
            && config.spatial_threshold > 0.0
            && config.spatial_threshold.is_finite()
            && config.max_quadtree_depth <= 22;
        if !good_config {
            return Err(GuidingError::BadConfig(config));
        }
        let sampling = Quadtree::uniform();
        let building = sampling
            .refined(quadtree_params(&config, config.max_nodes))
            .map_err(|_| GuidingError::BadConfig(config))?;
        if 1 + sampling.node_count() + building.node_count() > config.max_nodes {
            return Err(GuidingError::BadConfig(config));
        }
        Ok(Self {
            config,
            min,
            max: cube_max,
            first_child: vec![0],
            leaf: vec![0],
            leaves: vec![SpatialLeaf {
                min,
                max: cube_max,
                sampling,
                building,
                offset: 0,
            }],
            iteration: 0,
            generation: 0,
        })
    }

    /// The training parameters.
    pub fn config(&self) -> &GuidingConfig {
        &self.config
    }

    /// The root cube as (min, max).
    pub fn bounds(&self) -> (Vec3, Vec3) {
        (self.min, self.max)
    }

    /// Iterations trained so far.
    pub fn iteration(&self) -> u32 {
        self.iteration
    }

    /// Number of spatial leaves.
    pub fn leaf_count(&self) -> usize {
        self.leaves.len()
    }

    /// Number of spatial nodes (interior and leaves).
    pub fn spatial_node_count(&self) -> usize {
        self.first_child.len()
    }

    /// All nodes the memory cap counts: spatial nodes plus both quadtrees of every leaf.
    pub fn node_count(&self) -> usize {
        self.first_child.len()
            + self
                .leaves
                .iter()
                .map(|l| l.sampling.node_count() + l.building.node_count())
                .sum::<usize>()
    }

    /// The cell of leaf `leaf` as (min, max).
    pub fn leaf_bounds(&self, leaf: usize) -> (Vec3, Vec3) {
        (self.leaves[leaf].min, self.leaves[leaf].max)
    }

    /// The sampling quadtree of leaf `leaf`.
    pub fn leaf_sampling(&self, leaf: usize) -> &Quadtree {
        &self.leaves[leaf].sampling
    }

    /// The index of the leaf whose cell contains `p`, after clamping `p` to the root cube
    /// (a NaN coordinate clamps to the lower bound). A point on a split plane belongs to the
    /// upper cell.
    #[inline]
    pub fn leaf_at(&self, p: Vec3) -> usize {
        let mut lo = self.min.to_array();
        let mut hi = self.max.to_array();
        let p = [
            clamp_nan_low(p.x, lo[0], hi[0]),
            clamp_nan_low(p.y, lo[1], hi[1]),
            clamp_nan_low(p.z, lo[2], hi[2]),
        ];
        let (mut n, mut axis) = (0, 0);
        while self.first_child[n] != 0 {
            let mid = midpoint(lo[axis], hi[axis]);
            let upper = p[axis] >= mid;
            if upper {
                lo[axis] = mid;
            } else {
                hi[axis] = mid;
            }
            n = self.first_child[n] as usize + usize::from(upper);
            axis = (axis + 1) % 3;
        }
        self.leaf[n] as usize
    }

    /// The sampling quadtree guiding directions at `p`.
    #[inline]
    pub fn guide_at(&self, p: Vec3) -> &Quadtree {
        &self.leaves[self.leaf_at(p)].sampling
    }

    /// A world direction at `p` drawn from its leaf's sampling quadtree, with its pdf per
    /// steradian.
    #[inline]
    pub fn sample(&self, p: Vec3, u: Vec2) -> GuideSample {
        self.guide_at(p).sample(u)
    }

    /// The density per steradian of [`Self::sample`] at `p` for the world direction `wi`.
    #[inline]
    pub fn pdf(&self, p: Vec3, wi: Vec3) -> f32 {
        self.guide_at(p).pdf(wi)
    }

    /// The lengths of this generation's records: (building quadtree nodes over all leaves,
    /// leaves).
    fn record_lengths(&self) -> (usize, usize) {
        let nodes = self
            .leaves
            .last()
            .map_or(0, |l| l.offset + l.building.node_count());
        (nodes, self.leaves.len())
    }

    /// Empty records for the current iteration (one per thread or tile).
    pub fn new_records(&self) -> GuideRecords {
        let (nodes, leaves) = self.record_lengths();
        GuideRecords::new(self.generation, nodes, leaves)
    }

    fn check(&self, records: &GuideRecords) -> Result<(), GuidingError> {
        if records.generation != self.generation
            || (records.sums.len(), records.samples.len()) != self.record_lengths()
        {
            return Err(GuidingError::StaleRecords {
                records: records.generation,
                tree: self.generation,
            });
        }
        Ok(())
    }

    /// Record flux `flux` (an estimate of incident radiance over its sampling density, in any
    /// consistent unit) arriving at `p` from world direction `wi`. A negative or non-finite
    /// flux or direction is counted in [`GuideRecords::rejected`] and otherwise dropped; a
    /// zero flux still counts as a record for the spatial split.
    #[inline]
    pub fn record(
        &self,
        records: &mut GuideRecords,
        p: Vec3,
        wi: Vec3,
        flux: f32,
    ) -> Result<(), GuidingError> {
        if records.generation != self.generation {
            return Err(GuidingError::StaleRecords {
                records: records.generation,
                tree: self.generation,
            });
        }
        let index = self.leaf_at(p);
        let leaf = &self.leaves[index];
        let end = leaf.offset + leaf.building.node_count();
        if end > records.sums.len() || index >= records.samples.len() {
            return Err(GuidingError::StaleRecords {
                records: records.generation,
                tree: self.generation,
            });
        }
        if leaf
            .building
            .record(&mut records.sums[leaf.offset..end], wi, flux)
        {
            records.samples[index] += 1;
        } else {
            records.rejected += 1;
        }
        Ok(())
    }

    /// End iteration k: merge `records` (in any order: the merge is exact), train every leaf's
    /// sampling quadtree, split the spatial leaves whose record count exceeds
    /// c·√(2ᵏ), and refine the quadtrees the next iteration records into.
    ///
    /// Refused, leaving the tree unchanged, when any records are stale or when the trained tree
    /// would exceed [`GuidingConfig::max_nodes`].
    pub fn finish_iteration(
        &mut self,
        records: &[GuideRecords],
    ) -> Result<IterationReport, GuidingError> {
        let mut merged = self.new_records();
        for r in records {
            self.check(r)?;
            merged.merge(r)?;
        }
        let threshold =
            self.config.spatial_threshold * 2f64.powi(self.iteration.min(2000) as i32).sqrt();
        let mut next = Next {
            first_child: Vec::with_capacity(self.first_child.len()),
            leaf: Vec::with_capacity(self.first_child.len()),
            leaves: Vec::with_capacity(self.leaves.len()),
            threshold,
            nodes: 0,
            max_nodes: self.config.max_nodes,
        };
        // Depth-first over the current spatial tree, writing the next one in the same order.
        next.push_node();
        let mut stack = vec![(0usize, 0usize, self.min, self.max, 0u32)];
        while let Some((old, new, lo, hi, depth)) = stack.pop() {
            match self.first_child[old] {
                0 => {
                    let leaf = &self.leaves[self.leaf[old] as usize];
                    let block = &merged.sums[leaf.offset..leaf.offset + leaf.building.node_count()];
                    let sampling = leaf.building.trained(block)?;
                    let count = merged.samples[self.leaf[old] as usize] as f64;
                    next.grow(new, lo, hi, depth, sampling, count)?;
                }
                c => {
                    let axis = depth as usize % 3;
                    let mid = midpoint(lo[axis], hi[axis]);
                    let (mut lower_hi, mut upper_lo) = (hi, lo);
                    lower_hi[axis] = mid;
                    upper_lo[axis] = mid;
                    let first = next.push_children(new);
                    let c = c as usize;
                    stack.push((c + 1, first + 1, upper_lo, hi, depth + 1));
                    stack.push((c, first, lo, lower_hi, depth + 1));
                }
            }
        }
        // Every leaf's next building structure, within what the cap leaves.
        let mut offset = 0;
        for leaf in &mut next.leaves {
            let room = next.max_nodes.saturating_sub(next.nodes);
            let params = quadtree_params(&self.config, room);
            leaf.building = leaf
                .sampling
                .refined(params)
                .map_err(|_| GuidingError::NodeCap {
                    max_nodes: next.max_nodes,
                })?;
            next.nodes += leaf.building.node_count();
            leaf.offset = offset;
            offset += leaf.building.node_count();
        }
        let report = IterationReport {
            iteration: self.iteration,
            records: merged.accepted(),
            rejected: merged.rejected(),
            split_threshold: threshold as u64,
            leaves: next.leaves.len(),
            nodes: next.nodes,
        };
        self.first_child = next.first_child;
        self.leaf = next.leaf;
        self.leaves = next.leaves;
        self.iteration += 1;
        self.generation += 1;
        Ok(report)
    }
}

/// The spatial tree being written by [`SdTree::finish_iteration`], with its node budget.
struct Next {
    first_child: Vec<u32>,
    leaf: Vec<u32>,
    leaves: Vec<SpatialLeaf>,
    threshold: f64,
    /// Nodes so far: spatial plus quadtree nodes.
    nodes: usize,
    max_nodes: usize,
}

impl Next {
    fn charge(&mut self, nodes: usize) -> Result<(), GuidingError> {
        self.nodes += nodes;
        if self.nodes > self.max_nodes || self.first_child.len() >= u32::MAX as usize {
            return Err(GuidingError::NodeCap {
                max_nodes: self.max_nodes,
            });
        }
        Ok(())
    }

    fn push_node(&mut self) {
        self.first_child.push(0);
        self.leaf.push(u32::MAX);
        self.nodes += 1;
    }

    /// Make `node` interior with two fresh children; returns the first child's index.
    fn push_children(&mut self, node: usize) -> usize {
        let first = self.first_child.len();
        self.first_child[node] = first as u32;
        self.push_node();
        self.push_node();
        first
    }

    /// Make `node` (cell [lo, hi] at `depth`, with `count` records) a leaf holding
    /// `sampling`, or split it while the count exceeds the threshold, both halves inheriting
    /// the quadtree and half the count (Müller et al. 2017, §3.3).
    fn grow(
        &mut self,
        node: usize,
        lo: Vec3,
        hi: Vec3,
        depth: u32,
        sampling: Quadtree,
        count: f64,
    ) -> Result<(), GuidingError> {
        let mut stack = vec![(node, lo, hi, depth, count)];
        while let Some((node, lo, hi, depth, count)) = stack.pop() {
            self.charge(0)?;
            if count > self.threshold && depth < MAX_SPATIAL_DEPTH {
                let axis = depth as usize % 3;
                let mid = midpoint(lo[axis], hi[axis]);
                let (mut lower_hi, mut upper_lo) = (hi, lo);
                lower_hi[axis] = mid;
                upper_lo[axis] = mid;
                let first = self.push_children(node);
                stack.push((first + 1, upper_lo, hi, depth + 1, 0.5 * count));
                stack.push((first, lo, lower_hi, depth + 1, 0.5 * count));
            } else {
                self.charge(sampling.node_count())?;
                self.leaf[node] = self.leaves.len() as u32;
                self.leaves.push(SpatialLeaf {
                    min: lo,
                    max: hi,
                    sampling: sampling.clone(),
                    building: Quadtree::uniform(),
                    offset: 0,
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests;
