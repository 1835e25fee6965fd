//! Pearson's χ² goodness-of-fit test of a sampling routine against its pdf.
//!
//! The method of Mitsuba 3's `ChiSquareTest` and pbrt-v4's sampling tests: bin samples into a
//! grid of cells over a [`Domain`], integrate the pdf over each cell by quadrature for the
//! expected counts, pool the cells that expect fewer than 5 samples, and take the p-value from
//! the regularised upper incomplete gamma function, Q(dof/2, χ²/2).

use super::domain::Domain;
use super::quadrature::adaptive_simpson_2d;
use core::fmt;
use glam::{DVec2, Vec2};
use rand_core::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// Cells expecting fewer samples than this are pooled into one (Cochran's rule).
const MIN_EXPECTED: f64 = 5.0;

/// A χ² test configuration over a domain.
#[derive(Clone, Debug)]
pub struct ChiSquareTest<D: Domain> {
    /// The domain, whose parameter square is cut into the cell grid.
    pub domain: D,
    /// Cells along the parameter's x and y axes.
    pub resolution: [usize; 2],
    /// Number of samples drawn (including samples the routine declines to produce).
    pub sample_count: usize,
    /// Seed of the xoshiro256++ stream that feeds `u`.
    pub seed: u64,
    /// Initial sub-rectangles per cell side for the quadrature (raise for sharply peaked pdfs).
    pub quadrature_splits: u32,
    /// Absolute tolerance of the quadrature over the whole domain, in probability (∫ pdf = 1),
    /// shared equally by the cells. The default 1e-7 suits smooth pdfs; a pdf with rounding
    /// noise (e.g. evaluated at f32 points of a very narrow lobe) never meets it, and the
    /// adaptive quadrature then refines every cell to its depth limit: a looser tolerance
    /// (1e-5 moves an expected count by ~1e-5·samples/cells) keeps such tests fast.
    pub quadrature_tolerance: f64,
}

/// The result of a [`ChiSquareTest`].
#[derive(Clone, Debug)]
pub struct ChiSquareOutcome {
    /// Pearson's statistic Σ (O − E)² / E over the (pooled) cells.
    pub statistic: f64,
    /// Degrees of freedom: the number of cells after pooling, minus one.
    pub dof: usize,
    /// P(χ²_dof ≥ statistic); 0 when samples fell where the pdf integrates to 0.
    pub p_value: f64,
    /// ∫ pdf over the domain by the same quadrature (1 for a normalised pdf).
    pub pdf_integral: f64,
    /// Samples that landed in cells of zero expected count, or outside the domain.
    pub impossible_samples: usize,
    /// Samples the routine declined to produce (`None`).
    pub declined_samples: usize,
}

/// The per-test significance level that keeps the family-wise level at `alpha` over `cases`
/// independent tests (Šidák correction): 1 − (1 − α)^(1/cases).
pub fn sidak_alpha(alpha: f64, cases: usize) -> f64 {
    1.0 - (1.0 - alpha).powf(1.0 / cases.max(1) as f64)
}

impl ChiSquareOutcome {
    /// Whether the null hypothesis (samples follow the pdf) survives at family-wise level
    /// `alpha` over `cases` tests, Šidák-corrected.
    pub fn passes(&self, alpha: f64, cases: usize) -> bool {
        self.impossible_samples == 0 && self.p_value >= sidak_alpha(alpha, cases)
    }
}

impl fmt::Display for ChiSquareOutcome {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "χ² = {:.2}, dof = {}, p = {:.3e}, ∫pdf = {:.6}, impossible = {}, declined = {}",
            self.statistic,
            self.dof,
            self.p_value,
            self.pdf_integral,
            self.impossible_samples,
            self.declined_samples
        )
    }
}

