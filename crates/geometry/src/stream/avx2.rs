//! The AVX2 packet kernels: eight rays, one per f32 lane, through the wide BVH.
//!
//! Soundness: every function with `#[target_feature]` is reached only through [`closest`] and
//! [`occluded`], which take the [`Avx2`] token that exists only on CPUs with those features; the
//! only memory the intrinsics touch are 8-element arrays read or written whole.

use core::arch::x86_64::*;
use std::mem::MaybeUninit;

use obvhs::cwbvh::node::CwBvhNode;

use super::PACKET;
use crate::soa::{BLOCK, Block};
use crate::traverse::avx2::Avx2;
use crate::traverse::{Best, MAX_DEPTH, TriQuery};
use crate::triangle::TriangleHit;
use crate::{Bvh, Hit, Ray};

/// The relative widening of every slab interval: the value of the single-ray kernels'
/// `traverse::frame::SLACK`, so that each lane's box test is the single-ray test and is exactly
/// as conservative (see its documentation).
const SLACK: f32 = 16.0 * f32::EPSILON;

/// Node-group entries the stack can hold: a visit pushes at most eight children and pops one,
/// and the tree is at most `MAX_DEPTH` deep.
const STACK: usize = 8 * MAX_DEPTH;

/// The packet's per-lane constants, transposed into registers.
///
/// Invariants: lanes outside `valid` hold zeros (never read for a result); each valid lane
/// holds its ray's [`NodeRay`] (`o`, `inv`, `neg`, `tmin_node`, `t_scale`) and
/// [`WatertightRay`] (`k`, `shear`, `worigin`) fields, computed by the single-ray code, for the
/// ray in the build's normalised coordinates (`rays`).
struct Packet<'a> {
    valid: u8,
    rays: [Ray; PACKET],
    o: [__m256; 3],
    inv: [__m256; 3],
    neg: [__m256; 3],
    tmin_node: __m256,
    t_scale: __m256,
    oct_inv: [u32; PACKET],
    k: [__m256i; 3],
    shear: [__m256; 3],
    worigin: [__m256; 3],
    tmin: __m256,
    bvh: &'a Bvh,
}

/// Eight lanes from an array.
#[target_feature(enable = "avx2,fma,popcnt,lzcnt,bmi1,bmi2")]
#[inline]
fn load(v: &[f32; PACKET]) -> __m256 {
    // SAFETY: `v` is 8 f32s (32 bytes); `_mm256_loadu_ps` reads exactly 32 bytes, unaligned.
    unsafe { _mm256_loadu_ps(v.as_ptr()) }
}

/// Eight lanes into an array.
#[target_feature(enable = "avx2,fma,popcnt,lzcnt,bmi1,bmi2")]
#[inline]
fn store(v: __m256) -> [f32; PACKET] {
    let mut out = [0.0; PACKET];
    // SAFETY: `out` is 8 f32s (32 bytes); `_mm256_storeu_ps` writes exactly 32 bytes.
    unsafe { _mm256_storeu_ps(out.as_mut_ptr(), v) };
    out
}

