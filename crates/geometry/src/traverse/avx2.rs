//! The AVX2 kernel: all eight children of a node, and all triangles of a leaf, in one
//! 8 × f32 step each.

use core::arch::x86_64::*;

use super::boxray::SLACK;
use super::{Best, BoxRay, NodeTest, TriQuery, any_hit, closest_hit};
use crate::node::Node8;
use crate::soa::{BLOCK, Block, TriangleSoA};
use crate::triangle::TriangleHit;
use crate::{Hit, Ray};

/// Proof that the CPU supports AVX2 and FMA (and POPCNT, LZCNT, BMI1/2, which every AVX2 CPU
/// has and the traversal's bit manipulation uses): the only constructor, [`Avx2::detect`], checks
/// with `is_x86_feature_detected!`. Every `unsafe` call of a `#[target_feature]` function below
/// relies on holding this token.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Avx2(());

impl Avx2 {
    /// The token, if this CPU has AVX2, FMA, POPCNT, LZCNT, BMI1 and BMI2.
    pub fn detect() -> Option<Self> {
        let all = is_x86_feature_detected!("avx2")
            && is_x86_feature_detected!("fma")
            && is_x86_feature_detected!("popcnt")
            && is_x86_feature_detected!("lzcnt")
            && is_x86_feature_detected!("bmi1")
            && is_x86_feature_detected!("bmi2");
        all.then_some(Self(()))
    }

    /// Closest hit with the AVX2 kernel.
    pub fn closest(self, nodes: &[Node8], tris: &TriangleSoA, ray: &Ray) -> Option<Hit> {
        // SAFETY: `self` exists only if the CPU supports AVX2 and FMA (see `detect`).
        unsafe { closest_avx2(self, nodes, tris, ray) }
    }

    /// Any hit with the AVX2 kernel.
    pub fn occluded(self, nodes: &[Node8], tris: &TriangleSoA, ray: &Ray) -> bool {
        // SAFETY: `self` exists only if the CPU supports AVX2 and FMA (see `detect`).
        unsafe { any_hit_avx2(self, nodes, tris, ray) }
    }
}

/// The whole traversal compiled with AVX2 enabled, so [`hits_avx2`] inlines into it.
#[target_feature(enable = "avx2,fma,popcnt,lzcnt,bmi1,bmi2")]
fn closest_avx2(k: Avx2, nodes: &[Node8], tris: &TriangleSoA, ray: &Ray) -> Option<Hit> {
    closest_hit(k, nodes, tris, ray)
}

/// The whole any-hit traversal compiled with AVX2 enabled.
#[target_feature(enable = "avx2,fma,popcnt,lzcnt,bmi1,bmi2")]
fn any_hit_avx2(k: Avx2, nodes: &[Node8], tris: &TriangleSoA, ray: &Ray) -> bool {
    any_hit(k, nodes, tris, ray)
}

impl NodeTest for Avx2 {
    #[inline(always)]
    fn hits(self, node: &Node8, ray: &BoxRay, tmax: f32, dist: &mut [f32; 8]) -> u32 {
        // SAFETY: `self` exists only if the CPU supports AVX2 and FMA (see `Avx2::detect`).
        unsafe { hits_avx2(node, ray, tmax, dist) }
    }

    #[inline(always)]
    fn closest_in(self, q: &TriQuery, block: usize, lanes: u32, best: &mut Best) {
        // SAFETY: `self` exists only if the CPU supports AVX2 and FMA (see `Avx2::detect`).
        unsafe { closest_in_avx2(q, block, lanes, best) }
    }

    #[inline(always)]
    fn any_in(self, q: &TriQuery, block: usize, lanes: u32, tmax: f32) -> bool {
        // SAFETY: `self` exists only if the CPU supports AVX2 and FMA (see `Avx2::detect`).
        unsafe { any_in_avx2(q, block, lanes, tmax) }
    }
}

/// Row `row` of a node's bounds as eight lanes.
#[target_feature(enable = "avx2,fma,popcnt,lzcnt,bmi1,bmi2")]
#[inline]
fn bounds8(node: &Node8, row: usize) -> __m256 {
    let lanes: &[f32; 8] = &node.bounds[row];
    // SAFETY: `lanes` is 8 f32s (32 bytes) at a multiple of 32 bytes into a 64-byte aligned
    // `Node8`, so the aligned 32-byte load reads exactly them.
    unsafe { _mm256_load_ps(lanes.as_ptr()) }
}

