//! The traversal stack: children still to visit, nearest on top.

use std::mem::MaybeUninit;

use super::MAX_DEPTH;
use super::prefetch::{prefetch_child_block, prefetch_node};
use crate::node::Node8;
use crate::soa::Block;

/// A child reference (`Child` encoding) and its box's entry distance in box-test units.
#[derive(Clone, Copy)]
struct Entry {
    child: u32,
    dist: f32,
}

/// Capacity: the entries on the stack are unvisited siblings of the nodes on the path from the
/// root to the current node, at most seven per level, and the build keeps the tree at most
/// [`MAX_DEPTH`] levels deep.
const CAPACITY: usize = 7 * MAX_DEPTH;

/// Children still to visit.
///
/// Invariants: `entries[..len]` is initialised (entries above `len` may not be: a ray usually
/// needs only a few, and zeroing all of them would cost time per ray); `len <= CAPACITY`
/// (see [`CAPACITY`]); the entries pushed by one [`Stack::descend`] are sorted far to near.
pub(crate) struct Stack {
    entries: [MaybeUninit<Entry>; CAPACITY],
    len: usize,
}

impl Stack {
    /// An empty stack.
    #[inline(always)]
    pub fn new() -> Self {
        Self {
            // An array of `MaybeUninit` needs no initialisation (this is the pattern the
            // `MaybeUninit` documentation gives); `[MaybeUninit::uninit(); N]` was measured
            // to compile to a memset of the whole array.
            // SAFETY: `MaybeUninit<[MaybeUninit<Entry>; N]>::assume_init` is sound because every
            // bit pattern, including uninitialised ones, is a valid `[MaybeUninit<Entry>; N]`.
            entries: unsafe { MaybeUninit::uninit().assume_init() },
            len: 0,
        }
    }

    /// Entry `i`.
    ///
    /// # Safety
    /// `entries[i]` was written and `i < CAPACITY`.
    #[inline(always)]
    unsafe fn read(&self, i: usize) -> Entry {
        debug_assert!(i < CAPACITY);
        // SAFETY: the caller's contract.
        unsafe { self.entries.get_unchecked(i).assume_init() }
    }

    /// Writes entry `i <= len` (unchecked: the bounds checks of the stack's accesses were a
    /// measurable part of a node visit).
    #[inline(always)]
    fn set(&mut self, i: usize, e: Entry) {
        debug_assert!(i < CAPACITY);
        // SAFETY: callers pass `i <= len`, and a push never takes `len` past `CAPACITY`: the
        // entries are unvisited siblings of the path to the current node, at most seven per
        // level of a tree at most `MAX_DEPTH` deep (`Bvh`'s invariant), so `i < CAPACITY`.
        unsafe { self.entries.get_unchecked_mut(i).write(e) };
    }

    /// Given the hit mask (`mask != 0`) and entry distances of `node`'s children, returns the
    /// nearest hit child and pushes the others, sorted so that the nearer ones are popped
    /// first. Equal distances keep lane order, so the order depends only on the distances'
    /// bits, which every kernel computes identically. Every hit child's node (in `nodes`) is
    /// prefetched.
    #[inline(always)]
    pub fn descend(
        &mut self,
        nodes: &[Node8],
        blocks: &[Block],
        node: &Node8,
        mut mask: u32,
        dist: &[f32; 8],
    ) -> u32 {
        debug_assert!(mask != 0);
        let first = mask.trailing_zeros() as usize;
        mask &= mask - 1;
        prefetch_node(nodes, node.children[first]);
        prefetch_child_block(blocks, node, first);
        if mask == 0 {
            return node.children[first];
        }
        let base = self.len;
        let mut len = base;
        self.set(
            len,
            Entry {
                child: node.children[first],
                dist: dist[first],
            },
        );
        len += 1;
        while mask != 0 {
            let i = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            let e = Entry {
                child: node.children[i],
                dist: dist[i],
            };
            prefetch_node(nodes, e.child);
            prefetch_child_block(blocks, node, i);
            // Insertion: entries nearer than `e` move up one place. (`len` is a local so that
            // it stays in a register; `self.len` is written once below.)
            let mut j = len;
            while j > base {
                // SAFETY: `base <= j - 1 < len`: written by this call.
                let below = unsafe { self.read(j - 1) };
                if below.dist < e.dist {
                    self.set(j, below);
                    j -= 1;
                } else {
                    break;
                }
            }
            self.set(j, e);
            len += 1;
        }
        self.len = len - 1;
        self.just_popped().child
    }

    /// Like [`Stack::descend`] but without sorting: returns the hit child in the lowest lane
    /// and pushes the others in lane order. For any-hit queries, where every overlapping box
    /// must be visited unless a hit ends the walk, the order only changes how soon a hit is
    /// found. Every hit child's node (in `nodes`) is prefetched.
    #[inline(always)]
    pub fn descend_unsorted(
        &mut self,
        nodes: &[Node8],
        blocks: &[Block],
        node: &Node8,
        mut mask: u32,
    ) -> u32 {
        debug_assert!(mask != 0);
        let lane = mask.trailing_zeros() as usize;
        let first = node.children[lane];
        mask &= mask - 1;
        prefetch_node(nodes, first);
        prefetch_child_block(blocks, node, lane);
        let mut len = self.len;
        while mask != 0 {
            let i = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            prefetch_node(nodes, node.children[i]);
            prefetch_child_block(blocks, node, i);
            self.set(
                len,
                Entry {
                    child: node.children[i],
                    dist: 0.0,
                },
            );
            len += 1;
        }
        self.len = len;
        first
    }

    /// Pops the nearest remaining child whose entry distance is at most `tmax`, skipping the
    /// others; `None` when the stack runs out.
    #[inline(always)]
    pub fn pop_within(&mut self, tmax: f32) -> Option<u32> {
        while self.len > 0 {
            self.len -= 1;
            let e = self.just_popped();
            if e.dist <= tmax {
                return Some(e.child);
            }
        }
        None
    }

    /// Pops the most recently pushed child; `None` when the stack is empty. (Any-hit queries:
    /// no distance test.)
    #[inline(always)]
    pub fn pop(&mut self) -> Option<u32> {
        if self.len == 0 {
            return None;
        }
        self.len -= 1;
        Some(self.just_popped().child)
    }

    /// The entry at `len`, read right after `len` was decremented.
    #[inline(always)]
    fn just_popped(&self) -> Entry {
        // SAFETY: both callers decrement `len` just before, so `entries[len]` lay below the
        // old `len <= CAPACITY` and is initialised.
        unsafe { self.entries.get_unchecked(self.len).assume_init() }
    }
}
