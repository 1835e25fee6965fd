//! The two queries' traversal loops, generic over the kernel.

use super::stack::Stack;
use super::{Best, BoxRay, NodeTest, TriQuery};
use crate::node::{Child, Node8};
use crate::soa::{Block, TriangleSoA};
use crate::{Hit, Ray};

/// The root node's index.
const ROOT: u32 = 0;

/// The hit leaves of a node, merged per block: a node's leaves occupy increasing slots, so
/// leaves in the same block are consecutive and merge into one lane mask. (An iterator rather
/// than a closure, so that the kernels' calls stay in the `#[target_feature]` function.)
struct LeafGroups<'a> {
    node: &'a Node8,
    leaves: u32,
}

impl Iterator for LeafGroups<'_> {
    /// A block and the lanes to test in it.
    type Item = (usize, u32);

    #[inline(always)]
    fn next(&mut self) -> Option<(usize, u32)> {
        if self.leaves == 0 {
            return None;
        }
        let child = |l: u32| self.node.children[l.trailing_zeros() as usize];
        let (block, mut lanes) = Child::slots(child(self.leaves));
        self.leaves &= self.leaves - 1;
        while self.leaves != 0 {
            let (b, l) = Child::slots(child(self.leaves));
            if b != block {
                break;
            }
            lanes |= l;
            self.leaves &= self.leaves - 1;
        }
        Some((block, lanes))
    }
}

/// Closest hit. Among hits at exactly the same `t` the smallest caller triangle id wins, so the
/// answer does not depend on the tree or on the order triangles are tested in.
///
/// At each node the hit leaves are tested at once, then the walk descends into the nearest
/// hit inner child (prefetching the nodes of all of them); the stack is popped (skipping
/// entries farther than the closest hit so far) when no inner child is hit.
#[inline(always)]
pub(crate) fn closest_hit<N: NodeTest>(
    test: N,
    nodes: &[Node8],
    tris: &TriangleSoA,
    ray: &Ray,
) -> Option<Hit> {
    if !ray.is_valid() || nodes.is_empty() {
        return None;
    }
    let bray = BoxRay::new(ray);
    let query = || TriQuery::new(tris, ray);
    if bray.tmin >= 0.0 {
        closest_walk::<N, true>(test, nodes, tris.blocks(), ray.tmax, &bray, query)
    } else {
        closest_walk::<N, false>(test, nodes, tris.blocks(), ray.tmax, &bray, query)
    }
}

/// The node at index `cur`, unchecked.
///
/// # Safety
/// `cur < nodes.len()`.
#[inline(always)]
unsafe fn node_at(nodes: &[Node8], cur: u32) -> &Node8 {
    debug_assert!((cur as usize) < nodes.len());
    // SAFETY: the caller's contract. (The bounds check was a compare and branch per visit.)
    unsafe { nodes.get_unchecked(cur as usize) }
}

/// Walks from the root until a node with a hit leaf is reached, for a valid ray over a
/// non-empty tree: returns that node and its hit mask (with `dist` its children's entry
/// distances), or `None` if the walk ends first. It visits the nodes the full walk would
/// visit, in the same order, as long as no leaf is hit (with `tmax` unchanged, since nothing
/// has been hit); `SORTED` picks [`Stack::descend`] (closest hit) or
/// [`Stack::descend_unsorted`] (any hit), and pops are [`Stack::pop_within`]`(tmax)` or
/// [`Stack::pop`] to match.
///
/// Split off so that the triangle test's per-ray constants ([`TriQuery`]: the watertight
/// axis choice, shear and their eight-lane broadcasts) are computed only by rays that reach
/// a leaf: many rays, most incoherent and shadow rays among them, never do.
#[inline(always)]
fn to_first_leaf<'n, N: NodeTest, const NONNEG: bool, const SORTED: bool>(
    test: N,
    nodes: &'n [Node8],
    blocks: &[Block],
    bray: &BoxRay,
    tmax: f32,
    stack: &mut Stack,
    dist: &mut [f32; 8],
) -> Option<(&'n Node8, u32)> {
    let mut cur = ROOT;
    loop {
        // SAFETY: `cur` is the root of a non-empty tree or a child reference read from a node,
        // and every inner child index is below `nodes.len()` (`flatten` pushes a node before
        // it stores its index; `Bvh`'s invariant).
        let node = unsafe { node_at(nodes, cur) };
        let mask = test.hits::<NONNEG>(node, bray, tmax, dist);
        if mask & node.leaf_lanes != 0 {
            return Some((node, mask));
        }
        if mask != 0 {
            cur = if SORTED {
                stack.descend(nodes, blocks, node, mask, dist)
            } else {
                stack.descend_unsorted(nodes, blocks, node, mask)
            };
            continue;
        }
        cur = if SORTED {
            stack.pop_within(tmax)?
        } else {
            stack.pop()?
        };
    }
}