impl<'a> Packet<'a> {
    /// The constants of `rays` (at most eight), computed eight lanes at once with exactly the
    /// f32 and integer operations of the single-ray setup (`Bvh`'s scaling to normalised
    /// coordinates, `Ray::is_valid`, `NodeRay::new`, `WatertightRay::new`).
    #[target_feature(enable = "avx2,fma,popcnt,lzcnt,bmi1,bmi2")]
    fn new(bvh: &'a Bvh, rays: &[Ray]) -> Self {
        let mut cols = [[0.0f32; PACKET]; 8];
        let mut internal = [Ray::new(glam::Vec3::ZERO, glam::Vec3::Z); PACKET];
        for (l, r) in rays.iter().enumerate() {
            let row = [
                r.origin.x,
                r.origin.y,
                r.origin.z,
                r.direction.x,
                r.direction.y,
                r.direction.z,
                r.tmin,
                r.tmax,
            ];
            for (c, v) in cols.iter_mut().zip(row) {
                c[l] = v;
            }
            internal[l] = Ray {
                origin: r.origin * bvh.scale,
                direction: r.direction,
                tmin: r.tmin * bvh.scale,
                tmax: r.tmax * bvh.scale,
            };
        }
        let scale = _mm256_set1_ps(bvh.scale);
        let o = [0, 1, 2].map(|a| _mm256_mul_ps(load(&cols[a]), scale));
        let d = [3, 4, 5].map(|a| load(&cols[a]));
        let tmin = _mm256_mul_ps(load(&cols[6]), scale);
        let tmax = _mm256_mul_ps(load(&cols[7]), scale);
        let abs_mask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fff_ffff));
        let abs = |v: __m256| _mm256_and_ps(v, abs_mask);
        let inf = _mm256_set1_ps(f32::INFINITY);
        let zero = _mm256_setzero_ps();
        // Ray::is_valid: finite origin and direction, a non-zero direction, tmin <= tmax.
        let mut ok = _mm256_cmp_ps::<_CMP_LE_OQ>(tmin, tmax);
        for v in o.iter().chain(&d) {
            ok = _mm256_and_ps(ok, _mm256_cmp_ps::<_CMP_LT_OQ>(abs(*v), inf));
        }
        let nonzero = _mm256_or_ps(
            _mm256_or_ps(
                _mm256_cmp_ps::<_CMP_NEQ_UQ>(d[0], zero),
                _mm256_cmp_ps::<_CMP_NEQ_UQ>(d[1], zero),
            ),
            _mm256_cmp_ps::<_CMP_NEQ_UQ>(d[2], zero),
        );
        let present = (1u32 << rays.len()) - 1;
        let valid = (_mm256_movemask_ps(_mm256_and_ps(ok, nonzero)) as u32 & present) as u8;
        // NodeRay::new: s = 2^(127 - exponent of the largest |d|), exponent clamped to 1..=253.
        let a = d.map(abs);
        let largest = _mm256_max_ps(_mm256_max_ps(a[0], a[1]), a[2]);
        let exponent = _mm256_min_epi32(
            _mm256_max_epi32(
                _mm256_srli_epi32::<23>(_mm256_castps_si256(largest)),
                _mm256_set1_epi32(1),
            ),
            _mm256_set1_epi32(253),
        );
        let s = _mm256_castsi256_ps(_mm256_slli_epi32::<23>(_mm256_sub_epi32(
            _mm256_set1_epi32(254),
            exponent,
        )));
        let one = _mm256_set1_ps(1.0);
        let sign = _mm256_castsi256_ps(_mm256_set1_epi32(i32::MIN));
        let min_d = _mm256_set1_ps(1e-18);
        let mut inv = [zero; 3];
        let mut neg = [zero; 3];
        for k in 0..3 {
            let c = _mm256_mul_ps(d[k], s);
            let tiny = _mm256_cmp_ps::<_CMP_LT_OQ>(abs(c), min_d);
            let clamped = _mm256_or_ps(_mm256_and_ps(c, sign), min_d);
            inv[k] = _mm256_div_ps(one, _mm256_blendv_ps(c, clamped, tiny));
            neg[k] = _mm256_castsi256_ps(_mm256_srai_epi32::<31>(_mm256_castps_si256(c)));
        }
        let mut oct_inv = [0u32; PACKET];
        let (nx, ny, nz) = (
            _mm256_movemask_ps(neg[0]) as u32,
            _mm256_movemask_ps(neg[1]) as u32,
            _mm256_movemask_ps(neg[2]) as u32,
        );
        for (l, oct) in oct_inv.iter_mut().enumerate() {
            *oct = (!nx >> l & 1) << 2 | (!ny >> l & 1) << 1 | (!nz >> l & 1);
        }
        // WatertightRay::new: kz the largest |d| (ties as the scalar code breaks them), then kx,
        // ky cyclically, swapped when d[kz] < 0.
        let gt = |p: __m256, q: __m256| _mm256_castps_si256(_mm256_cmp_ps::<_CMP_GT_OQ>(p, q));
        let (xy, xz, yz) = (gt(a[0], a[1]), gt(a[0], a[2]), gt(a[1], a[2]));
        let (k0, k1, k2) = (
            _mm256_setzero_si256(),
            _mm256_set1_epi32(1),
            _mm256_set1_epi32(2),
        );
        let kz = _mm256_blendv_epi8(
            _mm256_blendv_epi8(k2, k1, yz),
            _mm256_blendv_epi8(k2, k0, xz),
            xy,
        );
        let next =
            |k: __m256i| _mm256_blendv_epi8(_mm256_add_epi32(k, k1), k0, _mm256_cmpeq_epi32(k, k2));
        let pick = |k: __m256i, v: &[__m256; 3]| {
            let is = |c: __m256i| _mm256_castsi256_ps(_mm256_cmpeq_epi32(k, c));
            _mm256_blendv_ps(_mm256_blendv_ps(v[0], v[1], is(k1)), v[2], is(k2))
        };
        let (kx0, dz) = (next(kz), pick(kz, &d));
        let ky0 = next(kx0);
        let swap = _mm256_castps_si256(_mm256_cmp_ps::<_CMP_LT_OQ>(dz, zero));
        let kx = _mm256_blendv_epi8(kx0, ky0, swap);
        let ky = _mm256_blendv_epi8(ky0, kx0, swap);
        let sz = _mm256_div_ps(one, dz);
        Self {
            valid,
            rays: internal,
            o,
            inv,
            neg,
            tmin_node: _mm256_div_ps(tmin, s),
            t_scale: _mm256_div_ps(one, s),
            oct_inv,
            k: [kx, ky, kz],
            shear: [
                _mm256_mul_ps(pick(kx, &d), sz),
                _mm256_mul_ps(pick(ky, &d), sz),
                sz,
            ],
            worigin: [pick(kx, &o), pick(ky, &o), pick(kz, &o)],
            tmin,
            bvh,
        }
    }

    /// Which of `lanes` overlap each child box of `node` within their node-space `tmax`: the
    /// single-ray slab test ([`crate::traverse`]'s `NodeFrame` and scalar kernel) lane for lane,
    /// the same f32 operations in the same order. Returns a lane mask per child slot (0 for
    /// empty slots).
    #[target_feature(enable = "avx2,fma,popcnt,lzcnt,bmi1,bmi2")]
    #[inline]
    fn children(&self, node: &CwBvhNode, tmax: __m256, lanes: u8) -> [u8; 8] {
        let abs = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fff_ffff));
        let mut scale = [_mm256_setzero_ps(); 3];
        let mut near = scale;
        let mut far = scale;
        for a in 0..3 {
            let extent = _mm256_set1_ps(f32::from_bits((node.e[a] as u32) << 23));
            scale[a] = _mm256_mul_ps(extent, self.inv[a]);
            let offset = _mm256_mul_ps(
                _mm256_sub_ps(_mm256_set1_ps(node.p[a]), self.o[a]),
                self.inv[a],
            );
            let slack = _mm256_mul_ps(
                _mm256_add_ps(
                    _mm256_and_ps(offset, abs),
                    _mm256_mul_ps(_mm256_set1_ps(255.0), _mm256_and_ps(scale[a], abs)),
                ),
                _mm256_set1_ps(SLACK),
            );
            near[a] = _mm256_sub_ps(offset, slack);
            far[a] = _mm256_add_ps(offset, slack);
        }
        let lo = [&node.child_min_x, &node.child_min_y, &node.child_min_z];
        let hi = [&node.child_max_x, &node.child_max_y, &node.child_max_z];
        let mut out = [0u8; 8];
        for (slot, mask) in out.iter_mut().enumerate() {
            if node.child_meta[slot] == 0 {
                continue;
            }
            let plane = |a: usize, entry: bool| {
                let l = _mm256_set1_ps(lo[a][slot] as f32);
                let h = _mm256_set1_ps(hi[a][slot] as f32);
                let (q, off) = if entry {
                    (_mm256_blendv_ps(l, h, self.neg[a]), near[a])
                } else {
                    (_mm256_blendv_ps(h, l, self.neg[a]), far[a])
                };
                _mm256_add_ps(_mm256_mul_ps(q, scale[a]), off)
            };
            let entry = _mm256_max_ps(
                _mm256_max_ps(
                    _mm256_max_ps(plane(0, true), plane(1, true)),
                    plane(2, true),
                ),
                self.tmin_node,
            );
            let exit = _mm256_min_ps(
                _mm256_min_ps(
                    _mm256_min_ps(plane(0, false), plane(1, false)),
                    plane(2, false),
                ),
                tmax,
            );
            let hit = _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LE_OQ>(entry, exit)) as u8;
            *mask = hit & lanes;
        }
        out
    }

    /// The watertight test of triangle slot `slot` against the eight lanes, each within
    /// `[tmin, tmax]` of its lane: the single-ray test's f32 operations lane for lane (each
    /// lane's vertices permuted by its own axes). Returns (hit lanes, lanes whose edge function
    /// is exactly zero and need the scalar f64 test, t, and the scaled barycentrics v, w with
    /// their denominator det: the caller divides, as the single-ray test does, only for hits).
    #[target_feature(enable = "avx2,fma,popcnt,lzcnt,bmi1,bmi2")]
    #[inline]
    fn triangle(&self, block: &Block, lane: usize, tmax: __m256) -> (u8, u8, __m256, [__m256; 3]) {
        let c = &block.coords;
        let vertex = |first: usize| {
            let v = _mm_setr_ps(c[first][lane], c[first + 1][lane], c[first + 2][lane], 0.0);
            let v = _mm256_set_m128(v, v);
            [
                _mm256_permutevar_ps(v, self.k[0]),
                _mm256_permutevar_ps(v, self.k[1]),
                _mm256_permutevar_ps(v, self.k[2]),
            ]
        };
        let (a, b, cc) = (vertex(0), vertex(3), vertex(6));
        let [sx, sy, sz] = self.shear;
        let [ox, oy, oz] = self.worigin;
        let az = _mm256_sub_ps(a[2], oz);
        let bz = _mm256_sub_ps(b[2], oz);
        let cz = _mm256_sub_ps(cc[2], oz);
        let shear = |p: __m256, o: __m256, s: __m256, z: __m256| {
            _mm256_sub_ps(_mm256_sub_ps(p, o), _mm256_mul_ps(s, z))
        };
        let (ax, ay) = (shear(a[0], ox, sx, az), shear(a[1], oy, sy, az));
        let (bx, by) = (shear(b[0], ox, sx, bz), shear(b[1], oy, sy, bz));
        let (cx, cy) = (shear(cc[0], ox, sx, cz), shear(cc[1], oy, sy, cz));
        let u = _mm256_sub_ps(_mm256_mul_ps(cx, by), _mm256_mul_ps(cy, bx));
        let v = _mm256_sub_ps(_mm256_mul_ps(ax, cy), _mm256_mul_ps(ay, cx));
        let w = _mm256_sub_ps(_mm256_mul_ps(bx, ay), _mm256_mul_ps(by, ax));
        let zero = _mm256_setzero_ps();
        let fallback = _mm256_or_ps(
            _mm256_or_ps(
                _mm256_cmp_ps::<_CMP_EQ_OQ>(u, zero),
                _mm256_cmp_ps::<_CMP_EQ_OQ>(v, zero),
            ),
            _mm256_cmp_ps::<_CMP_EQ_OQ>(w, zero),
        );
        let negative = _mm256_or_ps(
            _mm256_or_ps(
                _mm256_cmp_ps::<_CMP_LT_OQ>(u, zero),
                _mm256_cmp_ps::<_CMP_LT_OQ>(v, zero),
            ),
            _mm256_cmp_ps::<_CMP_LT_OQ>(w, zero),
        );
        let positive = _mm256_or_ps(
            _mm256_or_ps(
                _mm256_cmp_ps::<_CMP_GT_OQ>(u, zero),
                _mm256_cmp_ps::<_CMP_GT_OQ>(v, zero),
            ),
            _mm256_cmp_ps::<_CMP_GT_OQ>(w, zero),
        );
        let det = _mm256_add_ps(_mm256_add_ps(u, v), w);
        let t_scaled = _mm256_add_ps(
            _mm256_add_ps(
                _mm256_mul_ps(u, _mm256_mul_ps(sz, az)),
                _mm256_mul_ps(v, _mm256_mul_ps(sz, bz)),
            ),
            _mm256_mul_ps(w, _mm256_mul_ps(sz, cz)),
        );
        let t = _mm256_div_ps(t_scaled, det);
        let inside = _mm256_andnot_ps(
            _mm256_and_ps(negative, positive),
            _mm256_cmp_ps::<_CMP_NEQ_UQ>(det, zero),
        );
        let in_range = _mm256_and_ps(
            _mm256_and_ps(
                _mm256_cmp_ps::<_CMP_GE_OQ>(t, self.tmin),
                _mm256_cmp_ps::<_CMP_LE_OQ>(t, tmax),
            ),
            _mm256_cmp_ps::<_CMP_LT_OQ>(t, _mm256_set1_ps(f32::INFINITY)),
        );
        let fallback = _mm256_movemask_ps(fallback) as u8;
        let hit = _mm256_movemask_ps(_mm256_and_ps(inside, in_range)) as u8 & !fallback;
        (hit, fallback, t, [v, w, det])
    }

    /// The scalar single-ray test of slot `slot` for lane `l` (the f64 fallback included).
    #[inline]
    fn scalar(&self, l: usize, slot: usize, tmax: f32) -> (Option<TriangleHit>, u32) {
        TriQuery::new(&self.bvh.triangles, &self.rays[l]).test(slot, tmax)
    }
}

