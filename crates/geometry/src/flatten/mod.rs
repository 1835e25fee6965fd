//! Conversion of the tree obvhs builds into Radiant's traversal layout ([`Node8`]): 8-wide
//! nodes whose lanes come from a [`WideSource`] (the collapse, [`crate::WideCollapse`]),
//! leaves of up to eight triangles (one block, one 8-wide test), exact f32 child boxes and each
//! leaf's triangles inside one block.

mod cwbvh;
mod largest_area;
#[cfg(test)]
mod tests;

pub(crate) use cwbvh::CwbvhSource;
pub(crate) use largest_area::LargestAreaSource;

use glam::Vec3;

use crate::BuildError;
use crate::node::{Child, NO_BLOCK, Node8, WIDTH};
use crate::soa::{BLOCK, HOLE};

/// The converted tree.
pub(crate) struct Flat {
    /// Nodes; the root is node 0, every child after its parent.
    pub nodes: Vec<Node8>,
    /// Caller triangle id per slot in leaf order, `u32::MAX` for padding slots.
    pub order: Vec<u32>,
    /// Depth in nodes.
    pub depth: usize,
}

/// Subtrees with at most this many triangles become one leaf: one 8-wide triangle test costs
/// about as much as one node test, and less than a node test plus the tests of its leaves.
pub(crate) const MAX_LEAF: usize = 8;

/// One lane of a wide node, as a collapse proposes it: a subtree of the source tree.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Lane<H> {
    /// The source tree's handle of the subtree.
    pub handle: H,
    /// Triangle references below it.
    pub count: usize,
    /// Whether it becomes one leaf (then `count <= MAX_LEAF`); else a wide node of its own.
    pub leaf: bool,
}

/// A tree obvhs built, seen as the collapse into wide nodes sees it.
pub(crate) trait WideSource {
    /// A subtree of the source tree.
    type Handle: Copy;
    /// The whole tree; `None` for an empty one.
    fn root(&self) -> Option<Self::Handle>;
    /// The one to eight lanes of the wide node made from subtree `h` (an inner lane's
    /// handle is then passed here in turn), in the source tree's left-to-right order.
    fn lanes(&self, h: Self::Handle, out: &mut Vec<Lane<Self::Handle>>);
    /// Appends the caller ids (through `kept`) of every triangle reference below `h`.
    fn gather(&self, h: Self::Handle, kept: &[u32], out: &mut Vec<u32>);
}

/// Converts `source`, built over the triangles `kept` (caller ids) of the mesh `positions` /
/// `indices`, whose vertices are all finite.
///
/// The nodes are numbered as a depth-first walk allocates them (the inner children of a node
/// in one contiguous run), so children come after parents and a subtree's nodes, and the
/// blocks of its leaves (allocated as its nodes are handled), lie together in memory. A node's
/// leaves take increasing slots: in one block when they fit in eight slots (starting a new
/// block if the current one has too little room), and otherwise with each leaf inside one
/// block (a leaf that would cross a block boundary starts a new block); the slots skipped are
/// holes.
///
/// Child boxes are recomputed bottom-up from the vertices: exact, and never larger than obvhs's
/// except for pre-split presets, whose leaf boxes cover only part of a triangle (there the
/// whole triangle's box is used, which is conservative). Every box is then widened by one ulp
/// per side (see below).
pub(crate) fn flatten<S: WideSource>(
    source: &S,
    kept: &[u32],
    positions: &[Vec3],
    indices: &[[u32; 3]],
) -> Result<Flat, BuildError> {
    let Some(root) = source.root() else {
        return Ok(Flat {
            nodes: Vec::new(),
            order: Vec::new(),
            depth: 0,
        });
    };
    let mut nodes: Vec<Node8> = vec![Node8::EMPTY];
    let mut handles = vec![root];
    let mut depth = vec![1usize];
    let mut used = vec![0usize];
    let mut order: Vec<u32> = Vec::with_capacity(kept.len() * 5 / 4);
    let mut leaf = Vec::with_capacity(MAX_LEAF);
    let mut lanes = Vec::with_capacity(WIDTH);
    let mut children = Vec::with_capacity(WIDTH);
    let mut todo: Vec<usize> = vec![0];
    while let Some(i) = todo.pop() {
        lanes.clear();
        children.clear();
        source.lanes(handles[i], &mut lanes);
        assert!(
            (1..=WIDTH).contains(&lanes.len()),
            "a node of {} lanes",
            lanes.len()
        );
        used[i] = lanes.len();
        let total: usize = lanes.iter().filter(|l| l.leaf).map(|l| l.count).sum();
        // All of a node's leaves in one block when they fit: they are then tested together.
        if total <= BLOCK && order.len() % BLOCK + total > BLOCK {
            order.resize(order.len().next_multiple_of(BLOCK), HOLE);
        }
        for (slot, lane) in lanes.iter().enumerate() {
            let child = if lane.leaf {
                leaf.clear();
                source.gather(lane.handle, kept, &mut leaf);
                leaf.sort_unstable();
                leaf.dedup();
                assert!(leaf.len() <= MAX_LEAF, "a leaf of {} triangles", leaf.len());
                if order.len() % BLOCK + leaf.len() > BLOCK {
                    order.resize(order.len().next_multiple_of(BLOCK), HOLE);
                }
                let first = order.len();
                if first + leaf.len() > Child::MAX_SLOTS {
                    return Err(BuildError::TooManyTriangles {
                        count: indices.len(),
                    });
                }
                order.extend_from_slice(&leaf);
                nodes[i].leaf_lanes |= 1 << slot;
                Child::leaf(first, leaf.len())
            } else {
                let index = nodes.len();
                nodes.push(Node8::EMPTY);
                handles.push(lane.handle);
                depth.push(depth[i] + 1);
                used.push(0);
                children.push(index);
                index as u32
            };
            nodes[i].children[slot] = child;
        }
        todo.extend(children.iter().rev());
    }
    order.resize(order.len().next_multiple_of(BLOCK), HOLE);
    set_boxes(&mut nodes, &used, &order, positions, indices);
    set_block_hints(&mut nodes);
    // The node count is known only now: copy into an exactly sized array, advised for huge
    // pages before it is written.
    let mut exact = Vec::with_capacity(nodes.len());
    crate::hugepage::advise(&mut exact);
    exact.extend_from_slice(&nodes);
    Ok(Flat {
        nodes: exact,
        order,
        depth: depth.into_iter().max().unwrap_or(0),
    })
}

