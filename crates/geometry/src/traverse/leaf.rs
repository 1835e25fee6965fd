//! Triangle groups: the triangles of a node's hit leaves, tested one slot at a time (the
//! portable path, also the AVX2 kernel's fallback for single lanes).

use crate::Hit;
use crate::soa::TriangleSoA;
use crate::triangle::{TriangleHit, WatertightRay, intersect_permuted};
use crate::{HitBatch, Ray};

/// What a triangle test needs of a ray: the watertight constants, the columns permuted to the
/// ray's axes, and the caller ids.
pub(crate) struct TriQuery<'a> {
    pub cols: [&'a [f32]; 9],
    pub ids: &'a [u32],
    pub wray: WatertightRay,
    pub tmin: f32,
}

impl<'a> TriQuery<'a> {
    /// For a valid ray.
    #[inline(always)]
    pub fn new(tris: &'a TriangleSoA, ray: &Ray) -> Self {
        let wray = WatertightRay::new(ray.origin, ray.direction);
        Self {
            cols: tris.permuted(wray.axes),
            ids: tris.original_ids(),
            wray,
            tmin: ray.tmin,
        }
    }

    /// The watertight test of slot `i` against `[tmin, tmax]`.
    #[inline(always)]
    pub fn test(&self, i: usize, tmax: f32) -> Option<TriangleHit> {
        let c = &self.cols;
        let a = [c[0][i], c[1][i], c[2][i]];
        let b = [c[3][i], c[4][i], c[5][i]];
        let v = [c[6][i], c[7][i], c[8][i]];
        intersect_permuted(&self.wray, a, b, v, self.tmin, tmax)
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
        if let Some(h) = q.test(slot, best.t) {
            best.offer(h, q.ids[slot]);
        }
    }
}

/// Whether any slot `base + i` for the set bits `i` of `bits` is hit in `[tmin, tmax]`.
#[inline(always)]
pub(crate) fn any_in(q: &TriQuery, base: usize, mut bits: u32, tmax: f32) -> bool {
    while bits != 0 {
        let slot = base + bits.trailing_zeros() as usize;
        bits &= bits - 1;
        if q.test(slot, tmax).is_some() {
            return true;
        }
    }
    false
}
