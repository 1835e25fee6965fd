//! The AVX2 node test: all eight children of a node in one 8 × f32 step.

use core::arch::x86_64::*;

use obvhs::cwbvh::node::CwBvhNode;

use super::{Best, NodeRay, NodeTest, TriQuery, any_hit, closest_hit};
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
    pub fn closest(self, nodes: &[CwBvhNode], tris: &TriangleSoA, ray: &Ray) -> Option<Hit> {
        // SAFETY: `self` exists only if the CPU supports AVX2 and FMA (see `detect`).
        unsafe { closest_avx2(self, nodes, tris, ray) }
    }

    /// Any hit with the AVX2 kernel.
    pub fn occluded(self, nodes: &[CwBvhNode], tris: &TriangleSoA, ray: &Ray) -> bool {
        // SAFETY: `self` exists only if the CPU supports AVX2 and FMA (see `detect`).
        unsafe { any_hit_avx2(self, nodes, tris, ray) }
    }
}

/// The whole traversal compiled with AVX2 enabled, so [`hits_avx2`] inlines into it.
#[target_feature(enable = "avx2,fma,popcnt,lzcnt,bmi1,bmi2")]
fn closest_avx2(k: Avx2, nodes: &[CwBvhNode], tris: &TriangleSoA, ray: &Ray) -> Option<Hit> {
    closest_hit(k, nodes, tris, ray)
}

/// The whole any-hit traversal compiled with AVX2 enabled.
#[target_feature(enable = "avx2,fma,popcnt,lzcnt,bmi1,bmi2")]
fn any_hit_avx2(k: Avx2, nodes: &[CwBvhNode], tris: &TriangleSoA, ray: &Ray) -> bool {
    any_hit(k, nodes, tris, ray)
}

impl NodeTest for Avx2 {
    #[inline(always)]
    fn hits(self, node: &CwBvhNode, ray: &NodeRay, tmax: f32) -> u32 {
        // SAFETY: `self` exists only if the CPU supports AVX2 and FMA (see `Avx2::detect`).
        unsafe { hits_avx2(node, ray, tmax) }
    }

    #[inline(always)]
    fn closest_in(self, q: &TriQuery, base: usize, bits: u32, best: &mut Best) {
        // SAFETY: `self` exists only if the CPU supports AVX2 and FMA (see `Avx2::detect`).
        unsafe { closest_in_avx2(q, base, bits, best) }
    }

    #[inline(always)]
    fn any_in(self, q: &TriQuery, base: usize, bits: u32, tmax: f32) -> bool {
        // SAFETY: `self` exists only if the CPU supports AVX2 and FMA (see `Avx2::detect`).
        unsafe { any_in_avx2(q, base, bits, tmax) }
    }
}

/// The eight plane bytes at byte `offset` of `node`, widened to eight f32 lanes (lane i =
/// child slot i).
#[target_feature(enable = "avx2,fma,popcnt,lzcnt,bmi1,bmi2")]
#[inline]
fn widen(node: &CwBvhNode, offset: usize) -> __m256 {
    let base = (node as *const CwBvhNode).cast::<u8>();
    // SAFETY: `offset` is one of `NodeRay::plane_offsets`, the offset of one of the node's six
    // [u8; 8] plane arrays, so the 8 bytes `_mm_loadl_epi64` reads (unaligned) lie inside
    // `*node`.
    let b = unsafe { _mm_loadl_epi64(base.add(offset).cast::<__m128i>()) };
    _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(b))
}

/// Lane `k` of a 4-wide vector in all eight lanes.
#[target_feature(enable = "avx2,fma,popcnt,lzcnt,bmi1,bmi2")]
#[inline]
fn lane(v: __m128, k: i32) -> __m256 {
    _mm256_permutevar8x32_ps(_mm256_castps128_ps256(v), _mm256_set1_epi32(k))
}

