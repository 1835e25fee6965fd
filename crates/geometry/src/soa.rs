//! [`TriangleSoA`]: the triangles in BVH leaf order, as f32 columns in blocks of eight.

use glam::Vec3;

/// Slots per block: one AVX2 register of f32 lanes.
pub const BLOCK: usize = 8;

/// Padding slot marker in the flattened tree's leaf order (`crate::flatten::Flat::order`) and
/// so in the order [`TriangleSoA`] gathers.
pub(crate) const HOLE: u32 = u32::MAX;

/// Eight consecutive slots: nine 8-wide f32 columns (`p0.x, p0.y, p0.z, p1.x, …, p2.z`) and the
/// caller ids. 320 bytes, aligned to a cache line: exactly five lines.
///
/// Invariant: padding lanes hold zeros and id `u32::MAX`.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub(crate) struct Block {
    /// `coords[3 * corner + axis][lane]`.
    pub coords: [[f32; BLOCK]; 9],
    /// Caller triangle id per lane.
    pub ids: [u32; BLOCK],
}

const EMPTY: Block = Block {
    coords: [[0.0; BLOCK]; 9],
    ids: [u32::MAX; BLOCK],
};

/// Triangles reordered into BVH leaf order, in structure-of-arrays form: nine f32 columns (the
/// vertex coordinates) plus the caller's triangle id per slot. The columns are cut into blocks
/// of eight slots stored together (an "AoSoA" layout), so the triangles of one leaf, which are
/// consecutive slots, share a few adjacent cache lines instead of touching nine distant ones,
/// and eight slots load as one 8-wide register per coordinate.
///
/// Invariants:
/// - the slots of each BVH leaf are consecutive and lie in one block, so traversal reads a
///   leaf's triangles directly (no index indirection) with one 8-wide test; slots no leaf uses
///   are padding (id `u32::MAX`, zero coordinates);
/// - no occupied slot holds a degenerate triangle ([`is_degenerate`](crate::triangle::is_degenerate));
/// - a triangle may occupy several slots when the build preset splits large triangles;
/// - `blocks.len() == len / 8` (`len` is a multiple of 8).
///
/// The columns hold the vertex positions multiplied by a power of two that normalises the mesh's
/// scale (exact; [`TriangleSoA::vertex`] undoes it). Edges are not precomputed: the watertight
/// test needs each vertex relative to the ray origin (Woop et al. 2013).
#[derive(Clone, Debug)]
pub struct TriangleSoA {
    blocks: Vec<Block>,
    len: usize,
    /// The power of two the stored coordinates were multiplied by (see `Bvh::build`).
    scale: f32,
}

impl TriangleSoA {
    /// Gathers `order` (caller triangle ids in leaf order, [`HOLE`] for a padding slot) from an
    /// indexed mesh whose `positions` were multiplied by the power of two `scale`. The caller
    /// guarantees every index is in range.
    pub(crate) fn gather(
        positions: &[Vec3],
        indices: &[[u32; 3]],
        order: &[u32],
        scale: f32,
    ) -> Self {
        let mut blocks = Vec::with_capacity(order.len().div_ceil(BLOCK));
        crate::hugepage::advise(&mut blocks);
        blocks.resize(order.len().div_ceil(BLOCK), EMPTY);
        for (slot, &id) in order.iter().enumerate() {
            if id == HOLE {
                continue;
            }
            let block = &mut blocks[slot / BLOCK];
            let lane = slot % BLOCK;
            block.ids[lane] = id;
            for (corner, &vertex) in indices[id as usize].iter().enumerate() {
                let p = positions[vertex as usize];
                for axis in 0..3 {
                    block.coords[3 * corner + axis][lane] = p[axis];
                }
            }
        }
        Self {
            blocks,
            len: order.len(),
            scale,
        }
    }

    /// Number of slots, padding slots included.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there are no slots.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Vertex `corner` (0..3) of the triangle in slot `slot`, in the caller's coordinates (the
    /// origin for a padding slot).
    pub fn vertex(&self, slot: usize, corner: usize) -> Vec3 {
        assert!(slot < self.len, "slot {slot} out of range");
        let b = &self.blocks[slot / BLOCK];
        let c = |axis: usize| b.coords[3 * corner + axis][slot % BLOCK] / self.scale;
        Vec3::new(c(0), c(1), c(2))
    }

    /// The caller's triangle id in slot `slot`, `u32::MAX` for a padding slot.
    pub fn original_id(&self, slot: usize) -> u32 {
        assert!(slot < self.len, "slot {slot} out of range");
        self.blocks[slot / BLOCK].ids[slot % BLOCK]
    }

    /// The caller's triangle id of every occupied slot, in slot order.
    pub fn original_ids(&self) -> impl Iterator<Item = u32> + '_ {
        (0..self.len)
            .map(|slot| self.original_id(slot))
            .filter(|&id| id != HOLE)
    }

    /// The blocks (the last one padded).
    #[inline(always)]
    pub(crate) fn blocks(&self) -> &[Block] {
        &self.blocks
    }

    /// Heap bytes held.
    pub fn memory_bytes(&self) -> usize {
        self.blocks.capacity() * size_of::<Block>()
    }
}

/// For a ray's axis permutation `[kx, ky, kz]` (the watertight test's), the row of
/// [`Block::coords`] that holds each of the nine permuted coordinates.
#[inline(always)]
pub(crate) fn permuted_rows(axes: [usize; 3]) -> [usize; 9] {
    let [x, y, z] = axes;
    [x, y, z, 3 + x, 3 + y, 3 + z, 6 + x, 6 + y, 6 + z]
}
