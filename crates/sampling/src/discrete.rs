//! A discrete distribution over non-negative weights, sampled in O(1) by Walker's alias method
//! with Vose's construction (Vose 1991, "A Linear Algorithm for Generating Random Numbers with a
//! Given Distribution"; pbrt-v4 §A.1).

use core::fmt;

/// Why a set of weights cannot make a distribution.
#[derive(Clone, Debug, PartialEq)]
pub enum DiscreteError {
    /// No weights were given.
    Empty,
    /// More weights than a `u32` index can address.
    TooMany(usize),
    /// A weight is negative.
    Negative {
        /// Position of the weight.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// A weight is NaN or infinite.
    NonFinite {
        /// Position of the weight.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// Every weight is zero.
    AllZero,
}

impl fmt::Display for DiscreteError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Empty => write!(f, "a discrete distribution needs at least one weight"),
            Self::TooMany(n) => write!(f, "{n} weights exceed the 2^32 a distribution can index"),
            Self::Negative { index, value } => write!(f, "weight {index} is negative ({value})"),
            Self::NonFinite { index, value } => write!(f, "weight {index} is not finite ({value})"),
            Self::AllZero => write!(f, "every weight is zero, so nothing can be sampled"),
        }
    }
}

impl std::error::Error for DiscreteError {}

/// An alias table.
///
/// Invariants:
/// - `pmf[i] = w_i / Σ w` (a probability mass, discrete measure), and Σ pmf = 1 to f64 rounding;
/// - bin i keeps index i with probability `keep[i]` and yields `alias[i]` otherwise;
/// - an index of zero weight is never returned by [`Self::sample`].
#[derive(Clone, Debug)]
pub struct DiscreteDistribution {
    pmf: Vec<f64>,
    keep: Vec<f64>,
    alias: Vec<u32>,
}

impl DiscreteDistribution {
    /// The distribution proportional to `weights`, which must be finite, non-negative and not
    /// all zero.
    pub fn new(weights: &[f64]) -> Result<Self, DiscreteError> {
        let pmf = normalised(weights)?;
        let (keep, alias) = vose(&pmf);
        Ok(Self { pmf, keep, alias })
    }

    /// Number of entries (including zero-weight ones).
    #[inline]
    pub fn len(&self) -> usize {
        self.pmf.len()
    }

    /// Always false: construction rejects empty weight lists.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.pmf.is_empty()
    }

    /// The probability mass of `index` (discrete measure); 0 for an out-of-range index.
    #[inline]
    pub fn pmf(&self, index: usize) -> f64 {
        self.pmf.get(index).copied().unwrap_or(0.0)
    }

    /// An index drawn with probability `pmf(index)`, and that mass, from one uniform
    /// `u` ∈ [0, 1) (values outside are clamped). The returned mass is exactly `pmf(index)`.
    #[inline]
    pub fn sample(&self, u: f64) -> (usize, f64) {
        let n = self.pmf.len();
        let scaled = u.clamp(0.0, 1.0) * n as f64;
        // 0 ≤ scaled ≤ n < 2³² (construction caps the length at u32), so the u32 conversion
        // (one instruction; f64 → u64 takes a branch and a fix-up) truncates exactly as the
        // usize one would, NaN included (both give 0).
        let bin = (scaled as u32 as usize).min(n - 1);
        let fraction = scaled - bin as f64;
        let index = if fraction < self.keep[bin] {
            bin
        } else {
            self.alias[bin] as usize
        };
        (index, self.pmf[index])
    }
}

/// w / Σw in f64, validating the weights. The sum is taken after dividing by the largest weight,
/// so weights near f64::MAX do not overflow it.
fn normalised(weights: &[f64]) -> Result<Vec<f64>, DiscreteError> {
    if weights.is_empty() {
        return Err(DiscreteError::Empty);
    }
    if u32::try_from(weights.len()).is_err() {
        return Err(DiscreteError::TooMany(weights.len()));
    }
    for (index, &value) in weights.iter().enumerate() {
        if !value.is_finite() {
            return Err(DiscreteError::NonFinite { index, value });
        }
        if value < 0.0 {
            return Err(DiscreteError::Negative { index, value });
        }
    }
    let max = weights.iter().copied().fold(0.0, f64::max);
    if max == 0.0 {
        return Err(DiscreteError::AllZero);
    }
    let sum: f64 = weights.iter().map(|w| w / max).sum();
    Ok(weights.iter().map(|w| (w / max) / sum).collect())
}

