//! Owen-scrambled Sobol samples, padded per request (Burley 2020).

use super::Sampler;
use super::independent::fmix64;
use glam::Vec2;

/// Sample `sample_index` of one pixel from Owen-scrambled Sobol sequences (Burley 2020,
/// "Practical Hash-based Owen Scrambling", JCGT 9(4), through the `sobol_burley` crate).
///
/// Padding (Burley 2020 §4; pbrt-v4's `PaddedSobolSampler`): each request of the path — one
/// call of `next_1d`, `next_2d` or `next_f64`, counted from 0 — reads the first dimensions of
/// its own sequence, shuffled and nested-uniform scrambled with a seed hashed from (pixel,
/// seed, request). So, per request, a pixel's samples 0, 1, 2, … are a randomised (0, 2)-
/// sequence (the first 2^k of them stratified in every dyadic box of area 2^−k of the square),
/// and different requests and pixels are independent of each other.
///
/// Invariants: every value is uniform on [0, 1) whatever the index (the scrambling is a random
/// bijection on the dyadic intervals), so estimators stay unbiased; the stream depends only on
/// (pixel, sample index, seed). The crate's sequences hold 2^16 points: sample indices past
/// that start a new sequence per block of 2^16 (the block enters the seed), stratified within
/// the block.
///
/// Samples of one pixel are not independent: the per-pixel sample variance overestimates the
/// error of their mean (which falls faster than 1/n where the integrand is smooth).
#[derive(Clone, Copy, Debug)]
pub struct SobolSampler {
    /// The sample's index within its block of 2^16.
    index: u32,
    /// Hash of (pixel, seed, block).
    key: u64,
    /// Requests drawn so far.
    request: u32,
}

impl SobolSampler {
    /// Sample `sample_index` of pixel `pixel` (a linear pixel index) under `seed`.
    pub fn new(pixel: u64, sample_index: u64, seed: u64) -> Self {
        let block = sample_index >> 16;
        let key = fmix64(
            fmix64(pixel ^ 0x2545_F491_4F6C_DD1D)
                ^ seed.rotate_left(29)
                ^ block.wrapping_mul(0x9E37_79B9_7F4A_7C15),
        );
        Self {
            index: (sample_index & 0xffff) as u32,
            key,
            request: 0,
        }
    }

    /// The next request's point: the first two dimensions of its shuffled, Owen-scrambled
    /// Sobol sequence at this sample (the request's seed hashed from the key), and the request's
    /// 64-bit hash (distinct requests give distinct hashes: `fmix64` is a bijection).
    #[inline]
    fn next_point(&mut self) -> (Vec2, u64) {
        let hash = fmix64(self.key ^ u64::from(self.request));
        self.request = self.request.wrapping_add(1);
        (scrambled_sobol_2d(self.index, hash as u32), hash)
    }
}

/// 30 random bits `low` (< 2^30) as the fraction below a 23-bit Sobol value: low · 2^−53.
#[inline(always)]
fn below_sobol(low: u64) -> f64 {
    low as f64 * (1.0 / (1u64 << 53) as f64)
}