/// A node to visit and the lanes that reached it.
#[derive(Clone, Copy)]
struct Entry {
    node: u32,
    lanes: u8,
}

/// Calls `visit(node, lanes)` for the nodes reached, near to far by the octant of the first
/// reaching lane; `visit` returns the lanes that reach each child slot, and `live()` the lanes
/// still searching.
#[target_feature(enable = "avx2,fma,popcnt,lzcnt,bmi1,bmi2")]
#[inline]
fn walk(
    p: &Packet,
    nodes: &[CwBvhNode],
    mut live: impl FnMut() -> u8,
    mut visit: impl FnMut(&CwBvhNode, u8) -> [u8; 8],
) {
    if nodes.is_empty() || p.valid == 0 {
        return;
    }
    let mut stack = [MaybeUninit::<Entry>::uninit(); STACK];
    stack[0] = MaybeUninit::new(Entry {
        node: 0,
        lanes: p.valid,
    });
    let mut depth = 1;
    while depth > 0 {
        depth -= 1;
        // SAFETY: entries below `depth` were written by the pushes (the root above, or below).
        let entry = unsafe { stack[depth].assume_init() };
        let lanes = entry.lanes & live();
        if lanes == 0 {
            continue;
        }
        let node = &nodes[entry.node as usize];
        let reach = visit(node, lanes);
        let oct = p.oct_inv[lanes.trailing_zeros() as usize];
        for j in 0..8u32 {
            let slot = j ^ oct;
            let m = reach[slot as usize];
            if m != 0 && node.imask >> slot & 1 == 1 {
                let rank = (node.imask as u32 & !(u32::MAX << slot)).count_ones();
                stack[depth] = MaybeUninit::new(Entry {
                    node: node.child_base_idx + rank,
                    lanes: m,
                });
                depth += 1;
            }
        }
    }
}

