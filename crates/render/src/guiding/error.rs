//! Why an SD-tree refuses its input.

use super::config::GuidingConfig;
use radiant_sampling::guiding::QuadtreeError;

/// An SD-tree error: bad construction input, records that do not belong to the tree, or a
/// training step the memory cap forbids.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GuidingError {
    /// The scene bounds are not finite, inverted, or a single point.
    #[error("guiding needs finite scene bounds of positive extent, got min {min:?}, max {max:?}")]
    BadBounds {
        /// The lower corner given.
        min: [f32; 3],
        /// The upper corner given.
        max: [f32; 3],
    },
    /// A parameter is out of range.
    #[error(
        "bad guiding configuration {0:?}: needs 0 < rho <= 1, a finite spatial threshold > 0, \
         a quadtree depth <= 22 and room for the initial tree"
    )]
    BadConfig(GuidingConfig),
    /// The records were made for another tree, or for this tree before its last training step.
    #[error("guide records of generation {records} do not match the tree's generation {tree}")]
    StaleRecords {
        /// The generation the records were made for.
        records: u64,
        /// The tree's current generation.
        tree: u64,
    },
    /// Training would need more nodes than [`GuidingConfig::max_nodes`]; the tree is left as
    /// it was (still valid for sampling and recording, but no longer refined).
    #[error("training the guiding tree needs more than its cap of {max_nodes} nodes")]
    NodeCap {
        /// The cap.
        max_nodes: usize,
    },
    /// A quadtree operation failed (a bug in the tree's bookkeeping).
    #[error("guiding quadtree: {0}")]
    Quadtree(#[from] QuadtreeError),
}
