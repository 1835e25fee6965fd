//! Hooks from a running render back to its caller: a cancel flag, and progress and ray counters.
//!
//! A [`RenderControl`] is shared by reference between the render's workers and the caller (for
//! example a progress bar on another thread, or a SIGINT handler that sets the cancel flag).
//! Workers check the flag before starting a tile and add to the counters when a tile is done,
//! so the cost is a few atomic operations per tile, never per sample.
//!
//! Rays are counted per thread in a plain thread-local counter ([`count_rays`]) that the tile
//! loop reads before and after a tile ([`thread_ray_count`]), so the hot path pays one
//! thread-local add per ray and no atomic traffic.

use std::cell::Cell;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

/// Cancellation and progress of one render (see the module docs).
#[derive(Debug, Default)]
pub struct RenderControl {
    /// Set to ask the render to stop: tiles in flight finish, no new tile starts.
    cancel: Arc<AtomicBool>,
    /// Pixel samples finished (tiles completed × their pixels × the pass's spp).
    samples: AtomicU64,
    /// Rays traced (camera, continuation and shadow rays) by completed tiles.
    rays: AtomicU64,
}

impl RenderControl {
    /// A control with the flag clear and the counters at zero.
    pub fn new() -> Self {
        Self::default()
    }

    /// The cancel flag itself, for a signal handler to set (e.g. `signal_hook::flag::register`).
    pub fn cancel_flag(&self) -> Arc<AtomicBool> {
        Arc::clone(&self.cancel)
    }

    /// Ask the render to stop after the tiles in flight.
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    /// Whether cancellation was asked.
    pub fn is_cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }

    /// Pixel samples finished so far (including those of a pass later discarded on cancel).
    pub fn samples_done(&self) -> u64 {
        self.samples.load(Ordering::Relaxed)
    }

    /// Rays traced so far by finished tiles.
    pub fn rays_traced(&self) -> u64 {
        self.rays.load(Ordering::Relaxed)
    }

    /// Record a finished tile: `samples` pixel samples that traced `rays` rays.
    pub fn add_tile(&self, samples: u64, rays: u64) {
        self.samples.fetch_add(samples, Ordering::Relaxed);
        self.rays.fetch_add(rays, Ordering::Relaxed);
    }
}

thread_local! {
    /// Rays traced by this thread since it started (wrapping).
    static THREAD_RAYS: Cell<u64> = const { Cell::new(0) };
}

/// Count `n` rays traced by the calling thread (called where an integrator intersects or tests
/// occlusion).
#[inline]
pub fn count_rays(n: u64) {
    THREAD_RAYS.with(|c| c.set(c.get().wrapping_add(n)));
}

/// Rays counted on the calling thread so far; the difference of two readings around a piece of
/// work is the rays that work traced.
#[inline]
pub fn thread_ray_count() -> u64 {
    THREAD_RAYS.with(Cell::get)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counters_add_and_the_flag_is_shared() {
        let control = RenderControl::new();
        assert!(!control.is_cancelled());
        control.add_tile(256, 1000);
        control.add_tile(4, 10);
        assert_eq!((control.samples_done(), control.rays_traced()), (260, 1010));
        control.cancel_flag().store(true, Ordering::Relaxed);
        assert!(control.is_cancelled());
    }

    #[test]
    fn thread_ray_counts_are_per_thread() {
        let before = thread_ray_count();
        count_rays(3);
        let other = std::thread::spawn(|| {
            count_rays(100);
            thread_ray_count()
        })
        .join()
        .unwrap();
        assert_eq!(thread_ray_count() - before, 3);
        assert_eq!(other, 100);
    }
}