/// The lanes reaching each triangle of the leaves among `reach` (bit `b` of the node's
/// triangle mask is slot `primitive_base_idx + b`), calling `test(slot, lanes)` for each.
#[inline(always)]
fn leaves(node: &CwBvhNode, reach: &[u8; 8], mut test: impl FnMut(usize, u8)) {
    let mut per = [0u8; 24];
    let mut any = 0u32;
    for (slot, &m) in reach.iter().enumerate() {
        if m == 0 || node.imask >> slot & 1 == 1 {
            continue;
        }
        let meta = node.child_meta[slot] as u32;
        let mut bits = (meta >> 5) << (meta & 0x1f);
        any |= bits;
        while bits != 0 {
            let b = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            per[b] |= m;
        }
    }
    while any != 0 {
        let b = any.trailing_zeros() as usize;
        any &= any - 1;
        test(node.primitive_base_idx as usize + b, per[b]);
    }
}

/// Closest hits of a packet.
pub(super) fn closest(k: Avx2, bvh: &Bvh, rays: &[Ray], hits: &mut [Option<Hit>]) {
    // SAFETY: `k` exists only if the CPU supports AVX2 and FMA (see `Avx2::detect`).
    unsafe { closest_avx2(k, bvh, rays, hits) }
}

/// Occlusion bits of a packet.
pub(super) fn occluded(k: Avx2, bvh: &Bvh, rays: &[Ray]) -> u8 {
    // SAFETY: `k` exists only if the CPU supports AVX2 and FMA (see `Avx2::detect`).
    unsafe { occluded_avx2(k, bvh, rays) }
}

