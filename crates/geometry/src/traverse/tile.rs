//! Tiles: up to [`TILE`] rays traced by one kernel call. The box-test constants of all of a
//! tile's rays are computed first, as column kernels ([`BoxColumns`]), so each ray's walk
//! starts from loads only; the walk itself is the single-ray walk, so every ray's answer is
//! exactly [`closest_hit`](super::closest_hit)'s or [`any_hit`](super::any_hit)'s.

use super::NodeTest;
use super::boxray::BoxColumns;
use super::leaf::TriColumns;
use super::walk::{any_walk, closest_walk};
use crate::Hit;
#[cfg(test)]
use crate::Ray;
use crate::node::Node8;
use crate::soa::TriangleSoA;

/// Up to [`TILE`] rays, in the tree's normalised coordinates, and the buffer of their box-test
/// constants (reused from tile to tile). Slots at or past `len` hold unspecified (but
/// initialised) values and are never traced.
pub(crate) struct RayTile {
    pub rays: RayColumns,
    pub len: usize,
    cols: BoxColumns,
    tri: TriColumns,
}

impl RayTile {
    /// An empty tile.
    pub fn new() -> Self {
        Self {
            rays: RayColumns::new(),
            len: 0,
            cols: BoxColumns::new(),
            tri: TriColumns::new(),
        }
    }

    /// Computes the box-test and watertight constants of every slot (the column kernels).
    #[inline(always)]
    pub fn fill_columns(&mut self) {
        self.cols.fill(&self.rays, self.len);
        self.tri.fill(&self.rays, self.len);
    }
}

/// Rays per tile. A tile's rays are copied out of the batch's columns first, and its closest
/// hits are written to the hit columns only after the whole tile is traced: the eight ray and
/// four hit columns are separate allocations, usually at the same offset within a page (so in
/// the same L1 cache sets); read and written one ray at a time between traversals, their cache
/// lines were evicted by the traversal's node and triangle lines over and over (callgrind:
/// about 5 of the 18 L1 misses per primary ray of the 1M-triangle terrain). One occlusion mask
/// word per tile.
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

/// The closest hit of each ray of `tile` into `out[..tile.len]`: [`super::closest_hit`] ray by
/// ray, with the box-test constants from [`BoxColumns`] (the same bits as `BoxRay::new`).
#[inline(always)]
pub(crate) fn closest_tile<N: NodeTest>(
    test: N,
    nodes: &[Node8],
    tris: &TriangleSoA,
    tile: &mut RayTile,
    out: &mut [Option<Hit>; TILE],
) {
    test.fill_columns(tile);
    let (cols, tri, rays) = (&tile.cols, &tile.tri, &tile.rays);
    let len = tile.len.min(TILE);
    for (j, out) in out[..len].iter_mut().enumerate() {
        *out = if cols.valid(j) && !nodes.is_empty() {
            let (bray, tmax) = (cols.get(j), rays.tmax[j]);
            let query = || tri.query(j, tris, rays.tmin[j]);
            if bray.tmin >= 0.0 {
                closest_walk::<N, true>(test, nodes, tris.blocks(), tmax, &bray, query)
            } else {
                closest_walk::<N, false>(test, nodes, tris.blocks(), tmax, &bray, query)
            }
        } else {
            None
        };
    }
}

/// Occlusion of each ray of `tile`: bit `j` is set when ray `j` hits anything
/// ([`super::any_hit`] ray by ray, the box-test constants from [`BoxColumns`]).
#[inline(always)]
pub(crate) fn any_tile<N: NodeTest>(
    test: N,
    nodes: &[Node8],
    tris: &TriangleSoA,
    tile: &mut RayTile,
) -> u64 {
    test.fill_columns(tile);
    let (cols, tri, rays) = (&tile.cols, &tile.tri, &tile.rays);
    let mut bits = 0u64;
    for j in 0..tile.len.min(TILE) {
        let hit = cols.valid(j) && !nodes.is_empty() && {
            let (bray, tmax) = (cols.get(j), rays.tmax[j]);
            let query = || tri.query(j, tris, rays.tmin[j]);
            if bray.tmin >= 0.0 {
                any_walk::<N, true>(test, nodes, tris.blocks(), tmax, &bray, query)
            } else {
                any_walk::<N, false>(test, nodes, tris.blocks(), tmax, &bray, query)
            }
        };
        bits |= (hit as u64) << j;
    }
    bits
}
