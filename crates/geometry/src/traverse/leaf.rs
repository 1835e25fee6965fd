//! Triangle groups: the triangles of a node's hit leaves, tested one slot at a time (the
//! portable path, also the AVX2 kernel's fallback for single lanes).

use super::ray_columns::{RayColumns, TILE, filled_slots};
use crate::ray::{MISS, NO_INSTANCE};
use crate::soa::{BLOCK, Block, TriangleSoA, permuted_rows};
use crate::triangle::{TriangleHit, WatertightRay, intersect_permuted};
use crate::{Hit, Ray};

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
/// `id == MISS` (`HitBatch::MISS`) until then.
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
            id: MISS,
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
        (self.id != MISS).then_some(Hit {
            t: self.t,
            triangle: self.id,
            u: self.u,
            v: self.v,
            instance: NO_INSTANCE,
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

/// The watertight test's per-ray constants ([`WatertightRay::new`]) of a whole tile as
/// columns, computed in one loop the compiler vectorises: the axis choice becomes compares and
/// blends instead of two data-dependent branches per ray (often mispredicted for incoherent
/// rays), and the division is one vector division per eight rays. Every value is the same IEEE
/// operation on the same operands as in `WatertightRay::new` (the same comparisons pick the
/// same axes, `1 / dz` and the two products are computed once each), so [`TriColumns::query`]
/// gives exactly `TriQuery::new`'s constants for every valid ray (tested). Entries of invalid
/// rays and of slots past a tile's length are unspecified (but within `0..3` for the axes).
pub(crate) struct TriColumns {
    /// `[kx, ky, kz]` per slot.
    axes: [[u32; TILE]; 3],
    shear: [[f32; TILE]; 3],
    origin: [[f32; TILE]; 3],
}

impl TriColumns {
    /// Zeroed columns, to be [`TriColumns::fill`]ed.
    pub fn new() -> Self {
        Self {
            axes: [[0; TILE]; 3],
            shear: [[0.0; TILE]; 3],
            origin: [[0.0; TILE]; 3],
        }
    }

    /// The constants of the first [`filled_slots`]`(len)` slots of `rays`.
    #[inline(always)]
    pub fn fill(&mut self, rays: &RayColumns, len: usize) {
        let (o, d) = (&rays.origin, &rays.direction);
        // Component `k` of `v` for an axis `k < 3`, as selects (vectorisable).
        let pick = |v: [f32; 3], k: u32| {
            if k == 0 {
                v[0]
            } else if k == 1 {
                v[1]
            } else {
                v[2]
            }
        };
        for j in (0..filled_slots(len)).map(|j| j % TILE) {
            let dv = [d[0][j], d[1][j], d[2][j]];
            let ov = [o[0][j], o[1][j], o[2][j]];
            let (ax, ay, az) = (dv[0].abs(), dv[1].abs(), dv[2].abs());
            // `WatertightRay::new`'s nested comparisons, as selects.
            let kz: u32 = if ax > ay {
                if ax > az { 0 } else { 2 }
            } else if ay > az {
                1
            } else {
                2
            };
            let dz = pick(dv, kz);
            let (kx, ky) = (
                if kz == 2 { 0 } else { kz + 1 },
                if kz == 0 { 2 } else { kz - 1 },
            );
            let (kx, ky) = if dz < 0.0 { (ky, kx) } else { (kx, ky) };
            let sz = 1.0 / dz;
            self.axes[0][j] = kx;
            self.axes[1][j] = ky;
            self.axes[2][j] = kz;
            self.shear[0][j] = pick(dv, kx) * sz;
            self.shear[1][j] = pick(dv, ky) * sz;
            self.shear[2][j] = sz;
            self.origin[0][j] = pick(ov, kx);
            self.origin[1][j] = pick(ov, ky);
            self.origin[2][j] = pick(ov, kz);
        }
    }

    /// Slot `j`'s query over `tris`, with `tmin` the ray's: `TriQuery::new`'s values if the
    /// ray is valid.
    #[inline(always)]
    pub fn query<'a>(&self, j: usize, tris: &'a TriangleSoA, tmin: f32) -> TriQuery<'a> {
        // `& 3` keeps the invariant (rows below 9) visible to the compiler; the axes are below 3.
        let axes = [0, 1, 2].map(|k| (self.axes[k][j] & 3).min(2) as usize);
        let col = |c: &[[f32; TILE]; 3]| [c[0][j], c[1][j], c[2][j]];
        TriQuery {
            blocks: tris.blocks(),
            rows: permuted_rows(axes),
            wray: WatertightRay {
                axes,
                shear: col(&self.shear),
                origin: col(&self.origin),
            },
            tmin,
        }
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;
    use crate::testing::Rng;

    fn bits(q: &TriQuery) -> Vec<u32> {
        let w = &q.wray;
        let mut v: Vec<u32> = w
            .shear
            .iter()
            .chain(&w.origin)
            .map(|x| x.to_bits())
            .collect();
        v.extend(w.axes.iter().chain(&q.rows).map(|&a| a as u32));
        v.push(q.tmin.to_bits());
        v
    }

    /// The columns give `TriQuery::new`'s constants for valid rays: random directions, ties
    /// between components (where the axis choice's comparisons decide), zero and negative
    /// components.
    #[test]
    fn columns_match_tri_query_new() {
        let mut rng = Rng::new(8);
        let tris = TriangleSoA::gather(&[], &[], &[], 1.0);
        let choices = [0.0, -0.0, 1.0, -1.0, 0.5, -0.5, 1e-30, -3e38];
        let mut tested = 0;
        for _ in 0..100 {
            let mut rays = RayColumns::new();
            let list: Vec<Ray> = (0..TILE)
                .map(|k| {
                    let d = if k % 2 == 0 {
                        rng.vec3(-1.0, 1.0)
                    } else {
                        let mut c = || choices[(rng.range(0.0, 8.0) as usize).min(7)];
                        Vec3::new(c(), c(), c())
                    };
                    Ray::with_interval(rng.vec3(-5.0, 5.0), d, rng.range(-1.0, 1.0), 9.0)
                })
                .collect();
            for (j, r) in list.iter().enumerate() {
                rays.set(j, r);
            }
            let mut c = TriColumns::new();
            c.fill(&rays, TILE);
            for (j, r) in list.iter().enumerate() {
                if r.is_valid() {
                    tested += 1;
                    let want = TriQuery::new(&tris, r);
                    assert_eq!(bits(&c.query(j, &tris, r.tmin)), bits(&want), "{r:?}");
                }
            }
        }
        assert!(tested > 5000, "{tested}");
    }
}
