//! Conversion of obvhs's compressed wide BVH into Radiant's traversal layout ([`Node8`]): the
//! same tree (obvhs's SAH-driven collapse of its binary tree, Ylitie et al. 2017), with exact f32
//! child boxes instead of 8-bit quantised ones and each leaf's triangles inside one block.

use glam::Vec3;
use obvhs::cwbvh::CwBvh;

use crate::BuildError;
use crate::node::{Child, Node8, WIDTH};
use crate::soa::BLOCK;

/// The converted tree.
pub(crate) struct Flat {
    /// Nodes; the root is node 0, every child after its parent.
    pub nodes: Vec<Node8>,
    /// Caller triangle id per slot in leaf order, `u32::MAX` for padding slots.
    pub order: Vec<u32>,
    /// Depth in nodes.
    pub depth: usize,
}

/// Padding slot marker in [`Flat::order`].
pub(crate) const HOLE: u32 = u32::MAX;

/// Converts `cw`, built over the triangles `kept` (caller ids) of the mesh `positions` /
/// `indices`, whose vertices are all finite.
///
/// Leaves keep obvhs's node order, so the triangles of one node's leaves stay together: in one
/// block when they fit in eight slots (starting a new block if the current one has too little
/// room), and otherwise with each leaf inside one block (a leaf that would cross a block
/// boundary starts a new block). The slots skipped are holes. Child boxes are recomputed bottom-up from the vertices: exact, and never larger
/// than obvhs's quantised ones except for pre-split presets, whose leaf boxes cover only part
/// of a triangle (there the whole triangle's box is used, which is conservative). Every box is
/// then widened by one ulp per side (see below).
///
/// Panics if obvhs's tree refers out of bounds or stores a child before its parent: a bug in
/// obvhs, not bad input.
pub(crate) fn flatten(
    cw: &CwBvh,
    kept: &[u32],
    positions: &[Vec3],
    indices: &[[u32; 3]],
) -> Result<Flat, BuildError> {
    let n = cw.nodes.len();
    let mut nodes = vec![Node8::EMPTY; n];
    let mut order: Vec<u32> = Vec::with_capacity(cw.primitive_indices.len() * 5 / 4);
    let mut depth = vec![0usize; n];
    if n > 0 {
        depth[0] = 1;
    }
    for (i, node) in cw.nodes.iter().enumerate() {
        // All of a node's leaves in one block when they fit: they are then tested together.
        let total: usize = (0..WIDTH)
            .filter(|&s| node.is_leaf(s) && !node.is_child_empty(s))
            .map(|s| node.child_primitives(s).1 as usize)
            .sum();
        if total <= BLOCK && order.len() % BLOCK + total > BLOCK {
            order.resize(order.len().next_multiple_of(BLOCK), HOLE);
        }
        for slot in 0..WIDTH {
            if node.is_child_empty(slot) {
                continue;
            }
            let child = if node.is_leaf(slot) {
                let (start, count) = node.child_primitives(slot);
                let (start, count) = (start as usize, count as usize);
                assert!(start + count <= cw.primitive_indices.len() && count >= 1);
                if order.len() % BLOCK + count > BLOCK {
                    order.resize(order.len().next_multiple_of(BLOCK), HOLE);
                }
                let first = order.len();
                if first + count > Child::MAX_SLOTS {
                    return Err(BuildError::TooManyTriangles {
                        count: indices.len(),
                    });
                }
                order.extend(
                    cw.primitive_indices[start..start + count]
                        .iter()
                        .map(|&p| kept[p as usize]),
                );
                nodes[i].leaf_lanes |= 1 << slot;
                Child::leaf(first, count)
            } else {
                let c = node.child_node_index(slot) as usize;
                assert!(c > i && c < n, "child {c} of node {i} out of order");
                depth[c] = depth[i] + 1;
                c as u32
            };
            nodes[i].children[slot] = child;
        }
    }
    order.resize(order.len().next_multiple_of(BLOCK), HOLE);
    // Children come after parents, so a reverse pass sees every child's box before its parent.
    for i in (0..n).rev() {
        for slot in 0..WIDTH {
            if cw.nodes[i].is_child_empty(slot) {
                continue;
            }
            let c = nodes[i].children[slot];
            let (lo, hi) = if Child::is_leaf(c) {
                let (block, mask) = Child::slots(c);
                leaf_box(&order, block, mask, positions, indices)
            } else {
                node_box(&nodes[c as usize])
            };
            // One ulp outward: a ray running exactly in a face plane with a zero (or tiny)
            // direction component is tilted by the box test's direction clamp and would leave
            // an exact box at t = 0. The margin costs nothing and keeps such rays inside.
            for k in 0..3 {
                nodes[i].bounds[2 * k][slot] = lo[k].next_down();
                nodes[i].bounds[2 * k + 1][slot] = hi[k].next_up();
            }
        }
    }
    Ok(Flat {
        nodes,
        order,
        depth: depth.into_iter().max().unwrap_or(0),
    })
}

/// The box of a leaf's triangles.
fn leaf_box(
    order: &[u32],
    block: usize,
    mut mask: u32,
    positions: &[Vec3],
    indices: &[[u32; 3]],
) -> (Vec3, Vec3) {
    let (mut lo, mut hi) = (Vec3::INFINITY, Vec3::NEG_INFINITY);
    while mask != 0 {
        let slot = block * BLOCK + mask.trailing_zeros() as usize;
        mask &= mask - 1;
        for &v in &indices[order[slot] as usize] {
            lo = lo.min(positions[v as usize]);
            hi = hi.max(positions[v as usize]);
        }
    }
    (lo, hi)
}

/// The union of a node's child boxes.
fn node_box(node: &Node8) -> (Vec3, Vec3) {
    let lo = |k: usize| {
        node.bounds[2 * k]
            .iter()
            .fold(f32::INFINITY, |m, &x| m.min(x))
    };
    let hi = |k: usize| {
        node.bounds[2 * k + 1]
            .iter()
            .fold(f32::NEG_INFINITY, |m, &x| m.max(x))
    };
    (
        Vec3::new(lo(0), lo(1), lo(2)),
        Vec3::new(hi(0), hi(1), hi(2)),
    )
}
