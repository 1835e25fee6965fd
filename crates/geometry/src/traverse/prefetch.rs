//! Software prefetch of the nodes a walk will visit.

use crate::node::Node8;

/// Asks the CPU to fetch the four cache lines of node `child` while the current node's
/// leaves are tested and its children sorted: the nearest child is read right after, the others
/// when popped. Called by the stack for every hit inner child as it is handled (a separate loop
/// over the hit children mispredicted its exit about three times per ray). Measured on the
/// bench machine: about +30 % on the sphere's primary rays and +10 % on the terrain's
/// incoherent rays, nothing lost elsewhere. Prefetching does not change any result. A no-op off
/// x86-64.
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
