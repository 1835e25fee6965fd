//! [`WideCollapse::LargestArea`](crate::WideCollapse::LargestArea): Radiant's collapse of
//! obvhs's binary tree, opening the child of largest surface area until a node has eight
//! lanes (as Embree's wide builders do, Wald et al. 2014).

use obvhs::bvh2::Bvh2;
use obvhs::bvh2::node::Bvh2Node;

use super::{Lane, MAX_LEAF, WideSource};
use crate::node::WIDTH;

/// obvhs's binary tree with the number of triangle references below each node. A handle is a
/// binary node's index.
pub(crate) struct LargestAreaSource<'a> {
    bvh: &'a Bvh2,
    counts: Vec<usize>,
}

impl<'a> LargestAreaSource<'a> {
    /// Panics if obvhs's tree refers out of bounds or has a leaf of more than [`MAX_LEAF`]
    /// references (its PLOC builder makes leaves of one): a bug in obvhs, not bad input.
    pub fn new(bvh: &'a Bvh2) -> Self {
        let counts = if bvh.nodes.is_empty() {
            Vec::new()
        } else {
            subtree_counts(bvh)
        };
        Self { bvh, counts }
    }
}

impl WideSource for LargestAreaSource<'_> {
    type Handle = usize;

    fn root(&self) -> Option<usize> {
        (!self.bvh.nodes.is_empty()).then_some(0)
    }

    /// Binary node `n` itself if it is a leaf (a tree of one leaf), else its two children,
    /// then while there are fewer than eight, the one with the largest surface area among
    /// those with more than [`MAX_LEAF`] references below them replaced by its two children
    /// (in place, so lanes keep the binary tree's left-to-right order); then, lanes left over,
    /// leaves split in two the same way.
    fn lanes(&self, n: usize, out: &mut Vec<Lane<usize>>) {
        let lane = |c: usize| Lane {
            handle: c,
            count: self.counts[c],
            leaf: self.counts[c] <= MAX_LEAF,
        };
        for c in wide_children(self.bvh, &self.counts, n) {
            out.push(lane(c));
        }
    }

    fn gather(&self, n: usize, kept: &[u32], out: &mut Vec<u32>) {
        let mut todo = vec![n];
        while let Some(n) = todo.pop() {
            let node = &self.bvh.nodes[n];
            if node.is_leaf() {
                let start = node.first_index as usize;
                let refs = &self.bvh.primitive_indices[start..start + node.prim_count as usize];
                out.extend(refs.iter().map(|&p| kept[p as usize]));
            } else {
                let first = node.first_index as usize;
                todo.extend([first + 1, first]);
            }
        }
    }
}

/// The binary nodes that become the lanes of the wide node made from binary node `n` (see
/// [`LargestAreaSource::lanes`]).
fn wide_children(bvh: &Bvh2, counts: &[usize], n: usize) -> Vec<usize> {
    let node = &bvh.nodes[n];
    if node.is_leaf() {
        return vec![n];
    }
    let first = node.first_index as usize;
    let mut lanes = vec![first, first + 1];
    // First the subtrees too large for a leaf, then (lanes left over) leaves split in two:
    // their halves take consecutive slots, usually of one block, so they are still tested in
    // one step, and each half's box can be missed on its own.
    for splittable in [
        |n: &Bvh2Node, count: usize| count > MAX_LEAF && !n.is_leaf(),
        |n: &Bvh2Node, _: usize| !n.is_leaf(),
    ] {
        while lanes.len() < WIDTH {
            let open = (0..lanes.len())
                .filter(|&l| splittable(&bvh.nodes[lanes[l]], counts[lanes[l]]))
                .max_by(|&a, &b| {
                    let area = |l: usize| bvh.nodes[lanes[l]].aabb.half_area();
                    area(a).total_cmp(&area(b))
                });
            let Some(l) = open else { break };
            let first = bvh.nodes[lanes[l]].first_index as usize;
            lanes[l] = first;
            lanes.insert(l + 1, first + 1);
        }
    }
    lanes
}

/// Number of triangle references below every binary node (iteratively: obvhs's trees can be
/// hundreds of levels deep for extreme inputs). Panics on a leaf with more than [`MAX_LEAF`]
/// references or a child out of bounds.
fn subtree_counts(bvh: &Bvh2) -> Vec<usize> {
    let mut counts = vec![0usize; bvh.nodes.len()];
    let mut preorder = Vec::with_capacity(bvh.nodes.len());
    let mut todo = vec![0usize];
    while let Some(n) = todo.pop() {
        preorder.push(n);
        let node = &bvh.nodes[n];
        if !node.is_leaf() {
            let first = node.first_index as usize;
            assert!(first + 1 < bvh.nodes.len(), "child {first} out of bounds");
            todo.extend([first, first + 1]);
        }
    }
    for &n in preorder.iter().rev() {
        let node = &bvh.nodes[n];
        counts[n] = if node.is_leaf() {
            let (start, count) = (node.first_index as usize, node.prim_count as usize);
            assert!(start + count <= bvh.primitive_indices.len());
            assert!(count <= MAX_LEAF, "a leaf of {count} references");
            count
        } else {
            let first = node.first_index as usize;
            counts[first] + counts[first + 1]
        };
    }
    counts
}
