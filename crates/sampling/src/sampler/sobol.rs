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
    /// The sample's index within its block of 2^16, bit-reversed (the form the index
    /// scramble takes).
    index_rev: u32,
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
            index_rev: ((sample_index & 0xffff) as u32).reverse_bits(),
            key,
            request: 0,
        }
    }

    /// The next request's 64-bit hash, from which its scrambles are cut ([`request_hash`]).
    #[inline(always)]
    fn next_request(&mut self) -> u64 {
        let hash = request_hash(self.key, self.request);
        self.request = self.request.wrapping_add(1);
        hash
    }

    /// The stream's position: (the sample index bit-reversed, the key, the next request), all
    /// a request's draw depends on ([`sobol_draw`]).
    #[inline]
    pub fn position(&self) -> (u32, u64, u32) {
        (self.index_rev, self.key, self.request)
    }

    /// Takes the next request's draw as `draw`, which the caller computed ahead with
    /// [`sobol_draw`] at [`Self::position`] (the stream advances by one request).
    #[inline(always)]
    pub fn take(&mut self, draw: SobolDraw) -> SobolDraw {
        self.request = self.request.wrapping_add(1);
        draw
    }
}

/// One request's draw: its 2D point and its 64-bit hash (the source of the f64 widenings), the
/// whole of what every kind of draw of that request reads ([`SobolDraw::d1`] and the rest).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SobolDraw {
    /// The point (dimension 0, dimension 1), each in [0, 1).
    pub point: Vec2,
    /// The request's hash (`request_hash`).
    pub hash: u64,
}

impl SobolDraw {
    /// As [`Sampler::next_1d`]: dimension 0.
    #[inline(always)]
    pub fn d1(self) -> f32 {
        self.point.x
    }

    /// As [`Sampler::next_2d`].
    #[inline(always)]
    pub fn d2(self) -> Vec2 {
        self.point
    }

    /// As [`Sampler::next_f64`]: the 23-bit Sobol value with 30 more random bits below it
    /// (`below_sobol`): uniform on the 2^53 multiples of 2^−53 in [0, 1).
    #[inline(always)]
    pub fn f64(self) -> f64 {
        f64::from(self.point.x) + below_sobol(self.hash).0
    }

    /// As [`Sampler::next_2d_f64`]: both coordinates widened as [`Self::f64`] (30 bits each,
    /// disjoint).
    #[inline(always)]
    pub fn d2_f64(self) -> (f64, f64) {
        let (bx, by) = below_sobol(self.hash);
        (f64::from(self.point.x) + bx, f64::from(self.point.y) + by)
    }
}

/// The hash of request `request` of the stream keyed `key` (distinct requests give distinct
/// hashes: `fmix64` is a bijection).
#[inline(always)]
fn request_hash(key: u64, request: u32) -> u64 {
    fmix64(key ^ u64::from(request))
}

/// Request `request`'s draw of the stream at sample `index_rev` (bit-reversed) keyed `key`:
/// what [`SobolSampler`] draws there, as a pure function of its position, so a column kernel can
/// draw the requests of many paths ahead (integer and float lane operations only).
#[inline(always)]
pub fn sobol_draw(index_rev: u32, key: u64, request: u32) -> SobolDraw {
    let hash = request_hash(key, request);
    SobolDraw {
        point: scrambled_sobol_2d(index_rev, RequestSeeds::of(hash)),
        hash,
    }
}

/// The three 32-bit scramble seeds of one request, cut from its 64-bit hash: the index
/// shuffle's (low half), dimension 0's (high half), dimension 1's (high half of the hash times
/// an odd constant, which every bit of the hash enters).
#[derive(Clone, Copy)]
struct RequestSeeds {
    shuffle: u32,
    x: u32,
    y: u32,
}

impl RequestSeeds {
    #[inline(always)]
    fn of(hash: u64) -> Self {
        Self {
            shuffle: hash as u32,
            x: (hash >> 32) as u32,
            y: (hash.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 32) as u32,
        }
    }
}

/// 30 random bits below a 23-bit Sobol value, from a request's hash, mixed again so they are
/// independent of the scramble seeds cut from the same hash: the high and low 30 bits of
/// `fmix64(hash ^ c)`, each as a fraction · 2^−53.
#[inline(always)]
fn below_sobol(hash: u64) -> (f64, f64) {
    let bits = fmix64(hash ^ 0xB492_B66F_BE98_F273);
    let scale = 1.0 / (1u64 << 53) as f64;
    (
        (bits >> 34) as f64 * scale,
        (bits & ((1 << 30) - 1)) as f64 * scale,
    )
}

/// The index of a request's point: sample `index_rev` (bit-reversed) nested-uniform scrambled
/// under `seed` (Burley 2020, listing 4: a random permutation that maps aligned blocks of 2^k
/// indices onto aligned blocks, so the first 2^k samples stay a net), still bit-reversed (its
/// 16 index bits in the top half).
#[inline(always)]
fn shuffled_index_rev(index_rev: u32, seed: u32) -> u32 {
    sobol_burley::parts::owen_scramble_rev(index_rev, seed) & 0xffff_0000
}

