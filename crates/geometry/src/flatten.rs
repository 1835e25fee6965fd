//! Conversion of obvhs's binary BVH into Radiant's traversal layout ([`Node8`]): an 8-wide
//! collapse that opens the child with the largest surface area until a node has eight children
//! (as Embree's wide builders do, Wald et al. 2014), leaves of up to eight triangles (one block,
//! one 8-wide test), exact f32 child boxes and each leaf's triangles inside one block.

use glam::Vec3;
use obvhs::bvh2::Bvh2;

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

/// Subtrees with at most this many triangles become one leaf: one 8-wide triangle test costs
/// about as much as one node test, and less than a node test plus the tests of its leaves.
pub(crate) const MAX_LEAF: usize = 8;

/// Converts `bvh`, built over the triangles `kept` (caller ids) of the mesh `positions` /
/// `indices`, whose vertices are all finite.
///
/// Every subtree with at most [`MAX_LEAF`] triangle references becomes one leaf with all of
/// them. Each kept node takes as children the two of its binary node, then repeatedly replaces
/// the child with the largest surface area that is not a leaf by that child's two children,
/// until it has eight ([`wide_children`]). The kept nodes are numbered as a depth-first walk
/// allocates them (the children of a node in one contiguous run), so children come after
/// parents. A node's leaves take increasing slots: in one block when they fit in eight slots
/// (starting a new block if the current one has too little room), and otherwise with each leaf
/// inside one block (a leaf that would cross a block boundary starts a new block); the slots
/// skipped are holes.
///
/// Child boxes are recomputed bottom-up from the vertices: exact, and never larger than obvhs's
/// except for pre-split presets, whose leaf boxes cover only part of a triangle (there the
/// whole triangle's box is used, which is conservative). Every box is then widened by one ulp
/// per side (see below).
///
/// Panics if obvhs's tree refers out of bounds or has a leaf of more than [`MAX_LEAF`]
/// references (its PLOC builder makes leaves of one): a bug in obvhs, not bad input.
pub(crate) fn flatten(
    bvh: &Bvh2,
    kept: &[u32],
    positions: &[Vec3],
    indices: &[[u32; 3]],
) -> Result<Flat, BuildError> {
    if bvh.nodes.is_empty() {
        return Ok(Flat {
            nodes: Vec::new(),
            order: Vec::new(),
            depth: 0,
        });
    }
    let counts = subtree_counts(bvh);
    let mut nodes: Vec<Node8> = vec![Node8::EMPTY];
    let mut source: Vec<usize> = vec![0];
    let mut depth = vec![1usize];
    let mut used = vec![0usize];
    let mut order: Vec<u32> = Vec::with_capacity(bvh.primitive_indices.len() * 5 / 4);
    let mut leaf = Vec::with_capacity(MAX_LEAF);
    // Nodes are handled depth first (the first child next), each allocating its inner
    // children as one contiguous run: a subtree's nodes, and the blocks of its leaves (allocated
    // as its nodes are handled), then lie together in memory, as in a depth-first build.
    let mut todo: Vec<usize> = vec![0];
    let mut children = Vec::with_capacity(WIDTH);
    while let Some(i) = todo.pop() {
        children.clear();
        let lanes = wide_children(bvh, &counts, source[i]);
        used[i] = lanes.len();
        let is_leaf = |c: usize| counts[c] <= MAX_LEAF;
        let total: usize = lanes
            .iter()
            .filter(|&&c| is_leaf(c))
            .map(|&c| counts[c])
            .sum();
        // All of a node's leaves in one block when they fit: they are then tested together.
        if total <= BLOCK && order.len() % BLOCK + total > BLOCK {
            order.resize(order.len().next_multiple_of(BLOCK), HOLE);
        }
        for (slot, &c) in lanes.iter().enumerate() {
            let child = if is_leaf(c) {
                leaf.clear();
                gather(bvh, c, kept, &mut leaf);
                leaf.sort_unstable();
                leaf.dedup();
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
                source.push(c);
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
    // Children come after parents, so a reverse pass sees every child's box before its parent.
    for i in (0..nodes.len()).rev() {
        for slot in 0..used[i] {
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
                nodes[i].bounds[2 * k][slot] = normal_down(lo[k].next_down());
                nodes[i].bounds[2 * k + 1][slot] = normal_up(hi[k].next_up());
            }
        }
    }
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

/// The binary nodes that become the lanes of the wide node made from binary node `n`: `n`
/// itself if it is a leaf (a tree of one leaf), else its two children, then while there are
/// fewer than eight, the one with the largest surface area among those with more than
/// [`MAX_LEAF`] references below them replaced by its two children (in place, so lanes keep
/// the binary tree's left-to-right order).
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
        |n: &obvhs::bvh2::node::Bvh2Node, count: usize| count > MAX_LEAF && !n.is_leaf(),
        |n: &obvhs::bvh2::node::Bvh2Node, _: usize| !n.is_leaf(),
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

/// `x`, or when it is subnormal the next value below it that is not: `-f32::MIN_POSITIVE` or 0.
/// (One ulp below a coordinate of exactly 0 is the smallest subnormal; box planes there made
/// every node test that read them take the CPU's slow subnormal path: on an Intel Xeon the
/// 1M-triangle terrain's primary rays, whose grid has vertices at 0, traced at half speed
/// unless subnormals were flushed to zero.)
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

/// Appends the caller ids of every triangle below binary node `n`.
fn gather(bvh: &Bvh2, n: usize, kept: &[u32], out: &mut Vec<u32>) {
    let mut todo = vec![n];
    while let Some(n) = todo.pop() {
        let node = &bvh.nodes[n];
        if node.is_leaf() {
            let start = node.first_index as usize;
            let refs = &bvh.primitive_indices[start..start + node.prim_count as usize];
            out.extend(refs.iter().map(|&p| kept[p as usize]));
        } else {
            let first = node.first_index as usize;
            todo.extend([first + 1, first]);
        }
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

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use crate::node::{Child, WIDTH};
    use crate::soa::BLOCK;
    use crate::testing::{Rng, random_mesh};
    use crate::triangle::is_degenerate;
    use crate::{BuildPreset, Bvh};

    #[test]
    fn box_planes_are_never_subnormal() {
        // A grid through the origin: one ulp outward from its zero coordinates is subnormal.
        let n = 40;
        let positions: Vec<Vec3> = (0..n * n)
            .map(|i| Vec3::new((i % n) as f32 - 20.0, 0.0, (i / n) as f32 - 20.0))
            .collect();
        let indices: Vec<[u32; 3]> = (0..(n - 1) * (n - 1))
            .flat_map(|c| {
                let (x, z) = ((c % (n - 1)) as u32, (c / (n - 1)) as u32);
                let v = |dx: u32, dz: u32| (z + dz) * n as u32 + x + dx;
                [[v(0, 0), v(0, 1), v(1, 0)], [v(1, 0), v(0, 1), v(1, 1)]]
            })
            .collect();
        let bvh = Bvh::build(&positions, &indices, BuildPreset::Medium).unwrap();
        assert!(bvh.nodes.len() > 10);
        for node in &bvh.nodes {
            for row in &node.bounds {
                assert!(row.iter().all(|b| !b.is_subnormal()), "{row:?}");
            }
        }
        // The widening still moves the zero heights outward, on every non-empty lane.
        for node in &bvh.nodes {
            for (&lo, &hi) in node.bounds[2].iter().zip(&node.bounds[3]) {
                assert!(lo == f32::INFINITY || (lo < 0.0 && hi > 0.0), "{lo} {hi}");
            }
        }
    }

    #[test]
    fn converted_tree_keeps_its_invariants() {
        let mut rng = Rng::new(5);
        let mesh = random_mesh(&mut rng, 3000, 1.0, Vec3::ZERO);
        for preset in BuildPreset::ALL {
            let bvh = Bvh::build(&mesh.positions, &mesh.indices, preset).unwrap();
            let tris = bvh.triangles();
            let mut seen = vec![false; mesh.indices.len()];
            for (i, node) in bvh.nodes.iter().enumerate() {
                for lane in 0..WIDTH {
                    let lo = |k: usize| node.bounds[2 * k][lane];
                    let hi = |k: usize| node.bounds[2 * k + 1][lane];
                    let c = node.children[lane];
                    if lo(0) == f32::INFINITY {
                        assert!((0..3).all(|k| lo(k) == f32::INFINITY && hi(k) == -f32::INFINITY));
                        assert_eq!(node.leaf_lanes >> lane & 1, 0, "{preset:?}: empty leaf");
                        continue;
                    }
                    let inside = |p: Vec3| (0..3).all(|k| lo(k) < p[k] && p[k] < hi(k));
                    if Child::is_leaf(c) {
                        assert_eq!(node.leaf_lanes >> lane & 1, 1, "{preset:?}");
                        let (block, mut mask) = Child::slots(c);
                        assert!(
                            mask != 0 && mask < 1 << BLOCK,
                            "{preset:?}: leaf crosses a block"
                        );
                        while mask != 0 {
                            let slot = block * BLOCK + mask.trailing_zeros() as usize;
                            mask &= mask - 1;
                            let id = tris.original_id(slot) as usize;
                            seen[id] = true;
                            for &v in &mesh.indices[id] {
                                let p = mesh.positions[v as usize] * bvh.scale;
                                assert!(inside(p), "{preset:?}: vertex outside its leaf box");
                            }
                        }
                    } else {
                        assert_eq!(node.leaf_lanes >> lane & 1, 0, "{preset:?}");
                        let child = &bvh.nodes[c as usize];
                        assert!(c as usize > i, "{preset:?}: child before parent");
                        for l in 0..WIDTH {
                            for k in 0..3 {
                                let (clo, chi) =
                                    (child.bounds[2 * k][l], child.bounds[2 * k + 1][l]);
                                assert!(clo == f32::INFINITY || (lo(k) < clo && chi < hi(k)));
                            }
                        }
                    }
                }
            }
            for (id, &s) in seen.iter().enumerate() {
                let [a, b, c] = mesh.triangle(id);
                // Degenerate triangles are left out of the tree by design.
                assert!(
                    s || is_degenerate(a, b, c),
                    "{preset:?}: triangle {id} is in no leaf"
                );
            }
        }
    }
}