/// The closest-hit packet traversal, compiled with AVX2 so the lane kernels inline. Each lane
/// keeps its own best hit ([`Best`], the lexicographic minimum of (t, id)) and its own `tmax`
/// (the best t so far), so it visits every box that the single-ray traversal could not cull and
/// ends with the single-ray answer, whatever the visiting order.
#[target_feature(enable = "avx2,fma,popcnt,lzcnt,bmi1,bmi2")]
fn closest_avx2(_: Avx2, bvh: &Bvh, rays: &[Ray], hits: &mut [Option<Hit>]) {
    let p = Packet::new(bvh, rays);
    let best = p.rays.map(|r| Best::new(r.tmax));
    let best_t = p.rays.map(|r| r.tmax);
    let blocks = bvh.triangles.blocks();
    let best = std::cell::RefCell::new((best, best_t));
    walk(
        &p,
        &bvh.nodes,
        || p.valid,
        |node, lanes| {
            let mut state = best.borrow_mut();
            let (best, best_t) = &mut *state;
            let tmax = load(best_t);
            let reach = p.children(node, _mm256_mul_ps(tmax, p.t_scale), lanes);
            leaves(node, &reach, |slot, m| {
                let block = &blocks[slot / BLOCK];
                let lane = slot % BLOCK;
                let (hit, fallback, t, [v, w, det]) = p.triangle(block, lane, load(best_t));
                let id = block.ids[lane];
                let mut h = hit & m;
                let (t, u, v) = if h != 0 {
                    (
                        store(t),
                        store(_mm256_div_ps(v, det)),
                        store(_mm256_div_ps(w, det)),
                    )
                } else {
                    ([0.0; PACKET], [0.0; PACKET], [0.0; PACKET])
                };
                while h != 0 {
                    let l = h.trailing_zeros() as usize;
                    h &= h - 1;
                    best[l].offer(
                        TriangleHit {
                            t: t[l],
                            u: u[l],
                            v: v[l],
                        },
                        id,
                    );
                    best_t[l] = best[l].t;
                }
                let mut f = fallback & m;
                while f != 0 {
                    let l = f.trailing_zeros() as usize;
                    f &= f - 1;
                    if let (Some(h), id) = p.scalar(l, slot, best[l].t) {
                        best[l].offer(h, id);
                        best_t[l] = best[l].t;
                    }
                }
            });
            reach
        },
    );
    let (best, _) = best.into_inner();
    for (l, hit) in hits.iter_mut().enumerate().take(rays.len()) {
        *hit = if p.valid >> l & 1 == 1 {
            best[l].hit().map(|h| Hit {
                t: h.t / bvh.scale,
                ..h
            })
        } else {
            None
        };
    }
}

