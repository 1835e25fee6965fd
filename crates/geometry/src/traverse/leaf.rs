//! Triangle groups: the triangles of a node's hit leaves, tested one slot at a time (the
//! portable path, also the AVX2 kernel's fallback for single lanes).

use crate::soa::{BLOCK, Block, TriangleSoA, permuted_rows};
use crate::triangle::{TriangleHit, WatertightRay, intersect_permuted};
use crate::{Hit, HitBatch, Ray};

/// What a triangle test needs of a ray: the watertight constants, the rows of each block that
/// hold the ray's permuted coordinates, and the blocks.
///
/// Invariant: every entry of `rows` is below 9 (a row of `Block::coords`).
pub(crate) struct TriQuery<'a> {
    pub blocks: &'a [Block],
    pub rows: [usize; 9],
    pub wray: WatertightRay,
    pub tmin: f32,
}

impl<'a> TriQuery<'a> {
    /// For a valid ray.
    #[inline(always)]
    pub fn new(tris: &'a TriangleSoA, ray: &Ray) -> Self {
        let wray = WatertightRay::new(ray.origin, ray.direction);
        Self {
            blocks: tris.blocks(),
            rows: permuted_rows(wray.axes),
            wray,
            tmin: ray.tmin,
        }
    }

    /// The watertight test of slot `slot` against `[tmin, tmax]`, and the slot's caller id.
    #[inline(always)]
    pub fn test(&self, slot: usize, tmax: f32) -> (Option<TriangleHit>, u32) {
        let b = &self.blocks[slot / BLOCK];
        let lane = slot % BLOCK;
        let c = |k: usize| b.coords[self.rows[k]][lane];
        let hit = intersect_permuted(
            &self.wray,
            [c(0), c(1), c(2)],
            [c(3), c(4), c(5)],
            [c(6), c(7), c(8)],
            self.tmin,
            tmax,
        );
        (hit, b.ids[lane])
    }
}

/// The best hit so far. Invariant: `t` is the current `tmax` (the ray's until a hit is found);
/// `id == HitBatch::MISS` until then.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Best {
    pub t: f32,
    pub id: u32,
    pub u: f32,
    pub v: f32,
}

impl Best {
    /// Nothing found yet.
    #[inline(always)]
    pub fn new(tmax: f32) -> Self {
        Self {
            t: tmax,
            id: HitBatch::MISS,
            u: 0.0,
            v: 0.0,
        }
    }

    /// Keeps `h` if it is nearer, or as near with a smaller id: the result is the
    /// lexicographic minimum of `(t, id)` whatever the order of offers.
    #[inline(always)]
    pub fn offer(&mut self, h: TriangleHit, id: u32) {
        if h.t < self.t || (h.t == self.t && id < self.id) {
            *self = Self {
                t: h.t,
                id,
                u: h.u,
                v: h.v,
            };
        }
    }

    /// The hit, if any.
    #[inline(always)]
    pub fn hit(self) -> Option<Hit> {
        (self.id != HitBatch::MISS).then_some(Hit {
            t: self.t,
            triangle: self.id,
            u: self.u,
            v: self.v,
        })
    }
}

/// Folds the hits of slots `base + i` for the set bits `i` of `bits` into `best`.
#[inline(always)]
pub(crate) fn closest_in(q: &TriQuery, base: usize, mut bits: u32, best: &mut Best) {
    while bits != 0 {
        let slot = base + bits.trailing_zeros() as usize;
        bits &= bits - 1;
        if let (Some(h), id) = q.test(slot, best.t) {
            best.offer(h, id);
        }
    }
}

/// Whether any slot `base + i` for the set bits `i` of `bits` is hit in `[tmin, tmax]`.
#[inline(always)]
pub(crate) fn any_in(q: &TriQuery, base: usize, mut bits: u32, tmax: f32) -> bool {
    while bits != 0 {
        let slot = base + bits.trailing_zeros() as usize;
        bits &= bits - 1;
        if q.test(slot, tmax).0.is_some() {
            return true;
        }
    }
    false
}
