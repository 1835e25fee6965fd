//! The AVX2 node test: all eight children of a node in one 8 × f32 step.

use core::arch::x86_64::*;

use obvhs::cwbvh::node::CwBvhNode;

use super::frame::planes;
use super::{Best, NodeFrame, NodeRay, NodeTest, TriQuery, any_hit, closest_hit};
use crate::soa::TriangleSoA;
use crate::triangle::TriangleHit;
use crate::{Hit, Ray};

/// Proof that the CPU supports AVX2 and FMA: the only constructor, [`Avx2::detect`], checks
/// with `is_x86_feature_detected!`. Every `unsafe` call of a `#[target_feature]` function below
/// relies on holding this token.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Avx2(());

impl Avx2 {
    /// The token, if this CPU has AVX2 and FMA.
    pub fn detect() -> Option<Self> {
        (is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma")).then_some(Self(()))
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

/// The whole traversal compiled with AVX2 enabled, so [`hit8_avx2`] inlines into it.
#[target_feature(enable = "avx2,fma")]
fn closest_avx2(k: Avx2, nodes: &[CwBvhNode], tris: &TriangleSoA, ray: &Ray) -> Option<Hit> {
    closest_hit(k, nodes, tris, ray)
}

/// The whole any-hit traversal compiled with AVX2 enabled.
#[target_feature(enable = "avx2,fma")]
fn any_hit_avx2(k: Avx2, nodes: &[CwBvhNode], tris: &TriangleSoA, ray: &Ray) -> bool {
    any_hit(k, nodes, tris, ray)
}

impl NodeTest for Avx2 {
    #[inline(always)]
    fn hit8(self, node: &CwBvhNode, frame: &NodeFrame, ray: &NodeRay, tmax: f32) -> u32 {
        // SAFETY: `self` exists only if the CPU supports AVX2 and FMA (see `Avx2::detect`).
        unsafe { hit8_avx2(node, frame, ray, tmax) }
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

/// Widens the eight plane bytes of one axis to eight f32 lanes (lane i = child slot i).
#[target_feature(enable = "avx2,fma")]
#[inline]
fn widen(bytes: &[u8; 8]) -> __m256 {
    // SAFETY: `_mm_loadl_epi64` reads exactly 8 bytes, unaligned, and `bytes` is 8 bytes long.
    let b = unsafe { _mm_loadl_epi64(bytes.as_ptr().cast::<__m128i>()) };
    _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(b))
}

/// `q * scale + offset` for eight children at once: a multiply then an add, exactly the scalar
/// kernel's two roundings (no FMA, which would round once and differ in the last bit).
#[target_feature(enable = "avx2,fma")]
#[inline]
fn plane_t(q: &[u8; 8], scale: f32, offset: f32) -> __m256 {
    _mm256_add_ps(
        _mm256_mul_ps(widen(q), _mm256_set1_ps(scale)),
        _mm256_set1_ps(offset),
    )
}

/// The slab test of all eight children. Lane for lane it evaluates the scalar kernel's
/// expressions: `maxps`/`minps` pick their second operand when unordered, which is what the
/// scalar `max_ps`/`min_ps` do, and `_CMP_LE_OQ` is false on NaN like scalar `<=`.
#[target_feature(enable = "avx2,fma")]
#[inline]
fn hit8_avx2(node: &CwBvhNode, f: &NodeFrame, ray: &NodeRay, tmax: f32) -> u32 {
    let (near, far) = planes(node, ray);
    let entry = _mm256_max_ps(
        _mm256_max_ps(
            _mm256_max_ps(
                plane_t(near[0], f.scale[0], f.near[0]),
                plane_t(near[1], f.scale[1], f.near[1]),
            ),
            plane_t(near[2], f.scale[2], f.near[2]),
        ),
        _mm256_set1_ps(ray.tmin),
    );
    let exit = _mm256_min_ps(
        _mm256_min_ps(
            _mm256_min_ps(
                plane_t(far[0], f.scale[0], f.far[0]),
                plane_t(far[1], f.scale[1], f.far[1]),
            ),
            plane_t(far[2], f.scale[2], f.far[2]),
        ),
        _mm256_set1_ps(tmax),
    );
    _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LE_OQ>(entry, exit)) as u32
}

/// Eight consecutive entries of a padded column.
#[target_feature(enable = "avx2,fma")]
#[inline]
fn load8(column: &[f32], slot: usize) -> __m256 {
    let lanes = &column[slot..slot + 8];
    // SAFETY: `lanes` holds exactly 8 f32s; `_mm256_loadu_ps` reads 32 bytes, unaligned.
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

/// The watertight test ([`crate::triangle::intersect_permuted`]) of slots `slot..slot + 8`, lane
/// for lane the same f32 operations in the same order (multiply, then add or subtract; no FMA;
/// IEEE division), so every lane equals the scalar result bit for bit. Lanes where an edge
/// function is exactly zero are reported in `fallback` instead: the scalar test recomputes those
/// in f64. `slot + 8` may run past the last slot into the columns' padding
/// ([`TriangleSoA::PADDING`]); the caller ignores those lanes.
#[target_feature(enable = "avx2,fma")]
#[inline]
fn test8(q: &TriQuery, slot: usize, tmax: f32) -> Lanes {
    let c = &q.cols;
    let [sx, sy, sz] = q.wray.shear.map(|s| _mm256_set1_ps(s));
    let [ox, oy, oz] = q.wray.origin.map(|o| _mm256_set1_ps(o));
    let az = _mm256_sub_ps(load8(c[2], slot), oz);
    let bz = _mm256_sub_ps(load8(c[5], slot), oz);
    let cz = _mm256_sub_ps(load8(c[8], slot), oz);
    // Closures inherit the enclosing function's target features.
    let shear = |p: &[f32], o: __m256, s: __m256, z: __m256| {
        _mm256_sub_ps(_mm256_sub_ps(load8(p, slot), o), _mm256_mul_ps(s, z))
    };
    let (ax, ay) = (shear(c[0], ox, sx, az), shear(c[1], oy, sy, az));
    let (bx, by) = (shear(c[3], ox, sx, bz), shear(c[4], oy, sy, bz));
    let (cx, cy) = (shear(c[6], ox, sx, cz), shear(c[7], oy, sy, cz));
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
    let rcp = _mm256_div_ps(_mm256_set1_ps(1.0), det);
    let t = _mm256_mul_ps(t_scaled, rcp);
    let inside = _mm256_andnot_ps(
        _mm256_and_ps(negative, positive),
        _mm256_cmp_ps::<_CMP_NEQ_UQ>(det, zero),
    );
    let in_range = _mm256_and_ps(
        _mm256_cmp_ps::<_CMP_GE_OQ>(t, _mm256_set1_ps(q.tmin)),
        _mm256_cmp_ps::<_CMP_LE_OQ>(t, _mm256_set1_ps(tmax)),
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
            _mm256_storeu_ps(lanes.u.as_mut_ptr(), _mm256_mul_ps(v, rcp));
            _mm256_storeu_ps(lanes.v.as_mut_ptr(), _mm256_mul_ps(w, rcp));
        }
    }
    lanes
}

/// [`super::leaf::closest_in`], eight slots per step.
#[target_feature(enable = "avx2,fma")]
#[inline]
fn closest_in_avx2(q: &TriQuery, base: usize, bits: u32, best: &mut Best) {
    for chunk in 0..3 {
        let active = (bits >> (8 * chunk)) & 0xff;
        if active == 0 {
            continue;
        }
        let slot = base + 8 * chunk;
        let lanes = test8(q, slot, best.t);
        let mut hit = lanes.hit & active;
        while hit != 0 {
            let i = hit.trailing_zeros() as usize;
            hit &= hit - 1;
            let h = TriangleHit {
                t: lanes.t[i],
                u: lanes.u[i],
                v: lanes.v[i],
            };
            best.offer(h, q.ids[slot + i]);
        }
        super::leaf::closest_in(q, slot, lanes.fallback & active, best);
    }
}

/// [`super::leaf::any_in`], eight slots per step.
#[target_feature(enable = "avx2,fma")]
#[inline]
fn any_in_avx2(q: &TriQuery, base: usize, bits: u32, tmax: f32) -> bool {
    for chunk in 0..3 {
        let active = (bits >> (8 * chunk)) & 0xff;
        if active == 0 {
            continue;
        }
        let slot = base + 8 * chunk;
        let lanes = test8(q, slot, tmax);
        if lanes.hit & active != 0 || super::leaf::any_in(q, slot, lanes.fallback & active, tmax) {
            return true;
        }
    }
    false
}
