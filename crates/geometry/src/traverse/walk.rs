//! The two queries' traversal loops, generic over the kernel.

use super::stack::Stack;
use super::{Best, BoxRay, NodeTest, TriQuery};
use crate::node::{Child, Node8};
use crate::soa::TriangleSoA;
use crate::{Hit, Ray};

/// The root node's index.
const ROOT: u32 = 0;

/// Calls `f(block, lanes)` for the hit leaves `leaves` (bits of `node.leaf_lanes`) of `node`,
/// once per block: a node's leaves occupy increasing slots, so leaves in the same block are
/// consecutive and merge into one lane mask. Returns `true` as soon as `f` does.
#[inline(always)]
fn leaf_groups(node: &Node8, mut leaves: u32, mut f: impl FnMut(usize, u32) -> bool) -> bool {
    let (mut block, mut lanes) = Child::slots(node.children[leaves.trailing_zeros() as usize]);
    leaves &= leaves - 1;
    while leaves != 0 {
        let (b, l) = Child::slots(node.children[leaves.trailing_zeros() as usize]);
        leaves &= leaves - 1;
        if b == block {
            lanes |= l;
        } else {
            if f(block, lanes) {
                return true;
            }
            (block, lanes) = (b, l);
        }
    }
    f(block, lanes)
}

/// Closest hit. Among hits at exactly the same `t` the smallest caller triangle id wins, so the
/// answer does not depend on the tree or on the order triangles are tested in.
///
/// At each node the hit leaves are tested at once, then the walk descends into the nearest
/// hit inner child; the stack is popped (skipping entries farther than the closest hit so far)
/// when no inner child is hit.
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
    let q = TriQuery::new(tris, ray);
    let mut best = Best::new(ray.tmax);
    let mut stack = Stack::new();
    let mut dist = [0f32; 8];
    let mut cur = ROOT;
    loop {
        let node = &nodes[cur as usize];
        let mask = test.hits(node, &bray, best.t * bray.t_scale, &mut dist);
        let leaves = mask & node.leaf_lanes;
        if leaves != 0 {
            leaf_groups(node, leaves, |block, lanes| {
                test.closest_in(&q, block, lanes, &mut best);
                false
            });
        }
        let inner = mask & !node.leaf_lanes;
        if inner != 0 {
            cur = stack.descend(node, inner, &dist);
            continue;
        }
        match stack.pop_within(best.t * bray.t_scale) {
            Some(next) => cur = next,
            None => return best.hit(),
        }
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
    let q = TriQuery::new(tris, ray);
    let tmax = ray.tmax * bray.t_scale;
    let mut stack = Stack::new();
    let mut dist = [0f32; 8];
    let mut cur = ROOT;
    loop {
        let node = &nodes[cur as usize];
        let mask = test.hits(node, &bray, tmax, &mut dist);
        let leaves = mask & node.leaf_lanes;
        if leaves != 0
            && leaf_groups(node, leaves, |block, lanes| {
                test.any_in(&q, block, lanes, ray.tmax)
            })
        {
            return true;
        }
        let inner = mask & !node.leaf_lanes;
        if inner != 0 {
            cur = stack.descend(node, inner, &dist);
            continue;
        }
        match stack.pop_within(f32::INFINITY) {
            Some(next) => cur = next,
            None => return false,
        }
    }
}
