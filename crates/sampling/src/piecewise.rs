//! Piecewise-constant distributions on [0, 1) and [0, 1)², sampled by inverting their CDFs
//! (pbrt-v4 §A.4.1–A.4.2, `PiecewiseConstant1D` and `PiecewiseConstant2D`; pbrt-v3 §13.3.1 and
//! §13.6.7, `Distribution1D` / `Distribution2D`): the 2D one is a marginal distribution over
//! rows times a conditional distribution within each row.

use glam::Vec2;

/// Why a set of weights cannot make a piecewise-constant distribution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PiecewiseError {
    /// No bins.
    Empty,
    /// A weight is negative, NaN or infinite.
    BadWeight,
    /// Every weight is zero.
    AllZero,
}

/// A piecewise-constant density on [0, 1) with `n` equal bins.
///
/// Invariants: `func[i]` ≥ 0 and finite; `cdf` has n + 1 entries, `cdf[0]` = 0, `cdf[n]` = 1,
/// non-decreasing; `integral` = Σ func / n > 0, or 0 for an all-zero function, whose `cdf` is
/// then uniform (i/n) so that sampling it stays defined. The density of x in bin i is
/// `func[i] / integral` (per unit length).
#[derive(Clone, Debug)]
pub struct PiecewiseConstant1D {
    func: Vec<f32>,
    cdf: Vec<f64>,
    integral: f64,
}

impl PiecewiseConstant1D {
    /// The density proportional to `func` (finite and ≥ 0; all zero gives the uniform sampler
    /// with `integral` 0).
    pub fn new(func: &[f32]) -> Result<Self, PiecewiseError> {
        let n = func.len();
        if n == 0 {
            return Err(PiecewiseError::Empty);
        }
        if func.iter().any(|&f| !(f.is_finite() && f >= 0.0)) {
            return Err(PiecewiseError::BadWeight);
        }
        let mut cdf = Vec::with_capacity(n + 1);
        cdf.push(0.0);
        let mut sum = 0.0f64;
        for &f in func {
            sum += f as f64 / n as f64;
            cdf.push(sum);
        }
        let integral = sum;
        if integral > 0.0 {
            for c in &mut cdf[1..] {
                *c /= integral;
            }
        } else {
            for (i, c) in cdf.iter_mut().enumerate() {
                *c = i as f64 / n as f64;
            }
        }
        cdf[n] = 1.0;
        Ok(Self {
            func: func.to_vec(),
            cdf,
            integral,
        })
    }

    /// Number of bins.
    #[inline]
    pub fn len(&self) -> usize {
        self.func.len()
    }

    /// Always false: construction rejects an empty function.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.func.is_empty()
    }

    /// ∫₀¹ of the (unnormalised) function: Σ func / n.
    #[inline]
    pub fn integral(&self) -> f64 {
        self.integral
    }

    /// The (unnormalised) function's value in bin `i`.
    #[inline]
    pub fn func(&self, i: usize) -> f32 {
        self.func[i]
    }

    /// A point x ∈ [0, 1) from uniform `u` by inverting the CDF, its bin, and its density
    /// (per unit length; 0 only for an all-zero function).
    #[inline]
    pub fn sample(&self, u: f32) -> (f32, usize, f32) {
        let n = self.func.len();
        let u = (u as f64).clamp(0.0, 1.0);
        // The last bin i with cdf[i] ≤ u (partition_point: the first with cdf > u, minus one).
        let i = (self.cdf.partition_point(|&c| c <= u).max(1) - 1).min(n - 1);
        let (c0, c1) = (self.cdf[i], self.cdf[i + 1]);
        let du = if c1 > c0 { (u - c0) / (c1 - c0) } else { 0.0 };
        let x = ((i as f64 + du.clamp(0.0, 1.0)) / n as f64).min(prev_one());
        (x as f32, i, self.pdf_of_bin(i))
    }

    /// The density (per unit length) in bin `i`: `func[i] / integral` (1 for an all-zero
    /// function, whose sampler is uniform).
    #[inline]
    pub fn pdf_of_bin(&self, i: usize) -> f32 {
        if self.integral > 0.0 {
            (self.func[i] as f64 / self.integral) as f32
        } else {
            1.0
        }
    }

    /// The bin of x ∈ [0, 1] (clamped).
    #[inline]
    pub fn bin_of(&self, x: f32) -> usize {
        let n = self.func.len();
        ((x.max(0.0) * n as f32) as usize).min(n - 1)
    }

    /// The density (per unit length) at x.
    #[inline]
    pub fn pdf(&self, x: f32) -> f32 {
        self.pdf_of_bin(self.bin_of(x))
    }
}

/// The largest f64 below 1, so that a sample stays in [0, 1).
#[inline(always)]
fn prev_one() -> f64 {
    1.0 - f64::EPSILON / 2.0
}

/// A piecewise-constant density on [0, 1)² over an `nx` × `ny` grid of equal cells: the marginal
/// over rows (y) of the rows' integrals, times the conditional within each row (x).
///
/// Invariants: `conditional` has `ny` rows of `nx` bins; `marginal` has `ny` bins whose
/// function is the rows' integrals, and a positive integral. The density of (x, y) per unit
/// area is f(x, y) / ∫f = `func[row][col] / marginal.integral()`.
#[derive(Clone, Debug)]
pub struct PiecewiseConstant2D {
    conditional: Vec<PiecewiseConstant1D>,
    marginal: PiecewiseConstant1D,
}

