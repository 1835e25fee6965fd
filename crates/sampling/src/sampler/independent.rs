//! The independent sampler: xoshiro256++ streams keyed by (pixel, sample, seed).

use super::Sampler;
use rand_core::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// Independent uniform samples from xoshiro256++ (Blackman & Vigna 2018).
///
/// Invariant: the stream depends only on (pixel, sample index, seed), never on which thread or in
/// which order samples are taken, so images are identical whatever the thread count.
#[derive(Clone, Debug)]
pub struct IndependentSampler {
    rng: Xoshiro256PlusPlus,
}

impl IndependentSampler {
    /// The stream of sample `sample_index` of pixel `pixel` (a linear pixel index) under `seed`.
    ///
    /// Each of the four 64-bit state words is a bijective mix of one input (plus a fourth word
    /// mixing all three), so distinct (pixel, sample, seed) triples start from distinct states and
    /// the state is never all zero.
    pub fn new(pixel: u64, sample_index: u64, seed: u64) -> Self {
        let words = [
            fmix64(seed ^ 0x243F_6A88_85A3_08D3),
            fmix64(pixel ^ 0x1319_8A2E_0370_7344),
            fmix64(sample_index ^ 0xA409_3822_299F_31D0),
            fmix64(
                seed.rotate_left(21) ^ pixel.rotate_left(42) ^ sample_index ^ 0x082E_FA98_EC4E_6C89,
            ),
        ];
        let mut state = [0u8; 32];
        for (chunk, word) in state.chunks_exact_mut(8).zip(words) {
            chunk.copy_from_slice(&word.to_le_bytes());
        }
        Self {
            rng: Xoshiro256PlusPlus::from_seed(state),
        }
    }
}

impl Sampler for IndependentSampler {
    #[inline]
    fn next_1d(&mut self) -> f32 {
        (self.rng.next_u64() >> 40) as f32 * (1.0 / (1u64 << 24) as f32)
    }

    #[inline]
    fn next_f64(&mut self) -> f64 {
        (self.rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// MurmurHash3's 64-bit finaliser: a bijection with full avalanche (Appleby 2011).
#[inline]
pub(crate) fn fmix64(mut k: u64) -> u64 {
    k ^= k >> 33;
    k = k.wrapping_mul(0xff51_afd7_ed55_8ccd);
    k ^= k >> 33;
    k = k.wrapping_mul(0xc4ce_b9fe_1a85_ec53);
    k ^ (k >> 33)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stream_is_a_function_of_its_key() {
        let take = |s: &mut IndependentSampler| (0..8).map(|_| s.next_f64()).collect::<Vec<_>>();
        let a = take(&mut IndependentSampler::new(17, 3, 42));
        assert_eq!(a, take(&mut IndependentSampler::new(17, 3, 42)));
        assert_ne!(a, take(&mut IndependentSampler::new(18, 3, 42)));
        assert_ne!(a, take(&mut IndependentSampler::new(17, 4, 42)));
        assert_ne!(a, take(&mut IndependentSampler::new(17, 3, 43)));
    }

    #[test]
    fn values_lie_in_the_unit_interval_and_look_uniform() {
        let mut s = IndependentSampler::new(0, 0, 0);
        let n = 200_000;
        let mut mean = 0.0;
        for _ in 0..n {
            let (x, y) = (s.next_1d(), s.next_f64());
            assert!((0.0..1.0).contains(&x) && (0.0..1.0).contains(&y));
            mean += x as f64;
        }
        mean /= n as f64;
        // Standard error of a U(0,1) mean over n draws is 1/sqrt(12 n) ≈ 6.5e-4.
        assert!(
            (mean - 0.5).abs() < 4.0 * (1.0 / (12.0 * n as f64)).sqrt(),
            "{mean}"
        );
    }

    #[test]
    fn neighbouring_streams_are_uncorrelated() {
        let n = 100_000;
        let (mut sxy, mut sx, mut sy, mut sxx, mut syy) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for pixel in 0..n {
            let x = IndependentSampler::new(pixel, 0, 1).next_f64();
            let y = IndependentSampler::new(pixel + 1, 0, 1).next_f64();
            (sxy, sx, sy, sxx, syy) = (sxy + x * y, sx + x, sy + y, sxx + x * x, syy + y * y);
        }
        let n = n as f64;
        let cov = sxy / n - sx / n * sy / n;
        let r = cov / ((sxx / n - (sx / n).powi(2)) * (syy / n - (sy / n).powi(2))).sqrt();
        assert!(r.abs() < 4.0 / n.sqrt(), "correlation {r}");
    }
}
