//! Software prefetch of the nodes a walk will visit.

use crate::node::{NO_BLOCK, Node8, WIDTH};
use crate::soa::Block;

/// Asks the CPU to fetch the four cache lines of node `child` while the current node's
/// leaves are tested and its children sorted: the nearest child is read right after, the others
/// when popped. Called by the stack for every hit inner child as it is handled (a separate loop
/// over the hit children mispredicts its exit). Prefetching does not change any result; what it
/// gained is in docs/benchmarks-history.md. A no-op off x86-64.
#[inline(always)]
pub(crate) fn prefetch_node(nodes: &[Node8], child: u32) {
    #[cfg(target_arch = "x86_64")]
    {
        use core::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};

        // Pointer arithmetic only (`wrapping_add`, never dereferenced here): a child index of a
        // hit inner lane is in bounds of `nodes` (`Node8`'s invariant), but even if it were not,
        // computing the address would be harmless.
        let p = nodes.as_ptr().wrapping_add(child as usize).cast::<i8>();
        // SAFETY: `prefetcht0` is a hint: it never faults, reads nothing into the program's
        // state and is valid for any address; SSE is part of the x86-64 baseline.
        unsafe {
            _mm_prefetch::<_MM_HINT_T0>(p);
            _mm_prefetch::<_MM_HINT_T0>(p.wrapping_add(64));
            _mm_prefetch::<_MM_HINT_T0>(p.wrapping_add(128));
            _mm_prefetch::<_MM_HINT_T0>(p.wrapping_add(192));
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = (nodes, child);
}

/// Asks the CPU to fetch the five cache lines of the triangle block holding the first leaf of
/// inner child `lane` of `node` ([`Node8::child_block`]), if the node has that hint: that child's
/// leaves are tested right after its node, and the block's lines otherwise arrive only then.
/// Prefetching does not change any result. A no-op off x86-64.
#[inline(always)]
pub(crate) fn prefetch_child_block(blocks: &[Block], node: &Node8, lane: usize) {
    #[cfg(target_arch = "x86_64")]
    {
        use core::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};

        let off = node.child_block[lane & (WIDTH - 1)];
        if off == NO_BLOCK {
            return;
        }
        // Pointer arithmetic only (`wrapping_add`, never dereferenced here): the hint names a
        // block in bounds, but prefetching any address is harmless.
        let p = blocks
            .as_ptr()
            .wrapping_add(node.block_base as usize + off as usize)
            .cast::<i8>();
        // SAFETY: `prefetcht0` is a hint: it never faults, reads nothing into the program's
        // state and is valid for any address; SSE is part of the x86-64 baseline.
        unsafe {
            _mm_prefetch::<_MM_HINT_T0>(p);
            _mm_prefetch::<_MM_HINT_T0>(p.wrapping_add(64));
            _mm_prefetch::<_MM_HINT_T0>(p.wrapping_add(128));
            _mm_prefetch::<_MM_HINT_T0>(p.wrapping_add(192));
            _mm_prefetch::<_MM_HINT_T0>(p.wrapping_add(256));
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = (blocks, node, lane);
}
