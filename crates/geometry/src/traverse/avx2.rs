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

/// The whole traversal compiled with AVX2 enabled.
///
/// The kernels below are `#[inline(always)] unsafe fn`s without `#[target_feature]` (the two
/// cannot be combined), free of closures, called only from `Avx2`'s `NodeTest` methods (which
/// hold the detection token) and so always inlined into this function or [`any_hit_avx2`]:
/// their intrinsics are compiled with AVX2 enabled. With `#[target_feature] #[inline]` kernels
/// LLVM's inlining was seen to change between builds, costing up to 30 % more instructions per
/// ray. Safety contract of every kernel: the CPU has the features [`Avx2::detect`] checks.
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
///
/// # Safety
/// The CPU supports AVX2 (see [`closest_avx2`]).
#[inline(always)]
unsafe fn bounds8(node: &Node8, row: usize) -> __m256 {
    let lanes: &[f32; 8] = &node.bounds[row];
    // SAFETY: AVX2 is available (the caller's contract). `lanes` is 8 f32s (32 bytes) at a
    // multiple of 32 bytes into a 64-byte aligned `Node8`, so the aligned load reads exactly them.
    unsafe { _mm256_load_ps(lanes.as_ptr()) }
}

/// `row * inv + shift` for the eight lanes of a bounds row: one plane distance per child.
///
/// # Safety
/// The CPU supports AVX2 and FMA.
#[inline(always)]
unsafe fn plane(node: &Node8, row: usize, inv: f32, shift: f32) -> __m256 {
    // SAFETY: AVX2 and FMA are available (the caller's contract).
    unsafe {
        _mm256_fmadd_ps(
            bounds8(node, row),
            _mm256_set1_ps(inv),
            _mm256_set1_ps(shift),
        )
    }
}

/// The slab test of all eight children ([`super::Scalar`]'s `hits`, lane for lane the same
/// operations: one FMA per plane, `maxps`/`minps` in the same nesting, the widening by
/// [`SLACK`] as one FMA each). FMA rounds once like scalar `mul_add`; `maxps`/`minps` pick
/// their second operand when unordered, as the scalar `max_ps`/`min_ps` do, and `_CMP_LE_OQ`
/// is false on NaN like scalar `<=`, so the mask and the distances are the scalar kernel's bits.
///
/// # Safety
/// The CPU supports AVX2 and FMA.
#[inline(always)]
unsafe fn hits_avx2(node: &Node8, ray: &BoxRay, tmax: f32, dist: &mut [f32; 8]) -> u32 {
    let r = ray.rows();
    let (i, n, f) = (&ray.inv, &ray.near_shift, &ray.far_shift);
    // SAFETY: AVX2 and FMA are available (the caller's contract); `dist` is [f32; 8], 32
    // bytes, and `storeu` has no alignment need.
    unsafe {
        let entry = _mm256_max_ps(
            _mm256_max_ps(plane(node, r[0], i[0], n[0]), plane(node, r[1], i[1], n[1])),
            _mm256_max_ps(plane(node, r[2], i[2], n[2]), _mm256_set1_ps(ray.tmin)),
        );
        let exit = _mm256_min_ps(
            _mm256_min_ps(plane(node, r[3], i[0], f[0]), plane(node, r[4], i[1], f[1])),
            _mm256_min_ps(plane(node, r[5], i[2], f[2]), _mm256_set1_ps(tmax)),
        );
        let abs = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fff_ffff));
        let slack = _mm256_set1_ps(SLACK);
        let entry = _mm256_fnmadd_ps(_mm256_and_ps(entry, abs), slack, entry);
        let exit = _mm256_fmadd_ps(_mm256_and_ps(exit, abs), slack, exit);
        _mm256_storeu_ps(dist.as_mut_ptr(), entry);
        _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LE_OQ>(entry, exit)) as u32
    }
}

/// Row `row` of a block as eight lanes.
///
/// # Safety
/// The CPU supports AVX2, and `row < 9`.
#[inline(always)]
unsafe fn load8(block: &Block, row: usize) -> __m256 {
    debug_assert!(row < 9);
    // SAFETY: AVX2 is available and `row < 9` (the caller's contract), so the row exists; it is
    // 8 f32s (32 bytes) and `_mm256_loadu_ps` reads exactly 32 bytes. (Unchecked because the
    // bounds checks of the nine loads per test were measurable.)
    unsafe { _mm256_loadu_ps(block.coords.get_unchecked(row).as_ptr()) }
}