/// Point `index` (< 2^16) of the Sobol (0, 2)-sequence (dimensions 0 and 1) shuffled and
/// Owen-scrambled (Burley 2020, listing 4 `shuffled_scrambled_sobol4d`, with the crate's
/// hash-based nested uniform scramble `parts::owen_scramble_rev`): the index is shuffled
/// ([`shuffled_index_rev`]), then each coordinate is scrambled.
///
/// The two Sobol coordinates are formed directly instead of from the crate's direction
/// vectors, in reversed-bit form (bit r is the digit of weight 2^−(r+1)): dimension 0 is the
/// index itself (van der Corput), dimension 1 comes from [`sobol_2d_rev`]; one bit
/// reversal of their packed halves gives both, and one 64-bit reversal turns both scrambled
/// coordinates back into fractions.
#[inline(always)]
fn scrambled_sobol_2d(index_rev: u32, seeds: RequestSeeds) -> Vec2 {
    use sobol_burley::parts::{owen_scramble_rev, u32_to_f32_norm};
    let shuffled_rev = shuffled_index_rev(index_rev, seeds.shuffle) >> 16;
    let (x_rev, y_rev) = sobol_2d_rev(shuffled_rev);
    let x = owen_scramble_rev(x_rev, seeds.x);
    let y = owen_scramble_rev(y_rev, seeds.y);
    let both = (u64::from(y) << 32 | u64::from(x)).reverse_bits();
    Vec2::new(
        u32_to_f32_norm((both >> 32) as u32),
        u32_to_f32_norm(both as u32),
    )
}

/// Dimension 0 alone of [`scrambled_sobol_2d`].
#[inline(always)]
fn scrambled_sobol_1d(index_rev: u32, seeds: RequestSeeds) -> f32 {
    use sobol_burley::parts::{owen_scramble_rev, u32_to_f32_norm};
    let shuffled = shuffled_index_rev(index_rev, seeds.shuffle).reverse_bits();
    u32_to_f32_norm(owen_scramble_rev(shuffled, seeds.x).reverse_bits())
}

/// Sobol's dimensions 0 and 1 of the index whose 16 bits, reversed, are `w` (bit 15 − c of
/// `w` is index bit c), in reversed-bit form: (index, dimension 1).
///
/// Dimension 1 (the upper-triangular Pascal matrix mod 2, by Lucas' theorem) has digit r = the
/// XOR of the index bits c ⊇ r (bitwise). With c′ = 15 − c that is the XOR of the bits c′ ⊆
/// 15 − r of `w`: the subset transform g[s] ^= g[s − 2^b] (for s with bit b set, one bit b
/// at a time) of `w` read at 15 − r. Packing g in the top half and `w` in the bottom, one
/// 32-bit reversal puts digit r of dimension 1 at bit r of the bottom half and index bit c at
/// bit 16 + c.
#[inline(always)]
fn sobol_2d_rev(w: u32) -> (u32, u32) {
    let mut g = w;
    for (b, mask) in [0xaaaau32, 0xcccc, 0xf0f0, 0xff00].into_iter().enumerate() {
        g ^= (g << (1u32 << b)) & mask;
    }
    let both = (g << 16 | w).reverse_bits();
    (both >> 16, both & 0xffff)
}

impl Sampler for SobolSampler {
    #[inline]
    fn next_1d(&mut self) -> f32 {
        let seeds = RequestSeeds::of(self.next_request());
        scrambled_sobol_1d(self.index_rev, seeds)
    }

    #[inline]
    fn next_2d(&mut self) -> Vec2 {
        let seeds = RequestSeeds::of(self.next_request());
        scrambled_sobol_2d(self.index_rev, seeds)
    }

    /// [`SobolDraw::f64`] of the next request.
    #[inline]
    fn next_f64(&mut self) -> f64 {
        let hash = self.next_request();
        let x = scrambled_sobol_1d(self.index_rev, RequestSeeds::of(hash));
        SobolDraw {
            point: Vec2::new(x, 0.0),
            hash,
        }
        .f64()
    }

    /// [`SobolDraw::d2_f64`] of the next request.
    #[inline]
    fn next_2d_f64(&mut self) -> (f64, f64) {
        let (index_rev, key, request) = self.position();
        self.take(sobol_draw(index_rev, key, request)).d2_f64()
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
        let of = |index: u32| sobol_2d_rev(index.reverse_bits() >> 16);
        for index in 0..1u32 << 16 {
            let rev = index.reverse_bits();
            let (x, y) = of(index);
            assert_eq!(x, sobol_rev(rev, 0), "dimension 0 at {index}");
            assert_eq!(y, sobol_rev(rev, 1), "dimension 1 at {index}");
        }
        // Control: dimension 2 is another matrix.
        let differs = (0..1u32 << 8).any(|i| of(i).1 != sobol_rev(i.reverse_bits(), 2));
        assert!(differs);
    }

    #[test]
    fn a_1d_request_is_the_first_coordinate_of_the_2d_one() {
        for (pixel, sample) in [(0, 0), (7, 3), (123, 65_537)] {
            let (mut a, mut b) = (
                SobolSampler::new(pixel, sample, 5),
                SobolSampler::new(pixel, sample, 5),
            );
            for _ in 0..8 {
                assert_eq!(a.next_1d(), b.next_2d().x);
            }
        }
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
