//! One ray's traversal as a resumable state machine: [`Walker::step`] visits one node, and the
//! queries run it to the end. (Interleaving several rays' steps on one thread was measured and
//! gave no speed-up on the bench machine, so the batch queries trace ray after ray.)
//!
//! The walk follows Ylitie et al. 2017, algorithm 1: the stack holds *node groups* (a base
//! index plus a bit per hit child, ordered near to far by the ray octant), and the triangles of
//! a node's hit leaves form a *triangle group* handed back right after the node test.

use std::mem::MaybeUninit;

use obvhs::cwbvh::node::CwBvhNode;

use super::{Best, MAX_DEPTH, NodeRay, NodeTest, TriQuery};
use crate::soa::TriangleSoA;
use crate::{Hit, Ray};

/// A node group or a triangle group: `bits` flags members relative to `base`.
#[derive(Clone, Copy, Default)]
struct Group {
    base: u32,
    bits: u32,
}

/// Bits 24..32 of a group flag child nodes; bits 0..24 of a node's hit mask flag triangles.
const NODE_BITS: u32 = 0xff00_0000;

/// What one step found.
pub(crate) enum Step {
    /// A node was visited; nothing to test yet.
    Node,
    /// Test slots `base + i` for the set bits `i` of `bits`.
    Triangles(usize, u32),
    /// The traversal is over.
    Done,
}

/// Traversal state of one ray.
///
/// Invariants: `stack[..depth]` is initialised and holds node groups with at least one node
/// bit (entries above `depth` may be uninitialised: a ray usually needs only a few, and
/// zeroing all of them cost measurable time per ray on small scenes); `depth` never exceeds
/// the tree depth, which the build keeps at most [`MAX_DEPTH`].
pub(crate) struct Walker<'a> {
    nodes: &'a [CwBvhNode],
    ray: NodeRay,
    stack: [MaybeUninit<Group>; MAX_DEPTH],
    depth: usize,
    group: Group,
    /// The current `tmax` in ray units (shrinks with closest hits).
    pub tmax: f32,
}

impl<'a> Walker<'a> {
    /// Starts at the root, reached as child "slot 7 ^ octant" of a virtual parent with no
    /// internal bits; an empty tree has nothing to visit.
    #[inline(always)]
    pub fn new(nodes: &'a [CwBvhNode], ray: &Ray) -> Self {
        let bits = if nodes.is_empty() { 0 } else { 0x8000_0000 };
        Self {
            nodes,
            ray: NodeRay::new(ray),
            stack: [MaybeUninit::uninit(); MAX_DEPTH],
            depth: 0,
            group: Group { base: 0, bits },
            tmax: ray.tmax,
        }
    }

    /// Visits the next node, near to far.
    #[inline(always)]
    pub fn step<N: NodeTest>(&mut self, test: N) -> Step {
        if self.group.bits & NODE_BITS == 0 {
            if self.depth == 0 {
                return Step::Done;
            }
            self.depth -= 1;
            // SAFETY: entries below the old depth were written by the push below (invariant).
            self.group = unsafe { self.stack[self.depth].assume_init() };
        }
        let bit = 31 - self.group.bits.leading_zeros();
        self.group.bits &= !(1 << bit);
        // The low byte of a node group is its parent's imask: count the internal children
        // stored before this slot to find the child's index.
        let slot = (bit - 24) ^ self.ray.oct_inv;
        let rank = (self.group.bits & !(u32::MAX << slot)).count_ones();
        let node = &self.nodes[(self.group.base + rank) as usize];
        if self.group.bits & NODE_BITS != 0 {
            self.stack[self.depth] = MaybeUninit::new(self.group);
            self.depth += 1;
        }
        let hits = test.hits(node, &self.ray, self.tmax * self.ray.t_scale);
        self.group = Group {
            base: node.child_base_idx,
            bits: (hits & NODE_BITS) | node.imask as u32,
        };
        match hits & !NODE_BITS {
            0 => Step::Node,
            triangles => Step::Triangles(node.primitive_base_idx as usize, triangles),
        }
    }
}

/// A closest-hit query in progress.
pub(crate) struct ClosestState<'a> {
    walker: Walker<'a>,
    query: TriQuery<'a>,
    best: Best,
}

impl<'a> ClosestState<'a> {
    /// `None` for an invalid ray (which hits nothing).
    #[inline(always)]
    pub fn new(nodes: &'a [CwBvhNode], tris: &'a TriangleSoA, ray: &Ray) -> Option<Self> {
        ray.is_valid().then(|| Self {
            walker: Walker::new(nodes, ray),
            query: TriQuery::new(tris, ray),
            best: Best::new(ray.tmax),
        })
    }

    /// One node and its triangle group; `Some(answer)` once the traversal is over.
    #[inline(always)]
    pub fn step<N: NodeTest>(&mut self, test: N) -> Option<Option<Hit>> {
        match self.walker.step(test) {
            Step::Node => None,
            Step::Triangles(base, bits) => {
                test.closest_in(&self.query, base, bits, &mut self.best);
                self.walker.tmax = self.best.t;
                None
            }
            Step::Done => Some(self.best.hit()),
        }
    }
}

/// An any-hit query in progress.
pub(crate) struct AnyState<'a> {
    walker: Walker<'a>,
    query: TriQuery<'a>,
}

impl<'a> AnyState<'a> {
    /// `None` for an invalid ray (which hits nothing).
    #[inline(always)]
    pub fn new(nodes: &'a [CwBvhNode], tris: &'a TriangleSoA, ray: &Ray) -> Option<Self> {
        ray.is_valid().then(|| Self {
            walker: Walker::new(nodes, ray),
            query: TriQuery::new(tris, ray),
        })
    }

    /// One node and its triangle group; `Some(answer)` once the answer is known.
    #[inline(always)]
    pub fn step<N: NodeTest>(&mut self, test: N) -> Option<bool> {
        match self.walker.step(test) {
            Step::Node => None,
            Step::Triangles(base, bits) => test
                .any_in(&self.query, base, bits, self.walker.tmax)
                .then_some(true),
            Step::Done => Some(false),
        }
    }
}