/// Point `index` (< 2^16) of the Sobol (0, 2)-sequence (dimensions 0 and 1) shuffled and
/// Owen-scrambled under `seed` (Burley 2020, listing 4 `shuffled_scrambled_sobol4d`, with the
/// crate's hash-based nested uniform scramble `parts::owen_scramble_rev`): the index is
/// nested-uniform scrambled (a random permutation that maps aligned blocks of 2^k indices onto
/// aligned blocks, so the first 2^k samples stay a net), then each coordinate is.
///
/// The two Sobol coordinates are formed directly instead of from the crate's direction
/// vectors: in reversed-bit form (bit r is the digit of weight 2^−(r+1)) dimension 0 is the
/// index itself (van der Corput) and dimension 1's digit r is the parity of the index bits c
/// with binom(c, r) odd, that is with c ⊇ r (Lucas), a superset transform over GF(2)
/// ([`sobol_dimension_1_rev`]); `parts::sobol_rev` gives the same bits (tested).
#[inline(always)]
fn scrambled_sobol_2d(index: u32, seed: u32) -> Vec2 {
    use sobol_burley::parts::{hash, owen_scramble_rev, u32_to_f32_norm};
    let shuffled_rev = owen_scramble_rev(index.reverse_bits(), hash(seed ^ 0x79c6_8e4a));
    let shuffled = (shuffled_rev & 0xffff_0000).reverse_bits();
    let x = owen_scramble_rev(shuffled, hash(seed ^ 0x912f_69ba));
    let y = owen_scramble_rev(sobol_dimension_1_rev(shuffled), hash(seed ^ 0x174f_18ab));
    Vec2::new(
        u32_to_f32_norm(x.reverse_bits()),
        u32_to_f32_norm(y.reverse_bits()),
    )
}

/// Sobol's dimension 1 (the upper-triangular Pascal matrix mod 2) of `index` in reversed-bit
/// form: digit r is the XOR of the index bits c ⊇ r (bitwise), computed as the superset
/// transform f[r] ^= f[r + 2^b] for every r with bit b clear, one bit b at a time.
#[inline(always)]
fn sobol_dimension_1_rev(index: u32) -> u32 {
    let mut f = index;
    for (b, mask) in [
        0x5555_5555u32,
        0x3333_3333,
        0x0f0f_0f0f,
        0x00ff_00ff,
        0x0000_ffff,
    ]
    .into_iter()
    .enumerate()
    {
        f ^= (f >> (1u32 << b)) & mask;
    }
    f
}

impl Sampler for SobolSampler {
    #[inline]
    fn next_1d(&mut self) -> f32 {
        self.next_point().0.x
    }

    #[inline]
    fn next_2d(&mut self) -> Vec2 {
        self.next_point().0
    }

    /// The request's scrambled Sobol value (23 bits, a multiple of 2^−23) with 30 more bits
    /// below it from the request's hash: uniform on the 2^53 multiples of 2^−53 in [0, 1).
    #[inline]
    fn next_f64(&mut self) -> f64 {
        let (p, hash) = self.next_point();
        f64::from(p.x) + below_sobol(hash >> 34)
    }