/// The slab test of all eight children ([`super::Scalar`]'s `hits`, lane for lane the same
/// operations: one FMA per plane, `maxps`/`minps` in the same nesting, the widening by
/// [`SLACK`] as one FMA each). FMA rounds once like scalar `mul_add`; `maxps`/`minps` pick
/// their second operand when unordered, as the scalar `max_ps`/`min_ps` do, and `_CMP_LE_OQ`
/// is false on NaN like scalar `<=`, so the mask and the distances are the scalar kernel's bits.
#[target_feature(enable = "avx2,fma,popcnt,lzcnt,bmi1,bmi2")]
#[inline]
fn hits_avx2(node: &Node8, ray: &BoxRay, tmax: f32, dist: &mut [f32; 8]) -> u32 {
    let rows = ray.rows();
    let plane = |r: usize, k: usize, shift: &[f32; 3]| {
        _mm256_fmadd_ps(
            bounds8(node, rows[r]),
            _mm256_set1_ps(ray.inv[k]),
            _mm256_set1_ps(shift[k]),
        )
    };
    let (n, f) = (&ray.near_shift, &ray.far_shift);
    let entry = _mm256_max_ps(
        _mm256_max_ps(plane(0, 0, n), plane(1, 1, n)),
        _mm256_max_ps(plane(2, 2, n), _mm256_set1_ps(ray.tmin)),
    );
    let exit = _mm256_min_ps(
        _mm256_min_ps(plane(3, 0, f), plane(4, 1, f)),
        _mm256_min_ps(plane(5, 2, f), _mm256_set1_ps(tmax)),
    );
    let abs = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fff_ffff));
    let slack = _mm256_set1_ps(SLACK);
    let entry = _mm256_fnmadd_ps(_mm256_and_ps(entry, abs), slack, entry);
    let exit = _mm256_fmadd_ps(_mm256_and_ps(exit, abs), slack, exit);
    // SAFETY: `dist` is [f32; 8], 32 bytes; `storeu` has no alignment need.
    unsafe { _mm256_storeu_ps(dist.as_mut_ptr(), entry) };
    _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LE_OQ>(entry, exit)) as u32
}

/// Row `row` of a block as eight lanes.
#[target_feature(enable = "avx2,fma,popcnt,lzcnt,bmi1,bmi2")]
#[inline]
fn load8(block: &Block, row: usize) -> __m256 {
    debug_assert!(row < 9);
    // SAFETY: callers pass rows of `TriQuery::rows`, all below 9 (its invariant), so the row
    // exists; it is 8 f32s (32 bytes) and `_mm256_loadu_ps` reads exactly 32 bytes. (Unchecked
    // because the bounds checks of the nine loads per test were measurable.)
    unsafe { _mm256_loadu_ps(block.coords.get_unchecked(row).as_ptr()) }
}

/// The results of [`test8`]: which lanes hit, which need the scalar f64 fallback, and per lane
/// `t` and the scaled barycentrics `v`, `w` with their sum `det` (the hit's `u = v / det`,
/// `v = w / det`, divided only for the lanes that are kept).
struct Lanes {
    hit: u32,
    fallback: u32,
    t: __m256,
    v: __m256,
    w: __m256,
    det: __m256,
}

