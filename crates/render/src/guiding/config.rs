//! The parameters of SD-tree training.

use radiant_sampling::guiding::{DEFAULT_MAX_DEPTH, DEFAULT_RHO};

/// How an [`SdTree`](super::SdTree) is trained and how large it may grow.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GuidingConfig {
    /// Directional threshold ρ: a quadtree node is subdivided while it holds more than this
    /// fraction of its leaf's flux (Müller et al. 2017, §3.4: ρ = 0.01).
    pub rho: f32,
    /// Spatial constant c: after iteration k (0-based, rendered with 2ᵏ passes' worth of
    /// samples) a spatial leaf is split while it received more than c·√(2ᵏ) records (§3.3:
    /// c = 12000).
    pub spatial_threshold: f64,
    /// Depth limit of the quadtrees (§3.4: 20).
    pub max_quadtree_depth: u32,
    /// Cap on the nodes of the whole tree: spatial nodes plus every leaf's sampling and
    /// building quadtree nodes. Training that would exceed it is refused
    /// ([`GuidingError::NodeCap`](super::GuidingError::NodeCap)). A node costs 8 bytes in the
    /// tree and 16 bytes in each [`GuideRecords`](super::GuideRecords).
    pub max_nodes: usize,
}

impl Default for GuidingConfig {
    fn default() -> Self {
        Self {
            rho: DEFAULT_RHO,
            spatial_threshold: 12_000.0,
            max_quadtree_depth: DEFAULT_MAX_DEPTH,
            max_nodes: 1 << 22,
        }
    }
}
