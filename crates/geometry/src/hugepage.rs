//! Transparent huge pages for the large traversal arrays.
//!
//! Traversal of a large mesh touches nodes and triangle blocks all over tens of megabytes; with
//! 4 KiB pages nearly every such access also misses the TLB. On Linux the arrays are therefore
//! advised (`madvise(MADV_HUGEPAGE)`) before they are first written, so the kernel can back them
//! with 2 MiB pages where transparent huge pages are enabled in `madvise` or `always` mode
//! (Embree does the same for its BVH memory). The advice changes no contents and may be
//! ignored; elsewhere this does nothing.

/// Below this many bytes the advice is not worth a system call.
const MIN_BYTES: usize = 4 << 20;

/// Advises the unused capacity of an empty `v` for huge pages (call before filling it).
pub(crate) fn advise<T>(v: &mut Vec<T>) {
    let bytes = v.capacity() * size_of::<T>();
    if bytes >= MIN_BYTES {
        advise_range(v.as_mut_ptr().cast(), bytes);
    }
}

#[cfg(target_os = "linux")]
fn advise_range(start: *mut u8, bytes: usize) {
    use std::ffi::{c_int, c_void};

    const HUGE: usize = 2 << 20;
    const MADV_HUGEPAGE: c_int = 14;
    unsafe extern "C" {
        /// POSIX `madvise` from the C library (linked by std on Linux).
        fn madvise(addr: *mut c_void, len: usize, advice: c_int) -> c_int;
    }
    let first = (start as usize).next_multiple_of(HUGE);
    let end = (start as usize + bytes) / HUGE * HUGE;
    if end > first {
        // SAFETY: `[first, end)` lies inside the allocation `[start, start + bytes)` that the
        // caller's `Vec` owns (rounded inward to 2 MiB boundaries, so page-aligned as madvise
        // requires). MADV_HUGEPAGE only changes how the kernel backs those pages, never their
        // contents or validity; a failure (e.g. THP disabled) is harmless and ignored.
        unsafe {
            madvise(first as *mut c_void, end - first, MADV_HUGEPAGE);
        }
    }
}

#[cfg(not(target_os = "linux"))]
fn advise_range(_start: *mut u8, _bytes: usize) {}
