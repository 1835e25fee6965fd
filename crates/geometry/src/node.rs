//! [`Node8`]: the traversal layout of a wide BVH node, eight uncompressed f32 child boxes.

/// Children per node: one AVX2 register of f32 lanes.
pub(crate) const WIDTH: usize = 8;

/// One wide node: the boxes of its (up to) eight children as six 8-lane f32 rows, and a
/// reference per child. 224 bytes, aligned to a cache line (256 bytes with padding), so every
/// row is one aligned 32-byte load.
///
/// Invariants (established by `flatten`):
/// - `bounds[2 * axis]` holds the children's minimum coordinates on `axis` (0 = x, 1 = y,
///   2 = z) and `bounds[2 * axis + 1]` their maximum, in the build's normalised coordinates;
/// - an empty lane has minimum `+inf` and maximum `-inf` on every axis, so no ray overlaps it;
/// - a non-empty lane's box contains every triangle below that child: the min and max of the
///   f32 vertex coordinates, each moved one ulp outward (inner boxes accumulate one ulp per
///   level);
/// - `children[lane]` is a [`Child`] encoding: a node index greater than this node's index, or
///   a leaf of 1 to 8 triangle slots that lie in one block of [`TriangleSoA`](crate::TriangleSoA);
///   bit `lane` of `leaf_lanes` is set exactly for the non-empty leaf lanes;
/// - the leaves of one node occupy increasing slots, and share one block whenever their
///   triangles fit in eight slots, so traversal tests all hit leaves of a node in as few 8-wide
///   steps as possible.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub(crate) struct Node8 {
    /// `bounds[2 * axis + side][lane]`, `side` 0 for the minimum, 1 for the maximum.
    pub bounds: [[f32; WIDTH]; 6],
    /// Per lane, a [`Child`] encoding (0 for empty lanes, which are never hit).
    pub children: [u32; WIDTH],
    /// Bit `lane` is set when that lane holds a leaf.
    pub leaf_lanes: u32,
    /// Prefetch hint: the block of an inner child's first leaf is `block_base +
    /// child_block[lane]`, unless `child_block[lane]` is [`NO_BLOCK`] (a leaf or empty lane, a
    /// child without leaves, or one too far from `block_base`). Only read for prefetching.
    pub block_base: u32,
    /// See `block_base`.
    pub child_block: [u16; WIDTH],
}

/// [`Node8::child_block`] of a lane without a prefetch hint.
pub(crate) const NO_BLOCK: u16 = u16::MAX;

impl Node8 {
    /// A node with eight empty lanes.
    pub const EMPTY: Self = Self {
        bounds: [
            [f32::INFINITY; WIDTH],
            [f32::NEG_INFINITY; WIDTH],
            [f32::INFINITY; WIDTH],
            [f32::NEG_INFINITY; WIDTH],
            [f32::INFINITY; WIDTH],
            [f32::NEG_INFINITY; WIDTH],
        ],
        children: [0; WIDTH],
        leaf_lanes: 0,
        block_base: 0,
        child_block: [NO_BLOCK; WIDTH],
    };
}

/// A child reference packed in a `u32`: bit 31 clear for an inner node (the low 31 bits are its
/// index), set for a leaf, with `count - 1` in bits 28..31 and the first triangle slot in bits
/// 0..28. A leaf's slots `first..first + count` never cross a block boundary.
pub(crate) struct Child;

impl Child {
    /// Bit that marks a leaf.
    pub const LEAF: u32 = 1 << 31;
    /// Largest first slot a leaf can name (exclusive).
    pub const MAX_SLOTS: usize = 1 << 28;

    /// A leaf of `count` (1..=8) slots starting at `first` (`< MAX_SLOTS`).
    pub fn leaf(first: usize, count: usize) -> u32 {
        debug_assert!((1..=WIDTH).contains(&count) && first < Self::MAX_SLOTS);
        Self::LEAF | ((count as u32 - 1) << 28) | first as u32
    }

    /// Whether `c` is a leaf.
    #[inline(always)]
    pub fn is_leaf(c: u32) -> bool {
        c & Self::LEAF != 0
    }

    /// A leaf's block index and lane mask (bit `i` for lane `i` of that block).
    #[inline(always)]
    pub fn slots(c: u32) -> (usize, u32) {
        let first = c & (Self::MAX_SLOTS as u32 - 1);
        let count = ((c >> 28) & 7) + 1;
        let mask = ((1u32 << count) - 1) << (first % WIDTH as u32);
        ((first / WIDTH as u32) as usize, mask)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn leaf_encoding_round_trips() {
        for (first, count, block, mask) in [
            (0, 1, 0, 0b1),
            (5, 3, 0, 0b1110_0000),
            (8, 8, 1, 0xff),
            (Child::MAX_SLOTS - 1, 1, Child::MAX_SLOTS / 8 - 1, 0x80),
        ] {
            let c = Child::leaf(first, count);
            assert!(Child::is_leaf(c));
            assert_eq!(Child::slots(c), (block, mask), "{first} {count}");
        }
        assert!(!Child::is_leaf(12345));
        assert_eq!(size_of::<Node8>(), 256);
    }
}