    /// One request's 2D point, each coordinate widened to 53 bits as [`Self::next_f64`] does
    /// (30 bits of the request's hash each, disjoint).
    #[inline]
    fn next_2d_f64(&mut self) -> (f64, f64) {
        let (p, hash) = self.next_point();
        (
            f64::from(p.x) + below_sobol(hash >> 34),
            f64::from(p.y) + below_sobol(hash & ((1 << 30) - 1)),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::IndependentSampler;

    /// The largest deviation over the 2^k dyadic boxes of each shape (2^a × 2^b, a + b = k) of
    /// the counts of the first 2^k samples of one request (the `skip`-th) over `pixels`
    /// pixels, from one point per box, for a sampler `make(pixel, sample)`.
    fn worst_box_error<S: Sampler>(
        make: impl Fn(u64, u64) -> S,
        k: u32,
        skip: u32,
        pixels: u64,
    ) -> usize {
        let n = 1u64 << k;
        let mut worst = 0;
        for pixel in 0..pixels {
            let points: Vec<Vec2> = (0..n)
                .map(|s| {
                    let mut sampler = make(pixel, s);
                    for _ in 0..skip {
                        sampler.next_1d();
                    }
                    sampler.next_2d()
                })
                .collect();
            for a in 0..=k {
                let (nx, ny) = (1u64 << a, 1u64 << (k - a));
                let mut counts = vec![0usize; n as usize];
                for p in &points {
                    let (i, j) = ((p.x * nx as f32) as u64, (p.y * ny as f32) as u64);
                    counts[(i * ny + j) as usize] += 1;
                }
                worst = worst.max(counts.iter().map(|&c| c.abs_diff(1)).max().unwrap());
            }
        }
        worst
    }

    #[test]
    fn each_request_is_a_zero_two_sequence_over_a_pixels_samples() {
        // Every dyadic box of area 1/256 holds exactly one of the first 256 samples, for the
        // first request and a later one, in many pixels and with a sample block offset.
        for skip in [0, 5] {
            let err = worst_box_error(|p, s| SobolSampler::new(p, s, 3), 8, skip, 20);
            assert_eq!(err, 0, "request {skip}");
            let err = worst_box_error(|p, s| SobolSampler::new(p, s + (1 << 16), 3), 8, skip, 5);
            assert_eq!(err, 0, "request {skip}, second block");
        }
        // Negative control: independent samples leave boxes empty or doubled.
        let err = worst_box_error(|p, s| IndependentSampler::new(p, s, 3), 8, 0, 20);
        assert!(err >= 2, "independent samples stratified? {err}");
    }

    #[test]
    fn values_are_uniform_and_requests_and_pixels_independent() {
        // Mean and correlation between two requests of a sample, and between the same request
        // of neighbouring pixels, over many samples: a uniform mean within 4 standard errors
        // and correlations within 4/√n.
        let n = 1u64 << 14;
        let (mut m, mut cross_request, mut cross_pixel) = (0.0f64, 0.0f64, 0.0f64);
        let mut count = 0.0;
        for pixel in 0..4u64 {
            for s in 0..n {
                let mut a = SobolSampler::new(pixel, s, 9);
                let (x, y) = (a.next_1d() as f64, a.next_1d() as f64);
                let z = SobolSampler::new(pixel + 100, s, 9).next_1d() as f64;
                let w = a.next_f64();
                let (u, v) = a.next_2d_f64();
                assert!([w, u, v].iter().all(|t| (0.0..1.0).contains(t)) && x < 1.0);
                m += x + w;
                cross_request += (x - 0.5) * (y - 0.5);
                cross_pixel += (x - 0.5) * (z - 0.5);
                count += 1.0;
            }
        }
        let mean = m / (2.0 * count);
        assert!(
            (mean - 0.5).abs() < 4.0 * (1.0 / (12.0 * 2.0 * count)).sqrt(),
            "{mean}"
        );
        // Var(U) = 1/12: correlation = 12 · covariance.
        for (name, c) in [("request", cross_request), ("pixel", cross_pixel)] {
            let rho = 12.0 * c / count;
            assert!(rho.abs() < 4.0 / count.sqrt(), "{name} correlation {rho}");
        }
    }

    #[test]
    fn the_direct_sobol_coordinates_are_the_crates() {
        use sobol_burley::parts::sobol_rev;
        for index in 0..1u32 << 16 {
            let rev = index.reverse_bits();
            assert_eq!(index, sobol_rev(rev, 0), "dimension 0 at {index}");
            assert_eq!(
                sobol_dimension_1_rev(index),
                sobol_rev(rev, 1),
                "dimension 1 at {index}"
            );
        }
        // Control: dimension 2 is another matrix.
        let differs =
            (0..1u32 << 8).any(|i| sobol_dimension_1_rev(i) != sobol_rev(i.reverse_bits(), 2));
        assert!(differs);
    }

    #[test]
    fn the_stream_is_a_function_of_its_key() {
        let take = |mut s: SobolSampler| (0..6).map(|_| s.next_1d()).collect::<Vec<_>>();
        let a = take(SobolSampler::new(17, 3, 42));
        assert_eq!(a, take(SobolSampler::new(17, 3, 42)));
        assert_ne!(a, take(SobolSampler::new(18, 3, 42)));
        assert_ne!(a, take(SobolSampler::new(17, 4, 42)));
        assert_ne!(a, take(SobolSampler::new(17, 3, 43)));
    }
}