impl<D: Domain> ChiSquareTest<D> {
    /// A test with Mitsuba-like defaults: a 64 × 32 cell grid, 10^6 samples, a fixed seed.
    pub fn new(domain: D) -> Self {
        Self {
            domain,
            resolution: [64, 32],
            sample_count: 1_000_000,
            seed: 0x9E37_79B9_7F4A_7C15,
            quadrature_splits: 1,
            quadrature_tolerance: 1e-7,
        }
    }

    /// The same test with another number of samples.
    pub fn with_samples(mut self, sample_count: usize) -> Self {
        self.sample_count = sample_count;
        self
    }

    /// The same test with another cell grid.
    pub fn with_resolution(mut self, resolution: [usize; 2]) -> Self {
        self.resolution = resolution;
        self
    }

    /// The same test with `splits` × `splits` initial quadrature sub-cells per cell.
    pub fn with_quadrature_splits(mut self, splits: u32) -> Self {
        self.quadrature_splits = splits;
        self
    }

    /// The same test with another quadrature tolerance (see [`Self::quadrature_tolerance`]).
    pub fn with_quadrature_tolerance(mut self, tolerance: f64) -> Self {
        self.quadrature_tolerance = tolerance;
        self
    }

    /// Draw the samples from `sample` (fed u uniform in [0,1)²), bin them, integrate `pdf`
    /// (in the domain's measure) per cell, and run the test.
    pub fn run(
        &self,
        mut sample: impl FnMut(Vec2) -> Option<D::Point>,
        pdf: impl Fn(D::Point) -> f64,
    ) -> ChiSquareOutcome {
        let (observed, impossible_outside, declined) = self.histogram(&mut sample);
        let expected = self.expected_counts(&pdf);
        let pdf_integral = expected.iter().sum::<f64>() / self.sample_count as f64;
        let mut outcome = chi_square_counts(&observed, &expected);
        outcome.pdf_integral = pdf_integral;
        outcome.declined_samples = declined;
        if impossible_outside > 0 {
            outcome.impossible_samples += impossible_outside;
            outcome.p_value = 0.0;
        }
        outcome
    }

    fn cell_index(&self, s: DVec2) -> usize {
        let [nx, ny] = self.resolution;
        let ix = ((s.x * nx as f64) as usize).min(nx - 1);
        let iy = ((s.y * ny as f64) as usize).min(ny - 1);
        iy * nx + ix
    }

    fn histogram(
        &self,
        sample: &mut impl FnMut(Vec2) -> Option<D::Point>,
    ) -> (Vec<f64>, usize, usize) {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(self.seed);
        let mut counts = vec![0.0; self.resolution[0] * self.resolution[1]];
        let (mut outside, mut declined) = (0, 0);
        for _ in 0..self.sample_count {
            let u = Vec2::new(unit_f32(rng.next_u64()), unit_f32(rng.next_u64()));
            match sample(u).map(|p| self.domain.param_of(p)) {
                None => declined += 1,
                Some(None) => outside += 1,
                Some(Some(s)) => counts[self.cell_index(s)] += 1.0,
            }
        }
        (counts, outside, declined)
    }

    fn expected_counts(&self, pdf: &impl Fn(D::Point) -> f64) -> Vec<f64> {
        let [nx, ny] = self.resolution;
        let (dx, dy) = (1.0 / nx as f64, 1.0 / ny as f64);
        let n = self.sample_count as f64;
        let eps = self.quadrature_tolerance / (nx * ny) as f64;
        let mut density = |x: f64, y: f64| {
            let s = DVec2::new(x, y);
            let value = pdf(self.domain.point_at(s)) * self.domain.jacobian(s);
            if value.is_finite() {
                value.max(0.0)
            } else {
                0.0
            }
        };
        let mut expected = Vec::with_capacity(nx * ny);
        for iy in 0..ny {
            for ix in 0..nx {
                let xs = [ix as f64 * dx, (ix + 1) as f64 * dx];
                let ys = [iy as f64 * dy, (iy + 1) as f64 * dy];
                let mass = adaptive_simpson_2d(&mut density, xs, ys, self.quadrature_splits, eps);
                expected.push(n * mass);
            }
        }
        expected
    }
}