/// A vertex coordinate sheared into the ray's space: `(p - o) - s * z`.
///
/// # Safety
/// The CPU supports AVX2, and `row < 9`.
#[inline(always)]
unsafe fn shear(block: &Block, row: usize, o: __m256, s: __m256, z: __m256) -> __m256 {
    // SAFETY: the caller's contract is `load8`'s.
    unsafe { _mm256_sub_ps(_mm256_sub_ps(load8(block, row), o), _mm256_mul_ps(s, z)) }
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
///
/// # Safety
/// The CPU supports AVX2.
#[inline(always)]
unsafe fn test8(q: &TriQuery, block: &Block, tmax: f32) -> Lanes {
    let r = &q.rows;
    let [sx, sy, sz] = q.wray.shear;
    let [ox, oy, oz] = q.wray.origin;
    // SAFETY: AVX2 is available (the caller's contract) and every entry of `q.rows` is below 9
    // (`TriQuery`'s invariant), as `load8` and `shear` require.
    unsafe {
        let (sx, sy, sz) = (_mm256_set1_ps(sx), _mm256_set1_ps(sy), _mm256_set1_ps(sz));
        let (ox, oy, oz) = (_mm256_set1_ps(ox), _mm256_set1_ps(oy), _mm256_set1_ps(oz));
        let az = _mm256_sub_ps(load8(block, r[2]), oz);
        let bz = _mm256_sub_ps(load8(block, r[5]), oz);
        let cz = _mm256_sub_ps(load8(block, r[8]), oz);
        let (ax, ay) = (
            shear(block, r[0], ox, sx, az),
            shear(block, r[1], oy, sy, az),
        );
        let (bx, by) = (
            shear(block, r[3], ox, sx, bz),
            shear(block, r[4], oy, sy, bz),
        );
        let (cx, cy) = (
            shear(block, r[6], ox, sx, cz),
            shear(block, r[7], oy, sy, cz),
        );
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
}

/// The eight lanes of `v`.
///
/// # Safety
/// The CPU supports AVX.
#[inline(always)]
unsafe fn lanes(v: __m256) -> [f32; 8] {
    let mut out = [0f32; 8];
    // SAFETY: AVX is available (the caller's contract); `out` is [f32; 8], 32 bytes, and
    // `storeu` has no alignment need.
    unsafe { _mm256_storeu_ps(out.as_mut_ptr(), v) };
    out
}

/// [`super::leaf::closest_in`] for the lanes `wanted` of block `b`, in one 8-wide step. The
/// barycentrics are divided per kept lane: the same IEEE division as the scalar test's.
///
/// # Safety
/// The CPU supports AVX2.
#[inline(always)]
unsafe fn closest_in_avx2(q: &TriQuery, b: usize, wanted: u32, best: &mut Best) {
    let block = &q.blocks[b];
    // SAFETY: AVX2 is available (the caller's contract).
    let result = unsafe { test8(q, block, best.t) };
    let mut hit = result.hit & wanted;
    if hit != 0 {
        // SAFETY: as above.
        let (t, v, w, det) = unsafe {
            (
                lanes(result.t),
                lanes(result.v),
                lanes(result.w),
                lanes(result.det),
            )
        };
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
    let fallback = result.fallback & wanted;
    if fallback != 0 {
        super::leaf::closest_in(q, b * BLOCK, fallback, best);
    }
}

/// [`super::leaf::any_in`] for the lanes `wanted` of block `b`, in one 8-wide step.
///
/// # Safety
/// The CPU supports AVX2.
#[inline(always)]
unsafe fn any_in_avx2(q: &TriQuery, b: usize, wanted: u32, tmax: f32) -> bool {
    // SAFETY: AVX2 is available (the caller's contract).
    let result = unsafe { test8(q, &q.blocks[b], tmax) };
    result.hit & wanted != 0
        || (result.fallback & wanted != 0
            && super::leaf::any_in(q, b * BLOCK, result.fallback & wanted, tmax))
}