/// Writes every node's prefetch hints ([`Node8::child_block`]): for each inner child, the
/// block of that child's first leaf lane, relative to the smallest such block of the node.
fn set_block_hints(nodes: &mut [Node8]) {
    let first_block = |n: &Node8| {
        (0..WIDTH)
            .find(|&l| n.leaf_lanes & (1 << l) != 0)
            .map(|l| Child::slots(n.children[l]).0)
    };
    for i in 0..nodes.len() {
        let mut hints = [None; WIDTH];
        for (l, hint) in hints.iter_mut().enumerate() {
            let c = nodes[i].children[l];
            if nodes[i].leaf_lanes & (1 << l) == 0 && c != 0 && !Child::is_leaf(c) {
                *hint = first_block(&nodes[c as usize]);
            }
        }
        let base = hints.iter().flatten().copied().min().unwrap_or(0);
        nodes[i].block_base = base as u32;
        for (l, hint) in hints.iter().enumerate() {
            nodes[i].child_block[l] = hint
                .and_then(|b| u16::try_from(b - base).ok())
                .filter(|&d| d != NO_BLOCK)
                .unwrap_or(NO_BLOCK);
        }
    }
}

/// Writes every used lane's box (lanes `0..used[i]` of node `i`), children before parents.
fn set_boxes(
    nodes: &mut [Node8],
    used: &[usize],
    order: &[u32],
    positions: &[Vec3],
    indices: &[[u32; 3]],
) {
    // Children come after parents, so a reverse pass sees every child's box before its parent.
    for i in (0..nodes.len()).rev() {
        for slot in 0..used[i] {
            let c = nodes[i].children[slot];
            let (lo, hi) = if Child::is_leaf(c) {
                let (block, mask) = Child::slots(c);
                leaf_box(order, block, mask, positions, indices)
            } else {
                node_box(&nodes[c as usize])
            };
            // One ulp outward: a ray running exactly in a face plane with a zero (or tiny)
            // direction component is tilted by the box test's direction clamp and would leave
            // an exact box at t = 0. The margin costs nothing and keeps such rays inside.
            for k in 0..3 {
                nodes[i].bounds[2 * k][slot] = normal_down(lo[k].next_down());
                nodes[i].bounds[2 * k + 1][slot] = normal_up(hi[k].next_up());
            }
        }
    }
}

/// `x`, or when it is subnormal the next value below it that is not: `-f32::MIN_POSITIVE` or 0.
/// (One ulp below a coordinate of exactly 0 is the smallest subnormal; box planes there made
/// every node test that read them take the CPU's slow subnormal path, which scenes with
/// vertices at 0, such as the bench's terrain grid, hit on most rays; the measured cost is in
/// docs/benchmarks-history.md.)
fn normal_down(x: f32) -> f32 {
    if x.is_subnormal() {
        if x < 0.0 { -f32::MIN_POSITIVE } else { 0.0 }
    } else {
        x
    }
}

/// `x`, or when it is subnormal the next value above it that is not: `f32::MIN_POSITIVE` or 0
/// (see [`normal_down`]).
fn normal_up(x: f32) -> f32 {
    if x.is_subnormal() {
        if x > 0.0 { f32::MIN_POSITIVE } else { 0.0 }
    } else {
        x
    }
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