/// The node frame ([`super::NodeFrame::new`]) for x, y, z at once: lanes 0..3 of `scale`,
/// `near` and `far`. Lane for lane the same f32 operations as the scalar code, so the same bits.
#[target_feature(enable = "avx2,fma,popcnt,lzcnt,bmi1,bmi2")]
#[inline]
fn frame4(node: &CwBvhNode, ray: &NodeRay) -> [__m128; 3] {
    // The node's first 16 bytes are `p` (3 × f32), `e` (3 bytes) and `imask`: one load gives
    // p in lanes 0..3 and another the exponents. Lane 3 then holds unrelated bits, which are
    // computed on and never read.
    let head = (node as *const CwBvhNode).cast::<u8>();
    // SAFETY: `CwBvhNode` is `repr(C)` with `p: Vec3` at offset 0 and `e: [u8; 3]`, `imask: u8`
    // at offsets 12..16 (obvhs asserts the 80-byte layout), so both loads read inside `*node`.
    let (p, e) = unsafe {
        (
            _mm_loadu_ps(head.cast::<f32>()),
            _mm_cvtsi32_si128(head.add(12).cast::<i32>().read_unaligned()),
        )
    };
    let extent = _mm_castsi128_ps(_mm_slli_epi32::<23>(_mm_cvtepu8_epi32(e)));
    // SAFETY: `origin` and `inv` are [f32; 4]: `_mm_loadu_ps` reads exactly their 16 bytes.
    let (origin, inv) = unsafe {
        (
            _mm_loadu_ps(ray.origin.as_ptr()),
            _mm_loadu_ps(ray.inv.as_ptr()),
        )
    };
    let scale = _mm_mul_ps(extent, inv);
    let offset = _mm_mul_ps(_mm_sub_ps(p, origin), inv);
    let abs = _mm_castsi128_ps(_mm_set1_epi32(0x7fff_ffff));
    let slack = _mm_mul_ps(
        _mm_add_ps(
            _mm_and_ps(offset, abs),
            _mm_mul_ps(_mm_set1_ps(255.0), _mm_and_ps(scale, abs)),
        ),
        _mm_set1_ps(super::frame::SLACK),
    );
    [scale, _mm_sub_ps(offset, slack), _mm_add_ps(offset, slack)]
}

/// `q * scale + offset` for eight children at once: a multiply then an add, exactly the scalar
/// kernel's two roundings (no FMA, which would round once and differ in the last bit).
#[target_feature(enable = "avx2,fma,popcnt,lzcnt,bmi1,bmi2")]
#[inline]
fn plane_t(node: &CwBvhNode, plane: usize, scale: __m256, offset: __m256) -> __m256 {
    _mm256_add_ps(_mm256_mul_ps(widen(node, plane), scale), offset)
}

/// The slab test of all eight children and the hit-mask expansion in one step.
///
/// The slab test evaluates the scalar kernel's expressions lane for lane: `maxps`/`minps` pick
/// their second operand when unordered, as the scalar `max_ps`/`min_ps` do, and `_CMP_LE_OQ` is
/// false on NaN like scalar `<=`. The expansion is [`super::expand_hits`] with one child per
/// 32-bit lane: the same integer operations, then an OR across lanes.
#[target_feature(enable = "avx2,fma,popcnt,lzcnt,bmi1,bmi2")]
#[inline]
fn hits_avx2(node: &CwBvhNode, ray: &NodeRay, tmax: f32) -> u32 {
    let [scale, near, far] = frame4(node, ray);
    let (sx, sy, sz) = (lane(scale, 0), lane(scale, 1), lane(scale, 2));
    let q = &ray.plane_offsets;
    let entry = _mm256_max_ps(
        _mm256_max_ps(
            _mm256_max_ps(
                plane_t(node, q[0], sx, lane(near, 0)),
                plane_t(node, q[1], sy, lane(near, 1)),
            ),
            plane_t(node, q[2], sz, lane(near, 2)),
        ),
        _mm256_set1_ps(ray.tmin),
    );
    let exit = _mm256_min_ps(
        _mm256_min_ps(
            _mm256_min_ps(
                plane_t(node, q[3], sx, lane(far, 0)),
                plane_t(node, q[4], sy, lane(far, 1)),
            ),
            plane_t(node, q[5], sz, lane(far, 2)),
        ),
        _mm256_set1_ps(tmax),
    );
    let hit = _mm256_castps_si256(_mm256_cmp_ps::<_CMP_LE_OQ>(entry, exit));
    // SAFETY: `child_meta` is [u8; 8]; `_mm_loadl_epi64` reads exactly those 8 bytes.
    let meta = _mm256_cvtepu8_epi32(unsafe { _mm_loadl_epi64(node.child_meta.as_ptr().cast()) });
    let inner = _mm256_and_si256(
        _mm256_and_si256(meta, _mm256_slli_epi32::<1>(meta)),
        _mm256_set1_epi32(0x10),
    );
    let inner = _mm256_cmpeq_epi32(inner, _mm256_set1_epi32(0x10));
    let octant = _mm256_and_si256(_mm256_set1_epi32(ray.oct_inv as i32), inner);
    let index = _mm256_and_si256(_mm256_xor_si256(meta, octant), _mm256_set1_epi32(0x1f));
    let bits = _mm256_and_si256(_mm256_srli_epi32::<5>(meta), _mm256_set1_epi32(7));
    let lanes = _mm256_and_si256(_mm256_sllv_epi32(bits, index), hit);
    let half = _mm_or_si128(
        _mm256_castsi256_si128(lanes),
        _mm256_extracti128_si256::<1>(lanes),
    );
    let quarter = _mm_or_si128(half, _mm_shuffle_epi32::<0b00_00_11_10>(half));
    _mm_cvtsi128_si32(_mm_or_si128(
        quarter,
        _mm_shuffle_epi32::<0b00_00_00_01>(quarter),
    )) as u32
}

