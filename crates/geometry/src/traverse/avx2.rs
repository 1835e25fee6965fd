//! The AVX2 node test: all eight children of a node in one 8 × f32 step.

use core::arch::x86_64::*;

use obvhs::cwbvh::node::CwBvhNode;

use super::frame::planes;
use super::{NodeFrame, NodeRay, NodeTest, any_hit, closest_hit};
use crate::soa::TriangleSoA;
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
