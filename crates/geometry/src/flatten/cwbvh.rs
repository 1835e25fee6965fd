//! [`WideCollapse::ObvhsCwbvh`](crate::WideCollapse::ObvhsCwbvh): obvhs's compressed wide BVH
//! (its SAH-driven collapse of the binary tree, Ylitie et al. 2017), converted node for node,
//! with every inner child of at most [`MAX_LEAF`] triangles collapsed into one leaf.

use obvhs::cwbvh::CwBvh;

use super::{Lane, MAX_LEAF, WideSource};
use crate::node::WIDTH;

/// A subtree of a [`CwBvh`]: a node, or the triangle references of one leaf child.
#[derive(Clone, Copy, Debug)]
pub(crate) enum CwRef {
    /// Node index.
    Node(usize),
    /// `(start, count)` in `primitive_indices`.
    Prims(usize, usize),
}

/// obvhs's compressed wide BVH with the number of triangle references below each node.
pub(crate) struct CwbvhSource<'a> {
    cw: &'a CwBvh,
    counts: Vec<usize>,
}

impl<'a> CwbvhSource<'a> {
    /// Panics if obvhs's tree refers out of bounds or stores a child before its parent: a bug
    /// in obvhs, not bad input.
    pub fn new(cw: &'a CwBvh) -> Self {
        Self {
            cw,
            counts: subtree_counts(cw),
        }
    }
}

impl WideSource for CwbvhSource<'_> {
    type Handle = CwRef;

    fn root(&self) -> Option<CwRef> {
        (!self.cw.nodes.is_empty()).then_some(CwRef::Node(0))
    }

    /// A node's non-empty children in slot order: leaf children as leaves; inner children as
    /// leaves when at most [`MAX_LEAF`] triangles lie below them, else as wide nodes.
    fn lanes(&self, h: CwRef, out: &mut Vec<Lane<CwRef>>) {
        let CwRef::Node(n) = h else {
            unreachable!("only inner lanes are opened")
        };
        let node = &self.cw.nodes[n];
        for slot in (0..WIDTH).filter(|&s| !node.is_child_empty(s)) {
            out.push(if node.is_leaf(slot) {
                let (start, count) = node.child_primitives(slot);
                let count = count as usize;
                Lane {
                    handle: CwRef::Prims(start as usize, count),
                    count,
                    leaf: true,
                }
            } else {
                let c = node.child_node_index(slot) as usize;
                let count = self.counts[c];
                Lane {
                    handle: CwRef::Node(c),
                    count,
                    leaf: count <= MAX_LEAF,
                }
            });
        }
    }

    fn gather(&self, h: CwRef, kept: &[u32], out: &mut Vec<u32>) {
        match h {
            CwRef::Prims(start, count) => {
                let refs = &self.cw.primitive_indices[start..start + count];
                out.extend(refs.iter().map(|&p| kept[p as usize]));
            }
            CwRef::Node(n) => {
                let node = &self.cw.nodes[n];
                for slot in (0..WIDTH).filter(|&s| !node.is_child_empty(s)) {
                    let child = if node.is_leaf(slot) {
                        let (start, count) = node.child_primitives(slot);
                        CwRef::Prims(start as usize, count as usize)
                    } else {
                        CwRef::Node(node.child_node_index(slot) as usize)
                    };
                    self.gather(child, kept, out);
                }
            }
        }
    }
}

/// Number of triangle references below every node (children come after parents in obvhs's
/// order, which the assertion checks).
fn subtree_counts(cw: &CwBvh) -> Vec<usize> {
    let mut counts = vec![0usize; cw.nodes.len()];
    for i in (0..cw.nodes.len()).rev() {
        let node = &cw.nodes[i];
        counts[i] = (0..WIDTH)
            .filter(|&s| !node.is_child_empty(s))
            .map(|s| {
                if node.is_leaf(s) {
                    let (start, count) = node.child_primitives(s);
                    assert!((start + count) as usize <= cw.primitive_indices.len());
                    count as usize
                } else {
                    let c = node.child_node_index(s) as usize;
                    assert!(
                        c > i && c < cw.nodes.len(),
                        "child {c} of node {i} out of order"
                    );
                    counts[c]
                }
            })
            .sum();
    }
    counts
}
