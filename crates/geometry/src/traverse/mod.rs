//! Radiant's traversal of the compressed wide BVH (Ylitie, Karras and Laine 2017).
//!
//! Each wide node stores up to eight child boxes quantised to 8 bits in a local grid
//! `p + q * 2^e`. A node test turns the ray into that grid once per node ([`NodeFrame`]), then
//! tests all eight children ([`NodeTest::hits`]); the portable kernel ([`scalar`]) does it one
//! child at a time, the AVX2 kernel ([`avx2`]) in one step. Both evaluate exactly the same f32
//! operations in the same order, so they report bit-identical hits.
//!
//! The traversal loop follows the paper's algorithm 1: the stack holds *node groups* (a base
//! index plus a bit per hit child, ordered near to far by the ray octant), and the triangles of a
//! node's hit leaves are tested as one *triangle group* right after the node test ([`walker`]);
//! the AVX2 kernel tests a group eight triangles (one [`TriangleSoA`] block) at a time.

mod frame;
mod leaf;
mod scalar;
mod walker;

#[cfg(target_arch = "x86_64")]
pub(crate) mod avx2;

pub(crate) use frame::{NodeFrame, NodeRay};
pub(crate) use leaf::{Best, TriQuery};
pub(crate) use scalar::Scalar;
pub(crate) use walker::{AnyState, ClosestState};

use obvhs::cwbvh::node::CwBvhNode;

use crate::soa::TriangleSoA;
use crate::{Hit, Ray};

/// The deepest tree traversal supports; the build rejects deeper trees. Each level pushes at
/// most one node group, so the fixed stack never overflows. Well-built trees are 5–15 deep;
/// obvhs builds far deeper chains for meshes at extreme scales (depth 181 was seen for 200
/// triangles spread over 1e-30), which still trace correctly. The stack is not initialised per
/// ray, so its size costs nothing.
pub const MAX_DEPTH: usize = 256;

/// Which node-test implementation traversal uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Kernel {
    /// Portable code, one child box at a time.
    Scalar,
    /// All eight child boxes in one step with 256-bit AVX2 (x86-64 only).
    Avx2,
}

impl Kernel {
    /// Whether this CPU can run the kernel.
    pub fn is_supported(self) -> bool {
        match self {
            Self::Scalar => true,
            Self::Avx2 => avx2_supported(),
        }
    }

    /// The fastest kernel this CPU supports.
    pub fn best() -> Self {
        if avx2_supported() {
            Self::Avx2
        } else {
            Self::Scalar
        }
    }
}

/// A supported kernel, holding the proof of CPU support where one is needed.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Dispatch {
    /// [`Kernel::Scalar`].
    Scalar,
    /// [`Kernel::Avx2`], with its detection token.
    #[cfg(target_arch = "x86_64")]
    Avx2(avx2::Avx2),
}

impl Dispatch {
    /// The kernel, if this CPU supports it.
    pub fn new(kernel: Kernel) -> Option<Self> {
        match kernel {
            Kernel::Scalar => Some(Self::Scalar),
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2 => avx2::Avx2::detect().map(Self::Avx2),
            #[cfg(not(target_arch = "x86_64"))]
            Kernel::Avx2 => None,
        }
    }

    /// Which kernel this is.
    pub fn kernel(self) -> Kernel {
        match self {
            Self::Scalar => Kernel::Scalar,
            #[cfg(target_arch = "x86_64")]
            Self::Avx2(_) => Kernel::Avx2,
        }
    }

    /// Closest hit.
    #[inline]
    pub fn closest(self, nodes: &[CwBvhNode], tris: &TriangleSoA, ray: &Ray) -> Option<Hit> {
        match self {
            Self::Scalar => closest_hit(Scalar, nodes, tris, ray),
            #[cfg(target_arch = "x86_64")]
            Self::Avx2(k) => k.closest(nodes, tris, ray),
        }
    }

