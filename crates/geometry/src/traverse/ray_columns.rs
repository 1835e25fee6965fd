//! A tile's rays as columns, and the tile's size: the data the tile's column kernels
//! ([`super::boxray::BoxColumns`], [`super::leaf::TriColumns`]) read and [`super::tile`] traces,
//! below all three.

#[cfg(test)]
use crate::Ray;

/// Rays per tile. A tile's rays are copied out of the batch's columns first, and its closest
/// hits are written to the hit columns only after the whole tile is traced: the eight ray and
/// four hit columns are separate allocations, usually at the same offset within a page (so in
/// the same L1 cache sets); read and written one ray at a time between traversals, their cache
/// lines were evicted by the traversal's node and triangle lines over and over. One occlusion
/// mask word per tile.
pub(crate) const TILE: usize = 64;

/// The slots the column kernels fill for a tile of `len` rays: `len` rounded up to whole
/// 8-lane vectors, at most [`TILE`]. The slots past it keep what an earlier tile left there;
/// no walk reads them (only slots below `len` are traced).
#[inline(always)]
pub(crate) fn filled_slots(len: usize) -> usize {
    len.next_multiple_of(8).min(TILE)
}

/// [`TILE`] rays as columns.
pub(crate) struct RayColumns {
    pub origin: [[f32; TILE]; 3],
    pub direction: [[f32; TILE]; 3],
    pub tmin: [f32; TILE],
    pub tmax: [f32; TILE],
}

impl RayColumns {
    /// All slots zero.
    pub fn new() -> Self {
        Self {
            origin: [[0.0; TILE]; 3],
            direction: [[0.0; TILE]; 3],
            tmin: [0.0; TILE],
            tmax: [0.0; TILE],
        }
    }

    /// Writes `ray` into slot `j` (tests; the batches fill the columns directly).
    #[cfg(test)]
    pub fn set(&mut self, j: usize, ray: &Ray) {
        for k in 0..3 {
            self.origin[k][j] = ray.origin[k];
            self.direction[k][j] = ray.direction[k];
        }
        self.tmin[j] = ray.tmin;
        self.tmax[j] = ray.tmax;
    }
}
