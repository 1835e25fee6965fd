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
/// wave, so a bounce never overflows them (a multiple of [`VECTOR`]: whole vectors).
pub const LANES: usize = WAVE_SIZE;
const _: () = assert!(LANES.is_multiple_of(VECTOR));

/// The most lanes a kernel's loop runs in one step of whole vectors: 16 f32, one AVX-512
/// register. [`run_on`] passes each build its step (16 with AVX-512, 8 with AVX2 and the
/// baseline), and the loops run `len.next_multiple_of(step)` lanes, so the vector loop covers
/// them without a scalar remainder and computes few stale lanes past `len`.
pub const VECTOR: usize = 16;

/// The instruction sets the lane kernels are compiled for; [`run_on`] runs a kernel in one.
/// Each build does the same IEEE operations on each lane (no FMA contraction, no approximate
/// reciprocals: Rust never licenses either), so all give the same bits; they differ in how
/// many lanes one instruction takes (4 with the baseline SSE2, 8 with AVX2, 16 with AVX-512).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LaneIsa {
    /// The target's baseline (SSE2 on x86-64).
    Baseline,
    /// AVX2.
    Avx2,
    /// AVX-512 F, BW, DQ and VL (512-bit vectors, mask registers, byte and word lanes).
    Avx512,
}

impl LaneIsa {
    /// Whether this CPU can run kernels compiled for `self` (run-time detection, cached by the
    /// standard library).
    #[inline]
    pub fn available(self) -> bool {
        match self {
            Self::Baseline => true,
            #[cfg(target_arch = "x86_64")]
            Self::Avx2 => std::arch::is_x86_feature_detected!("avx2"),
            #[cfg(target_arch = "x86_64")]
            Self::Avx512 => {
                std::arch::is_x86_feature_detected!("avx512f")
                    && std::arch::is_x86_feature_detected!("avx512bw")
                    && std::arch::is_x86_feature_detected!("avx512dq")
                    && std::arch::is_x86_feature_detected!("avx512vl")
            }
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }

    /// The widest instruction set this CPU has: AVX-512, else AVX2, else the baseline.
    #[inline]
    pub fn best() -> Self {
        [Self::Avx512, Self::Avx2]
            .into_iter()
            .find(|isa| isa.available())
            .unwrap_or(Self::Baseline)
    }
}

/// Runs `kernel(step)` compiled for `isa`, or for the baseline if the CPU lacks `isa`; `step`
/// is the build's lanes per loop step (a constant in each build, a divisor of [`VECTOR`]).
/// `kernel` should be an `#[inline(always)]` closure around an `#[inline(always)]` loop, so
/// that it is compiled into the `target_feature` function that calls it.
#[inline(always)]
pub fn run_on<R>(isa: LaneIsa, kernel: impl FnOnce(usize) -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    {
        /// `kernel` compiled with AVX2.
        #[target_feature(enable = "avx2")]
        fn avx2<R>(kernel: impl FnOnce(usize) -> R) -> R {
            kernel(8)
        }
        /// `kernel` compiled with AVX-512 F/BW/DQ/VL (which imply AVX2).
        #[target_feature(enable = "avx2,avx512f,avx512bw,avx512dq,avx512vl")]
        fn avx512<R>(kernel: impl FnOnce(usize) -> R) -> R {
            kernel(VECTOR)
        }
        match isa {
            // SAFETY: the CPU has the features `avx2` enables (`available`, just checked), the
            // only requirement of a `target_feature` function; the kernel is safe code.
            LaneIsa::Avx2 if isa.available() => return unsafe { avx2(kernel) },
            // SAFETY: as above, for the features `avx512` enables.
            LaneIsa::Avx512 if isa.available() => return unsafe { avx512(kernel) },
            _ => {}
        }
    }
    let _ = isa;
    kernel(8)
}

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

/// Whether a lane kernel's `isa` build can be tested against its baseline here; prints a notice
/// when the CPU lacks it, so a skipped comparison is never a silent pass.
#[cfg(test)]
pub fn isa_testable(isa: LaneIsa) -> bool {
    let available = isa.available();
    if !available {
        println!("skipped: this CPU lacks {isa:?}; its build of the kernel is not tested");
    }
    available
}
