//! Tiles: up to [`TILE`] rays traced by one kernel call. The box-test constants of all of a
//! tile's rays are computed first, as column kernels ([`BoxColumns`]), so each ray's walk
//! starts from loads only; the walk itself is the single-ray walk, so every ray's answer is
//! exactly [`closest_hit`](super::closest_hit)'s or [`any_hit`](super::any_hit)'s.

use super::NodeTest;
use super::boxray::BoxColumns;
use super::leaf::TriColumns;
use super::ray_columns::{RayColumns, TILE};
use super::walk::{any_walk, closest_walk};
use crate::Hit;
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