/// Pearson's χ² test of observed against expected counts per cell (any binning, e.g. the
/// entries of a discrete distribution), with cells expecting fewer than 5 pooled.
///
/// `pdf_integral` is Σ expected / Σ observed. A single remaining cell (dof 0) passes only if its
/// count matches exactly; any sample in a cell expecting 0 fails the test (p = 0).
pub fn chi_square_counts(observed: &[f64], expected: &[f64]) -> ChiSquareOutcome {
    let (statistic, dof, impossible_samples) = pearson_statistic(observed, expected);
    let p_value = if impossible_samples > 0 {
        0.0
    } else if dof == 0 {
        f64::from(u8::from(statistic == 0.0))
    } else {
        statrs::function::gamma::gamma_ur(0.5 * dof as f64, 0.5 * statistic)
    };
    let total: f64 = observed.iter().sum();
    ChiSquareOutcome {
        statistic,
        dof,
        p_value,
        pdf_integral: expected.iter().sum::<f64>() / total.max(1.0),
        impossible_samples,
        declined_samples: 0,
    }
}

/// A uniform f32 in [0, 1) from the top 24 bits of a 64-bit word.
fn unit_f32(bits: u64) -> f32 {
    (bits >> 40) as f32 * (1.0 / (1u64 << 24) as f32)
}

/// Pearson's statistic with pooling of cells expecting fewer than [`MIN_EXPECTED`] samples.
/// Returns (χ², dof, samples seen in cells whose expected count is 0).
fn pearson_statistic(observed: &[f64], expected: &[f64]) -> (f64, usize, usize) {
    let mut order: Vec<usize> = (0..observed.len()).collect();
    order.sort_by(|&a, &b| expected[a].total_cmp(&expected[b]));
    let (mut statistic, mut cells, mut impossible) = (0.0, 0usize, 0usize);
    let (mut pooled_obs, mut pooled_exp) = (0.0, 0.0);
    for i in order {
        let (o, e) = (observed[i], expected[i]);
        if e <= 0.0 {
            impossible += o as usize;
        } else if e < MIN_EXPECTED || (pooled_exp > 0.0 && pooled_exp < MIN_EXPECTED) {
            pooled_obs += o;
            pooled_exp += e;
        } else {
            statistic += (o - e) * (o - e) / e;
            cells += 1;
        }
    }
    if pooled_exp > 0.0 {
        statistic += (pooled_obs - pooled_exp) * (pooled_obs - pooled_exp) / pooled_exp;
        cells += 1;
    }
    (statistic, cells.saturating_sub(1), impossible)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pooling_merges_small_cells() {
        let observed = [1.0, 2.0, 50.0, 50.0];
        let expected = [2.0, 2.0, 48.0, 52.0];
        let (stat, dof, impossible) = pearson_statistic(&observed, &expected);
        // Pool (3 observed vs 4 expected) reaches ≥ 5 only with the 48-cell added.
        let pooled = (53.0f64 - 52.0).powi(2) / 52.0;
        let last = (50.0f64 - 52.0).powi(2) / 52.0;
        assert!((stat - pooled - last).abs() < 1e-12, "{stat}");
        assert_eq!((dof, impossible), (1, 0));
    }

    #[test]
    fn samples_in_empty_cells_are_impossible() {
        let (_, _, impossible) = pearson_statistic(&[3.0, 10.0], &[0.0, 13.0]);
        assert_eq!(impossible, 3);
    }

    #[test]
    fn sidak_is_below_alpha_and_exact_for_one_case() {
        assert!((sidak_alpha(0.01, 1) - 0.01).abs() < 1e-15);
        assert!(sidak_alpha(0.01, 10) < 0.001006 && sidak_alpha(0.01, 10) > 0.001);
    }
}
