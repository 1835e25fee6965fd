//! Gauss–Legendre quadrature nodes, for the rough coating's tables.
//!
//! (The `gauss-quad` crate provides these too, but pulls in nalgebra for its other rules; the
//! Newton iteration below is the textbook method, Press et al., Numerical Recipes §4.6.)

/// The n nodes x_i ∈ (−1, 1) and weights w_i of the n-point Gauss–Legendre rule, exact for
/// polynomials of degree < 2n on [−1, 1]; Σ w_i = 2. Computed in f64 by Newton's method on the
/// Legendre polynomial P_n (three-term recurrence), from Tricomi's initial guesses
/// cos(π(i + 3/4)/(n + 1/2)); n ≥ 1.
pub(super) fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut x = (core::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut derivative = 1.0;
            // Newton converges quadratically from these guesses: a handful of steps reach the
            // f64 rounding level (1e-14), below which the step only oscillates.
            for _ in 0..32 {
                let (p, dp) = legendre(n, x);
                derivative = dp;
                let step = p / dp;
                x -= step;
                if step.abs() < 1e-14 {
                    break;
                }
            }
            let (_, dp) = legendre(n, x);
            if dp.is_finite() {
                derivative = dp;
            }
            (x, 2.0 / ((1.0 - x * x) * derivative * derivative))
        })
        .collect()
}

/// P_n(x) and P_n′(x), by (k + 1)P_{k+1} = (2k + 1)x P_k − k P_{k−1} and
/// P_n′ = n(x P_n − P_{n−1})/(x² − 1).
fn legendre(n: usize, x: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, x);
    if n == 0 {
        return (1.0, 0.0);
    }
    for k in 1..n {
        let p2 = ((2 * k + 1) as f64 * x * p1 - k as f64 * p0) / (k + 1) as f64;
        (p0, p1) = (p1, p2);
    }
    (p1, n as f64 * (x * p1 - p0) / (x * x - 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrates_polynomials_exactly() {
        for n in [1, 2, 5, 32, 128] {
            let rule = gauss_legendre(n);
            let total: f64 = rule.iter().map(|&(_, w)| w).sum();
            assert!((total - 2.0).abs() < 1e-12, "n={n}: Σw = {total}");
            // ∫ x^(2n−2) dx over [−1, 1] = 2/(2n − 1), exact for the rule.
            let k = 2 * n as i32 - 2;
            let got: f64 = rule.iter().map(|&(x, w)| w * x.powi(k)).sum();
            let want = 2.0 / (k as f64 + 1.0);
            assert!((got - want).abs() < 1e-12, "n={n}: {got} vs {want}");
            assert!(rule.iter().all(|&(x, w)| x.abs() < 1.0 && w > 0.0));
        }
    }

    #[test]
    fn a_non_polynomial_is_not_exact_with_one_node() {
        // Negative control: the 1-point rule misses ∫ x² = 2/3 (it gives 0).
        let rule = gauss_legendre(1);
        let got: f64 = rule.iter().map(|&(x, w)| w * x * x).sum();
        assert!((got - 2.0 / 3.0).abs() > 0.5);
    }
}