/// The watertight test ([`crate::triangle::intersect_permuted`]) of the eight slots of one
/// block, lane for lane the same f32 operations in the same order (multiply, then add or
/// subtract; no FMA; IEEE division), so every lane equals the scalar result bit for bit. Lanes
/// where an edge function is exactly zero are reported in `fallback` instead: the scalar test
/// recomputes those in f64. The caller masks out lanes it did not ask for.
#[target_feature(enable = "avx2,fma,popcnt,lzcnt,bmi1,bmi2")]
#[inline]
fn test8(q: &TriQuery, block: &Block, tmax: f32) -> Lanes {
    let r = &q.rows;
    let [sx, sy, sz] = q.wray.shear.map(|s| _mm256_set1_ps(s));
    let [ox, oy, oz] = q.wray.origin.map(|o| _mm256_set1_ps(o));
    let az = _mm256_sub_ps(load8(block, r[2]), oz);
    let bz = _mm256_sub_ps(load8(block, r[5]), oz);
    let cz = _mm256_sub_ps(load8(block, r[8]), oz);
    // Closures inherit the enclosing function's target features.
    let shear = |row: usize, o: __m256, s: __m256, z: __m256| {
        _mm256_sub_ps(_mm256_sub_ps(load8(block, row), o), _mm256_mul_ps(s, z))
    };
    let (ax, ay) = (shear(r[0], ox, sx, az), shear(r[1], oy, sy, az));
    let (bx, by) = (shear(r[3], ox, sx, bz), shear(r[4], oy, sy, bz));
    let (cx, cy) = (shear(r[6], ox, sx, cz), shear(r[7], oy, sy, cz));
    let u = _mm256_sub_ps(_mm256_mul_ps(cx, by), _mm256_mul_ps(cy, bx));
    let v = _mm256_sub_ps(_mm256_mul_ps(ax, cy), _mm256_mul_ps(ay, cx));
    let w = _mm256_sub_ps(_mm256_mul_ps(bx, ay), _mm256_mul_ps(by, ax));
    let zero = _mm256_setzero_ps();
    let is = |a: __m256, b: __m256| -> [__m256; 3] {
        [
            _mm256_cmp_ps::<_CMP_EQ_OQ>(a, b),
            _mm256_cmp_ps::<_CMP_LT_OQ>(a, b),
            _mm256_cmp_ps::<_CMP_GT_OQ>(a, b),
        ]
    };
    let ([u0, un, up], [v0, vn, vp], [w0, wn, wp]) = (is(u, zero), is(v, zero), is(w, zero));
    let fallback = _mm256_or_ps(_mm256_or_ps(u0, v0), w0);
    let negative = _mm256_or_ps(_mm256_or_ps(un, vn), wn);
    let positive = _mm256_or_ps(_mm256_or_ps(up, vp), wp);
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
            _mm256_cmp_ps::<_CMP_GE_OQ>(t, _mm256_set1_ps(q.tmin)),
            _mm256_cmp_ps::<_CMP_LE_OQ>(t, _mm256_set1_ps(tmax)),
        ),
        _mm256_cmp_ps::<_CMP_LT_OQ>(t, _mm256_set1_ps(f32::INFINITY)),
    );
    let fallback = _mm256_movemask_ps(fallback) as u32;
    let hit = _mm256_movemask_ps(_mm256_and_ps(inside, in_range)) as u32 & !fallback;
    Lanes {
        hit,
        fallback,
        t,
        v,
        w,
        det,
    }
}

/// The eight lanes of `v`.
#[target_feature(enable = "avx2,fma,popcnt,lzcnt,bmi1,bmi2")]
#[inline]
fn lanes(v: __m256) -> [f32; 8] {
    let mut out = [0f32; 8];
    // SAFETY: `out` is [f32; 8], 32 bytes; `storeu` has no alignment need.
    unsafe { _mm256_storeu_ps(out.as_mut_ptr(), v) };
    out
}

/// [`super::leaf::closest_in`] for the lanes `lanes` of block `b`, in one 8-wide step. The
/// barycentrics are divided per kept lane: the same IEEE division as the scalar test's.
#[target_feature(enable = "avx2,fma,popcnt,lzcnt,bmi1,bmi2")]
#[inline]
fn closest_in_avx2(q: &TriQuery, b: usize, lanes_wanted: u32, best: &mut Best) {
    let block = &q.blocks[b];
    let result = test8(q, block, best.t);
    let mut hit = result.hit & lanes_wanted;
    if hit != 0 {
        let (t, v, w, det) = (
            lanes(result.t),
            lanes(result.v),
            lanes(result.w),
            lanes(result.det),
        );
        while hit != 0 {
            let i = hit.trailing_zeros() as usize & 7;
            hit &= hit - 1;
            let h = TriangleHit {
                t: t[i],
                u: v[i] / det[i],
                v: w[i] / det[i],
            };
            best.offer(h, block.ids[i]);
        }
    }
    let fallback = result.fallback & lanes_wanted;
    if fallback != 0 {
        super::leaf::closest_in(q, b * BLOCK, fallback, best);
    }
}

/// [`super::leaf::any_in`] for the lanes `lanes` of block `b`, in one 8-wide step.
#[target_feature(enable = "avx2,fma,popcnt,lzcnt,bmi1,bmi2")]
#[inline]
fn any_in_avx2(q: &TriQuery, b: usize, lanes: u32, tmax: f32) -> bool {
    let result = test8(q, &q.blocks[b], tmax);
    result.hit & lanes != 0
        || (result.fallback & lanes != 0
            && super::leaf::any_in(q, b * BLOCK, result.fallback & lanes, tmax))
}