/// [`closest_hit`]'s walk for a valid ray over a non-empty tree; `NONNEG` when the box test's
/// `tmin` is at least 0 (see [`NodeTest::hits`]). [`to_first_leaf`], then the loop that also
/// tests leaves, entered at the node where the first walk stopped.
#[inline(always)]
pub(super) fn closest_walk<'t, N: NodeTest, const NONNEG: bool>(
    test: N,
    nodes: &[Node8],
    blocks: &[Block],
    ray_tmax: f32,
    bray: &BoxRay,
    query: impl FnOnce() -> TriQuery<'t>,
) -> Option<Hit> {
    let mut best = Best::new(ray_tmax);
    let mut tmax = best.t * bray.t_scale;
    let mut stack = Stack::new();
    let mut dist = [0f32; 8];
    let (mut node, mut mask) =
        to_first_leaf::<N, NONNEG, true>(test, nodes, blocks, bray, tmax, &mut stack, &mut dist)?;
    let q = query();
    loop {
        let leaves = mask & node.leaf_lanes;
        if leaves != 0 {
            for (block, lanes) in (LeafGroups { node, leaves }) {
                test.closest_in(&q, block, lanes, &mut best);
            }
            tmax = best.t * bray.t_scale;
        }
        let inner = mask & !node.leaf_lanes;
        let cur = if inner != 0 {
            stack.descend(nodes, blocks, node, inner, &dist)
        } else {
            match stack.pop_within(tmax) {
                Some(next) => next,
                None => return best.hit(),
            }
        };
        // SAFETY: as in `to_first_leaf`: a child index read from a node.
        node = unsafe { node_at(nodes, cur) };
        mask = test.hits::<NONNEG>(node, bray, tmax, &mut dist);
    }
}

/// Whether anything is hit in `[tmin, tmax]`; stops at the first hit found.
#[inline(always)]
pub(crate) fn any_hit<N: NodeTest>(
    test: N,
    nodes: &[Node8],
    tris: &TriangleSoA,
    ray: &Ray,
) -> bool {
    if !ray.is_valid() || nodes.is_empty() {
        return false;
    }
    let bray = BoxRay::new(ray);
    let query = || TriQuery::new(tris, ray);
    if bray.tmin >= 0.0 {
        any_walk::<N, true>(test, nodes, tris.blocks(), ray.tmax, &bray, query)
    } else {
        any_walk::<N, false>(test, nodes, tris.blocks(), ray.tmax, &bray, query)
    }
}

/// [`any_hit`]'s walk for a valid ray over a non-empty tree; `NONNEG` as in [`closest_walk`],
/// and like it split at the first hit leaf ([`to_first_leaf`]).
#[inline(always)]
pub(super) fn any_walk<'t, N: NodeTest, const NONNEG: bool>(
    test: N,
    nodes: &[Node8],
    blocks: &[Block],
    ray_tmax: f32,
    bray: &BoxRay,
    query: impl FnOnce() -> TriQuery<'t>,
) -> bool {
    let tmax = ray_tmax * bray.t_scale;
    let mut stack = Stack::new();
    let mut dist = [0f32; 8];
    let Some((mut node, mut mask)) =
        to_first_leaf::<N, NONNEG, false>(test, nodes, blocks, bray, tmax, &mut stack, &mut dist)
    else {
        return false;
    };
    let q = query();
    loop {
        let leaves = mask & node.leaf_lanes;
        for (block, lanes) in (LeafGroups { node, leaves }) {
            if test.any_in(&q, block, lanes, ray_tmax) {
                return true;
            }
        }
        let inner = mask & !node.leaf_lanes;
        let cur = if inner != 0 {
            stack.descend_unsorted(nodes, blocks, node, inner)
        } else {
            match stack.pop() {
                Some(next) => next,
                None => return false,
            }
        };
        // SAFETY: as in `to_first_leaf`: a child index read from a node.
        node = unsafe { node_at(nodes, cur) };
        mask = test.hits::<NONNEG>(node, bray, tmax, &mut dist);
    }
}
