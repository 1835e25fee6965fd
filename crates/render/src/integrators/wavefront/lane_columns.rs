//! The shape of the wave's columns: how many paths a wave holds, how many lanes the per-wave
//! kernels have and how long a column is. The bottom layer of the wavefront: it imports nothing
//! from it, and every stage file and `wave.rs` size their columns from it.

/// Paths in flight per wave. Small, so that a wave's columns (a few hundred bytes a path with
/// its hit, surface, lane, vertex and shadow rows) mostly stay in the core's L1 and L2 caches
/// from stage to stage; large enough that the geometry batches, which set up whole tiles of
/// rays per call, get few and full calls, as do the lane flushes. (The measurements behind 128:
/// `docs/benchmarks-history.md`.)
pub const WAVE_SIZE: usize = 128;

/// Lanes of the per-wave kernels (surface reconstruction, continuations): one per path of a
/// wave, so a bounce never overflows them (a multiple of 8: whole vectors).
pub const LANES: usize = WAVE_SIZE;
const _: () = assert!(LANES.is_multiple_of(8));

/// Length of a column of `lanes` entries: `lanes` plus one cache line of padding, so that the
/// columns are not a power of two apart (at 1 KB or 256 B apart, the column entries one vertex
/// writes fall into the same few L1 sets and evict each other).
pub const fn padded(lanes: usize) -> usize {
    lanes + 16
}

/// Length of each per-wave lane column.
pub const COL: usize = padded(LANES);

/// Three columns of one vector quantity.
pub type Col3 = [[f32; COL]; 3];

/// Test data for the lane kernels' bit-for-bit tests: numbers uniform in [−1, 1), from
/// Xoshiro256++ seeded with `seed`.
#[cfg(test)]
pub fn test_numbers(seed: u64) -> impl FnMut() -> f32 {
    use rand_core::{Rng, SeedableRng};
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
    move || (rng.next_u64() >> 40) as f32 / (1u64 << 23) as f32 - 1.0
}