impl PiecewiseConstant2D {
    /// The density proportional to `func`, `nx` values per row, row-major (row y = cells
    /// `func[y·nx .. (y+1)·nx]`); finite, ≥ 0 and not all zero.
    pub fn new(func: &[f32], nx: usize) -> Result<Self, PiecewiseError> {
        if nx == 0 || func.is_empty() || !func.len().is_multiple_of(nx) {
            return Err(PiecewiseError::Empty);
        }
        let conditional = func
            .chunks_exact(nx)
            .map(PiecewiseConstant1D::new)
            .collect::<Result<Vec<_>, _>>()?;
        let rows: Vec<f32> = conditional.iter().map(|c| c.integral() as f32).collect();
        let marginal = PiecewiseConstant1D::new(&rows)?;
        if !(marginal.integral() > 0.0) {
            return Err(PiecewiseError::AllZero);
        }
        Ok(Self {
            conditional,
            marginal,
        })
    }

    /// Cells along x and y.
    #[inline]
    pub fn resolution(&self) -> [usize; 2] {
        [self.conditional[0].len(), self.conditional.len()]
    }

    /// A point of [0, 1)² from uniform `u` (the row from `u.y` by the marginal, the column from
    /// `u.x` by the row's conditional) and its density per unit area, f/∫f (pbrt-v4
    /// `PiecewiseConstant2D::Sample`).
    #[inline]
    pub fn sample(&self, u: Vec2) -> (Vec2, f32) {
        let (y, row, _) = self.marginal.sample(u.y);
        let (x, col, _) = self.conditional[row].sample(u.x);
        (Vec2::new(x, y), self.pdf_of_cell(col, row))
    }

    /// The density per unit area at `p` ∈ [0, 1]² (clamped into the grid).
    #[inline]
    pub fn pdf(&self, p: Vec2) -> f32 {
        let row = self.marginal.bin_of(p.y);
        let col = self.conditional[row].bin_of(p.x);
        self.pdf_of_cell(col, row)
    }

    /// The density per unit area in cell (`col`, `row`): func / ∫func.
    #[inline]
    fn pdf_of_cell(&self, col: usize, row: usize) -> f32 {
        (self.conditional[row].func(col) as f64 / self.marginal.integral()) as f32
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::chi_square_counts;
    use rand_core::{Rng, SeedableRng};
    use rand_xoshiro::Xoshiro256PlusPlus;

    #[test]
    fn bad_weights_are_refused() {
        assert_eq!(
            PiecewiseConstant1D::new(&[]).unwrap_err(),
            PiecewiseError::Empty
        );
        assert_eq!(
            PiecewiseConstant1D::new(&[1.0, f32::NAN]).unwrap_err(),
            PiecewiseError::BadWeight
        );
        assert_eq!(
            PiecewiseConstant1D::new(&[1.0, -1.0]).unwrap_err(),
            PiecewiseError::BadWeight
        );
        assert_eq!(
            PiecewiseConstant2D::new(&[0.0; 6], 3).unwrap_err(),
            PiecewiseError::AllZero
        );
        assert_eq!(
            PiecewiseConstant2D::new(&[1.0; 5], 3).unwrap_err(),
            PiecewiseError::Empty
        );
    }

    #[test]
    fn pdf_integrates_to_one_and_samples_stay_in_their_cells() {
        let func = [0.0, 1.0, 3.0, 0.5, 2.0, 0.0, 0.0, 0.0, 0.0, 4.0, 1.0, 1.0];
        let d = PiecewiseConstant2D::new(&func, 4).unwrap();
        let integral: f64 = (0..12)
            .map(|c| {
                let p = Vec2::new((c % 4) as f32 + 0.5, (c / 4) as f32 + 0.5) / Vec2::new(4.0, 3.0);
                d.pdf(p) as f64 / 12.0
            })
            .sum();
        assert!((integral - 1.0).abs() < 1e-6, "{integral}");
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
        for _ in 0..10_000 {
            let u = Vec2::new(unit(rng.next_u64()), unit(rng.next_u64()));
            let (p, pdf) = d.sample(u);
            assert!(p.cmpge(Vec2::ZERO).all() && p.cmplt(Vec2::ONE).all(), "{p}");
            assert!(pdf > 0.0);
            assert_eq!(pdf, d.pdf(p), "{p}");
        }
    }

    fn unit(bits: u64) -> f32 {
        (bits >> 40) as f32 * (1.0 / (1u64 << 24) as f32)
    }

    /// Cell frequencies against func/Σfunc (χ²), and against a wrong function (one cell's
    /// weight doubled): the control is rejected.
    #[test]
    fn cell_frequencies_follow_the_function() {
        let func: Vec<f32> = (0..40).map(|i| ((i * 7) % 11) as f32).collect();
        let d = PiecewiseConstant2D::new(&func, 8).unwrap();
        let total: f32 = func.iter().sum();
        let draws = 400_000;
        let mut counts = vec![0.0; 40];
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(9);
        for _ in 0..draws {
            let u = Vec2::new(unit(rng.next_u64()), unit(rng.next_u64()));
            let (p, _) = d.sample(u);
            let (c, r) = ((p.x * 8.0) as usize, (p.y * 5.0) as usize);
            counts[r * 8 + c] += 1.0;
        }
        let expected: Vec<f64> = func
            .iter()
            .map(|&f| draws as f64 * (f / total) as f64)
            .collect();
        let ok = chi_square_counts(&counts, &expected);
        assert!(ok.passes(0.01, 2), "{ok}");
        let mut wrong_func = func.clone();
        wrong_func[13] *= 2.0;
        let wrong_total: f32 = wrong_func.iter().sum();
        let wrong: Vec<f64> = wrong_func
            .iter()
            .map(|&f| draws as f64 * (f / wrong_total) as f64)
            .collect();
        let bad = chi_square_counts(&counts, &wrong);
        assert!(!bad.passes(0.01, 2), "{bad}");
    }
}
