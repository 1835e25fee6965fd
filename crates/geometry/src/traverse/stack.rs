//! The traversal stack: children still to visit, nearest on top.

use std::mem::MaybeUninit;

use super::MAX_DEPTH;
use crate::node::Node8;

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

    /// Entry `i < len`.
    #[inline(always)]
    fn get(&self, i: usize) -> Entry {
        debug_assert!(i < self.len);
        // SAFETY: callers pass `i < len`, and `entries[..len]` is initialised (invariant).
        unsafe { self.entries[i].assume_init() }
    }

    /// Given the hit mask (`mask != 0`) and entry distances of `node`'s children, returns the
    /// nearest hit child and pushes the others, sorted so that the nearer ones are popped
    /// first. Equal distances keep lane order, so the order depends only on the distances'
    /// bits, which every kernel computes identically.
    #[inline(always)]
    pub fn descend(&mut self, node: &Node8, mut mask: u32, dist: &[f32; 8]) -> u32 {
        debug_assert!(mask != 0);
        let first = mask.trailing_zeros() as usize;
        mask &= mask - 1;
        if mask == 0 {
            return node.children[first];
        }
        let base = self.len;
        self.entries[self.len] = MaybeUninit::new(Entry {
            child: node.children[first],
            dist: dist[first],
        });
        self.len += 1;
        while mask != 0 {
            let i = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            let e = Entry {
                child: node.children[i],
                dist: dist[i],
            };
            // Insertion: entries nearer than `e` move up one place.
            let mut j = self.len;
            while j > base && self.get(j - 1).dist < e.dist {
                self.entries[j] = self.entries[j - 1];
                j -= 1;
            }
            self.entries[j] = MaybeUninit::new(e);
            self.len += 1;
        }
        self.len -= 1;
        self.just_popped().child
    }

    /// Like [`Stack::descend`] but without sorting: returns the hit child in the lowest lane
    /// and pushes the others in lane order. For any-hit queries, where every overlapping box
    /// must be visited unless a hit ends the walk, the order only changes how soon a hit is
    /// found.
    #[inline(always)]
    pub fn descend_unsorted(&mut self, node: &Node8, mut mask: u32) -> u32 {
        debug_assert!(mask != 0);
        let first = node.children[mask.trailing_zeros() as usize];
        mask &= mask - 1;
        while mask != 0 {
            let i = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            self.entries[self.len] = MaybeUninit::new(Entry {
                child: node.children[i],
                dist: 0.0,
            });
            self.len += 1;
        }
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

    /// The entry at `len`, read right after `len` was decremented.
    #[inline(always)]
    fn just_popped(&self) -> Entry {
        // SAFETY: both callers decrement `len` just before, so `entries[len]` lay below the
        // old `len` and is initialised.
        unsafe { self.entries[self.len].assume_init() }
    }
}