/// Vose's construction: each bin of mass 1/n keeps its own index with probability `keep` and
/// passes the rest of its mass to one `alias` whose scaled mass exceeds 1.
fn vose(pmf: &[f64]) -> (Vec<f64>, Vec<u32>) {
    let n = pmf.len();
    let mut scaled: Vec<f64> = pmf.iter().map(|p| p * n as f64).collect();
    let mut keep = vec![0.0; n];
    let mut alias: Vec<u32> = (0..n as u32).collect();
    let (mut small, mut large): (Vec<u32>, Vec<u32>) =
        (0..n as u32).partition(|&i| scaled[i as usize] < 1.0);
    while let (Some(&s), Some(&l)) = (small.last(), large.last()) {
        small.pop();
        let (s, l) = (s as usize, l as usize);
        keep[s] = scaled[s];
        alias[s] = l as u32;
        scaled[l] -= 1.0 - scaled[s];
        if scaled[l] < 1.0 {
            large.pop();
            small.push(l as u32);
        }
    }
    // What is left holds mass 1 up to rounding. A zero-weight entry must never keep its bin, so
    // one left here (possible only through rounding) forwards its bin to a positive entry.
    let fallback = pmf.iter().position(|&p| p > 0.0).unwrap_or(0) as u32;
    for i in large.into_iter().chain(small) {
        let i = i as usize;
        if pmf[i] > 0.0 {
            keep[i] = 1.0;
        } else {
            keep[i] = 0.0;
            alias[i] = fallback;
        }
    }
    (keep, alias)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::chi_square_counts;
    use rand_core::{Rng, SeedableRng};
    use rand_xoshiro::Xoshiro256PlusPlus;

    fn unit_f64(rng: &mut Xoshiro256PlusPlus) -> f64 {
        (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// `n` weights: every seventh zero, the rest log-uniform over 1e-30..1e30 (or 1 and 3 for
    /// the tiny cases, so they hold both a zero-free and a mixed set).
    fn weights(n: usize, rng: &mut Xoshiro256PlusPlus) -> Vec<f64> {
        match n {
            1 => vec![2.5],
            2 => vec![1.0, 3.0],
            _ => (0..n)
                .map(|i| {
                    if i % 7 == 3 {
                        0.0
                    } else {
                        10f64.powf(60.0 * unit_f64(rng) - 30.0)
                    }
                })
                .collect(),
        }
    }

    /// Sampled frequencies of `d` against expected counts from `truth` (which need not be d's).
    fn frequencies_pass(d: &DiscreteDistribution, truth: &[f64], samples: usize) -> bool {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(11);
        let mut observed = vec![0.0; d.len()];
        for _ in 0..samples {
            let (index, pmf) = d.sample(unit_f64(&mut rng));
            assert_eq!(
                pmf,
                d.pmf(index),
                "sample's pmf must equal pmf(index) exactly"
            );
            observed[index] += 1.0;
        }
        let total: f64 = truth.iter().sum();
        let expected: Vec<f64> = truth.iter().map(|w| w / total * samples as f64).collect();
        let outcome = chi_square_counts(&observed, &expected);
        outcome.passes(0.01, 4)
    }

    #[test]
    fn sampled_frequencies_follow_the_weights() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(5);
        for n in [1, 2, 1000, 1_000_000] {
            let w = weights(n, &mut rng);
            let d = DiscreteDistribution::new(&w).unwrap();
            let sum: f64 = (0..n).map(|i| d.pmf(i)).sum();
            assert!((sum - 1.0).abs() < 1e-9, "n = {n}: Σ pmf = {sum}");
            assert!(frequencies_pass(&d, &w, 4_000_000), "n = {n}");
        }
    }

    /// Negative control: the same test rejects frequencies checked against weights that are 5%
    /// too large in a tenth of the entries.
    #[test]
    fn a_wrong_weight_is_detected() {
        let w: Vec<f64> = (0..1000).map(|i| 1.0 + (i % 10) as f64).collect();
        let d = DiscreteDistribution::new(&w).unwrap();
        let mut wrong = w.clone();
        for x in wrong.iter_mut().take(100) {
            *x *= 1.05;
        }
        assert!(frequencies_pass(&d, &w, 4_000_000));
        assert!(!frequencies_pass(&d, &wrong, 4_000_000));
    }

    #[test]
    fn rejects_bad_weights() {
        assert_eq!(
            DiscreteDistribution::new(&[]).unwrap_err(),
            DiscreteError::Empty
        );
        assert_eq!(
            DiscreteDistribution::new(&[0.0, 0.0]).unwrap_err(),
            DiscreteError::AllZero
        );
        assert!(matches!(
            DiscreteDistribution::new(&[1.0, -1.0]).unwrap_err(),
            DiscreteError::Negative { index: 1, .. }
        ));
        assert!(matches!(
            DiscreteDistribution::new(&[1.0, f64::NAN]).unwrap_err(),
            DiscreteError::NonFinite { index: 1, .. }
        ));
        assert!(matches!(
            DiscreteDistribution::new(&[f64::INFINITY]).unwrap_err(),
            DiscreteError::NonFinite { index: 0, .. }
        ));
    }

    #[test]
    fn huge_weights_do_not_overflow() {
        let d = DiscreteDistribution::new(&[f64::MAX, f64::MAX, 0.0]).unwrap();
        assert_eq!((d.pmf(0), d.pmf(1), d.pmf(2)), (0.5, 0.5, 0.0));
    }

    #[test]
    fn zero_weights_are_never_sampled() {
        let d = DiscreteDistribution::new(&[0.0, 3.0, 0.0, 1.0, 0.0]).unwrap();
        for k in 0..10_000 {
            let (i, pmf) = d.sample(k as f64 / 10_000.0);
            assert!(pmf > 0.0 && (i == 1 || i == 3), "{i}");
        }
    }
}
