//! Adaptive Simpson quadrature in one and two dimensions.

/// ∫_a^b f(x) dx by adaptive Simpson's rule (Lyness 1969), to absolute tolerance `eps`, with at
/// most `max_depth` halvings. It copes with the kinks and steps of pdfs with compact support.
pub fn adaptive_simpson(
    f: &mut dyn FnMut(f64) -> f64,
    a: f64,
    b: f64,
    eps: f64,
    max_depth: u32,
) -> f64 {
    let (fa, fm, fb) = (f(a), f(0.5 * (a + b)), f(b));
    let whole = simpson(a, b, fa, fm, fb);
    refine(f, [a, b], [fa, fm, fb], whole, eps, max_depth)
}

fn simpson(a: f64, b: f64, fa: f64, fm: f64, fb: f64) -> f64 {
    (b - a) / 6.0 * (fa + 4.0 * fm + fb)
}

fn refine(
    f: &mut dyn FnMut(f64) -> f64,
    [a, b]: [f64; 2],
    [fa, fm, fb]: [f64; 3],
    whole: f64,
    eps: f64,
    depth: u32,
) -> f64 {
    let m = 0.5 * (a + b);
    let (lm, rm) = (0.5 * (a + m), 0.5 * (m + b));
    let (flm, frm) = (f(lm), f(rm));
    let left = simpson(a, m, fa, flm, fm);
    let right = simpson(m, b, fm, frm, fb);
    let delta = left + right - whole;
    if depth == 0 || delta.abs() <= 15.0 * eps {
        return left + right + delta / 15.0;
    }
    refine(f, [a, m], [fa, flm, fm], left, 0.5 * eps, depth - 1)
        + refine(f, [m, b], [fm, frm, fb], right, 0.5 * eps, depth - 1)
}

/// ∫∫ f(x, y) over [x0, x1] × [y0, y1], by nested [`adaptive_simpson`] with `splits` × `splits`
/// initial sub-rectangles (so narrow peaks are not stepped over) and absolute tolerance `eps`.
pub fn adaptive_simpson_2d(
    f: &mut dyn FnMut(f64, f64) -> f64,
    [x0, x1]: [f64; 2],
    [y0, y1]: [f64; 2],
    splits: u32,
    eps: f64,
) -> f64 {
    const MAX_DEPTH: u32 = 8;
    let n = splits.max(1);
    let (dx, dy) = ((x1 - x0) / n as f64, (y1 - y0) / n as f64);
    let cell_eps = eps / (n * n) as f64;
    let mut total = 0.0;
    for j in 0..n {
        let (ya, yb) = (y0 + j as f64 * dy, y0 + (j + 1) as f64 * dy);
        for i in 0..n {
            let (xa, xb) = (x0 + i as f64 * dx, x0 + (i + 1) as f64 * dx);
            let mut row = |y: f64| {
                let inner_eps = cell_eps / (yb - ya).max(f64::MIN_POSITIVE);
                adaptive_simpson(&mut |x| f(x, y), xa, xb, inner_eps, MAX_DEPTH)
            };
            total += adaptive_simpson(&mut row, ya, yb, cell_eps, MAX_DEPTH);
        }
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrates_a_polynomial_exactly() {
        let got = adaptive_simpson(&mut |x| x * x * x - 2.0 * x, 0.0, 3.0, 1e-12, 10);
        assert!((got - (81.0 / 4.0 - 9.0)).abs() < 1e-10, "{got}");
    }

    #[test]
    fn integrates_a_step_accurately() {
        let got = adaptive_simpson(&mut |x| if x < 0.3 { 1.0 } else { 0.0 }, 0.0, 1.0, 1e-9, 30);
        assert!((got - 0.3).abs() < 1e-6, "{got}");
    }

    #[test]
    fn integrates_in_two_dimensions() {
        let got = adaptive_simpson_2d(&mut |x, y| x * y, [0.0, 2.0], [0.0, 1.0], 2, 1e-10);
        assert!((got - 1.0).abs() < 1e-9, "{got}");
    }
}