/// The any-hit packet traversal: a lane stops at its first hit (its bit leaves the live mask),
/// the packet when every lane has stopped or the stack is empty.
#[target_feature(enable = "avx2,fma,popcnt,lzcnt,bmi1,bmi2")]
fn occluded_avx2(_: Avx2, bvh: &Bvh, rays: &[Ray]) -> u8 {
    let p = Packet::new(bvh, rays);
    let tmax_a = p.rays.map(|r| r.tmax);
    let tmax = load(&tmax_a);
    let node_tmax = _mm256_mul_ps(tmax, p.t_scale);
    let blocks = bvh.triangles.blocks();
    let done = std::cell::Cell::new(0u8);
    walk(
        &p,
        &bvh.nodes,
        || p.valid & !done.get(),
        |node, lanes| {
            let reach = p.children(node, node_tmax, lanes);
            leaves(node, &reach, |slot, m| {
                let m = m & !done.get();
                if m == 0 {
                    return;
                }
                let block = &blocks[slot / BLOCK];
                let lane = slot % BLOCK;
                let (hit, fallback, _, _) = p.triangle(block, lane, tmax);
                let mut d = done.get() | (hit & m);
                let mut f = fallback & m & !d;
                while f != 0 {
                    let l = f.trailing_zeros() as usize;
                    f &= f - 1;
                    if p.scalar(l, slot, tmax_a[l]).0.is_some() {
                        d |= 1 << l;
                    }
                }
                done.set(d);
            });
            reach
        },
    );
    done.get() & p.valid
}