/// Row `row` of a block as eight lanes.
#[target_feature(enable = "avx2,fma,popcnt,lzcnt,bmi1,bmi2")]
#[inline]
fn load8(block: &Block, row: usize) -> __m256 {
    let lanes: &[f32; 8] = &block.coords[row];
    // SAFETY: `lanes` is 8 f32s (32 bytes) and `_mm256_loadu_ps` reads exactly 32 bytes.
    unsafe { _mm256_loadu_ps(lanes.as_ptr()) }
}

/// The results of [`test8`]: which lanes hit, which need the scalar f64 fallback, and the hit
/// values per lane.
struct Lanes {
    hit: u32,
    fallback: u32,
    t: [f32; 8],
    u: [f32; 8],
    v: [f32; 8],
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
    let mut lanes = Lanes {
        hit,
        fallback,
        t: [0.0; 8],
        u: [0.0; 8],
        v: [0.0; 8],
    };
    if hit != 0 {
        // SAFETY: each destination is an [f32; 8], 32 bytes; `storeu` has no alignment need.
        unsafe {
            _mm256_storeu_ps(lanes.t.as_mut_ptr(), t);
            _mm256_storeu_ps(lanes.u.as_mut_ptr(), _mm256_div_ps(v, det));
            _mm256_storeu_ps(lanes.v.as_mut_ptr(), _mm256_div_ps(w, det));
        }
    }
    lanes
}

/// Calls `f(block index, lane mask)` for the blocks covering slots `base + i` for the set bits
/// `i` of `bits` (bits below 24, so at most four blocks), skipping blocks with no lane wanted.
/// Returns early with `true` when `f` does.
#[inline(always)]
fn for_blocks(base: usize, bits: u32, mut f: impl FnMut(usize, u32) -> bool) -> bool {
    let mut wide = (bits as u64) << (base % BLOCK);
    let mut block = base / BLOCK;
    while wide != 0 {
        let active = (wide & 0xff) as u32;
        if active != 0 && f(block, active) {
            return true;
        }
        wide >>= 8;
        block += 1;
    }
    false
}

/// [`super::leaf::closest_in`], one block (eight slots) per step.
#[target_feature(enable = "avx2,fma,popcnt,lzcnt,bmi1,bmi2")]
#[inline]
fn closest_in_avx2(q: &TriQuery, base: usize, bits: u32, best: &mut Best) {
    for_blocks(base, bits, |b, active| {
        let block = &q.blocks[b];
        let lanes = test8(q, block, best.t);
        let mut hit = lanes.hit & active;
        while hit != 0 {
            let i = hit.trailing_zeros() as usize;
            hit &= hit - 1;
            let h = TriangleHit {
                t: lanes.t[i],
                u: lanes.u[i],
                v: lanes.v[i],
            };
            best.offer(h, block.ids[i]);
        }
        super::leaf::closest_in(q, b * BLOCK, lanes.fallback & active, best);
        false
    });
}

/// [`super::leaf::any_in`], one block (eight slots) per step.
#[target_feature(enable = "avx2,fma,popcnt,lzcnt,bmi1,bmi2")]
#[inline]
fn any_in_avx2(q: &TriQuery, base: usize, bits: u32, tmax: f32) -> bool {
    for_blocks(base, bits, |b, active| {
        let lanes = test8(q, &q.blocks[b], tmax);
        lanes.hit & active != 0 || super::leaf::any_in(q, b * BLOCK, lanes.fallback & active, tmax)
    })
}