    /// Any hit.
    #[inline]
    pub fn occluded(self, nodes: &[CwBvhNode], tris: &TriangleSoA, ray: &Ray) -> bool {
        match self {
            Self::Scalar => any_hit(Scalar, nodes, tris, ray),
            #[cfg(target_arch = "x86_64")]
            Self::Avx2(k) => k.occluded(nodes, tris, ray),
        }
    }
}

fn avx2_supported() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        avx2::Avx2::detect().is_some()
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// A kernel: how to test the eight children of a node, and a node's triangle group.
pub(crate) trait NodeTest: Copy {
    /// The node's 32-bit hit mask ([`expand_hits`]) for the children whose boxes overlap the
    /// ray's `[tmin, tmax]` (`tmax` already in the box test's scaled units, see [`NodeRay`]).
    fn hits(self, node: &CwBvhNode, ray: &NodeRay, tmax: f32) -> u32;

    /// Folds the hits of slots `base + i` (set bits `i` of `bits`) into `best`.
    #[inline(always)]
    fn closest_in(self, q: &TriQuery, base: usize, bits: u32, best: &mut Best) {
        leaf::closest_in(q, base, bits, best);
    }

    /// Whether any slot `base + i` (set bits `i` of `bits`) is hit in `[tmin, tmax]`.
    #[inline(always)]
    fn any_in(self, q: &TriQuery, base: usize, bits: u32, tmax: f32) -> bool {
        leaf::any_in(q, base, bits, tmax)
    }
}

/// Turns the eight-bit child hit mask into the paper's 32-bit hit mask: bits 24..32 flag hit
/// internal children at `24 + (slot ^ octant)`, so the highest set bit is the nearest child;
/// bits 0..24 flag the triangles of hit leaves, relative to `primitive_base_idx`.
///
/// Branch-free over the eight slots, with the byte-parallel decoding of obvhs
/// (`CwBvhNode::get_child_and_index_bits`): internal children have meta `001 11sss`, leaves
/// `ccc ooooo` with the primitive count `ccc` in unary and offset `ooooo < 24`.
#[inline(always)]
pub(crate) fn expand_hits(node: &CwBvhNode, hit8: u32, oct_inv: u32) -> u32 {
    const LOW5: u64 = 0x1f1f_1f1f_1f1f_1f1f;
    const LOW3: u64 = 0x0707_0707_0707_0707;
    let meta = u64::from_le_bytes(node.child_meta);
    // Bits 3 and 4 are both set only for internal children (24..32).
    let inner = ((meta & (meta << 1)) & 0x1010_1010_1010_1010) >> 4;
    let index8 = (meta ^ ((oct_inv as u64 * 0x0101_0101_0101_0101) & (inner * 0xff))) & LOW5;
    let bits8 = (meta >> 5) & LOW3;
    let mut hits = 0u32;
    for slot in 0..8 {
        let bits = ((bits8 >> (8 * slot)) as u32 & 0xff) * ((hit8 >> slot) & 1);
        hits |= bits << ((index8 >> (8 * slot)) as u32 & 0xff);
    }
    hits
}

/// Closest hit. Among hits at exactly the same `t` the smallest caller triangle id wins, so the
/// answer does not depend on the tree or on the order triangles are tested in.
#[inline(always)]
pub(crate) fn closest_hit<N: NodeTest>(
    test: N,
    nodes: &[CwBvhNode],
    tris: &TriangleSoA,
    ray: &Ray,
) -> Option<Hit> {
    let mut state = ClosestState::new(nodes, tris, ray)?;
    loop {
        if let Some(hit) = state.step(test) {
            return hit;
        }
    }
}

/// Whether anything is hit in `[tmin, tmax]`; stops at the first hit found.
#[inline(always)]
pub(crate) fn any_hit<N: NodeTest>(
    test: N,
    nodes: &[CwBvhNode],
    tris: &TriangleSoA,
    ray: &Ray,
) -> bool {
    let Some(mut state) = AnyState::new(nodes, tris, ray) else {
        return false;
    };
    loop {
        if let Some(hit) = state.step(test) {
            return hit;
        }
    }
}

#[cfg(test)]
mod tests;
