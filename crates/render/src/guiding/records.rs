//! One thread's (or tile's) flux records for an iteration of guiding.
//!
//! Determinism invariant: a record adds an exact fixed-point amount
//! ([`FluxSum`]) to a counter and a count of one; merging adds counters exactly. The merged
//! records, and so the trained tree, are the same bits for any split of the iteration's path
//! vertices into threads or tiles and any merge order, hence for any thread count.

use super::error::GuidingError;
use radiant_sampling::guiding::FluxSum;

/// Flux and sample counts gathered against one generation of an [`SdTree`](super::SdTree).
///
/// `sums` has one entry per node of every spatial leaf's building quadtree (leaf `i`'s block
/// starting at that leaf's offset); `samples` one count per spatial leaf.
#[derive(Clone, Debug, PartialEq)]
pub struct GuideRecords {
    pub(super) generation: u64,
    pub(super) sums: Vec<FluxSum>,
    pub(super) samples: Vec<u64>,
    pub(super) rejected: u64,
}

impl GuideRecords {
    pub(super) fn new(generation: u64, nodes: usize, leaves: usize) -> Self {
        Self {
            generation,
            sums: vec![FluxSum::ZERO; nodes],
            samples: vec![0; leaves],
            rejected: 0,
        }
    }

    /// Records whose flux or direction was negative or not finite (dropped, not counted).
    pub fn rejected(&self) -> u64 {
        self.rejected
    }

    /// The number of records accepted.
    pub fn accepted(&self) -> u64 {
        self.samples.iter().sum()
    }

    /// Add `other`'s records to these (exact; any order gives the same result).
    pub fn merge(&mut self, other: &GuideRecords) -> Result<(), GuidingError> {
        if other.generation != self.generation
            || other.sums.len() != self.sums.len()
            || other.samples.len() != self.samples.len()
        {
            return Err(GuidingError::StaleRecords {
                records: other.generation,
                tree: self.generation,
            });
        }
        for (s, &o) in self.sums.iter_mut().zip(&other.sums) {
            *s += o;
        }
        for (c, &o) in self.samples.iter_mut().zip(&other.samples) {
            *c = c.saturating_add(o);
        }
        self.rejected = self.rejected.saturating_add(other.rejected);
        Ok(())
    }
}
