//! sin and cos on [−π/4, π/4] by polynomials: branch-free f32 arithmetic that the compiler can
//! run SIMD across lanes, unlike libm's `sincosf` call. The warps use it wherever their angle is
//! reduced to that range, so every integrator gets the same bits from it.

/// (sin x, cos x) for |x| ≤ π/4, by Cephes' `sinf`/`cosf` minimax polynomials in x² (Moshier
/// 1989, "Methods and Programs for Mathematical Functions", cephes/single/sinf.c): sin x =
/// x + x³·P(x²), cos x = 1 − x²/2 + x⁴·Q(x²), evaluated by Horner's rule.
///
/// Accuracy (tested against f64 over the whole range): absolute error below 1.2e-7 for both,
/// about two f32 ulps of 1. Outside |x| ≤ π/4 the error grows; callers reduce the angle first.
#[inline(always)]
pub fn quarter_sin_cos(x: f32) -> (f32, f32) {
    let z = x * x;
    let sin = x + x * z * ((-1.951_529_6e-4 * z + 8.332_161e-3) * z - 1.666_665_5e-1);
    let cos = 1.0 - 0.5 * z + z * z * ((2.443_315_7e-5 * z - 1.388_731_6e-3) * z + 4.166_664_6e-2);
    (sin, cos)
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::FRAC_PI_4;

    /// The largest absolute error of `f` against f64 sin and cos over 2·10⁵ + 1 points of
    /// [−π/4, π/4] (both ends included).
    fn max_error(f: impl Fn(f32) -> (f32, f32)) -> (f64, f64) {
        let n = 200_000;
        let (mut es, mut ec) = (0.0f64, 0.0f64);
        for k in 0..=n {
            let x = (-FRAC_PI_4 + 2.0 * FRAC_PI_4 * k as f64 / n as f64) as f32;
            let (s, c) = f(x);
            let xd = x as f64;
            es = es.max((s as f64 - xd.sin()).abs());
            ec = ec.max((c as f64 - xd.cos()).abs());
        }
        (es, ec)
    }

    #[test]
    fn sin_and_cos_are_within_two_ulps_of_one_on_the_quarter_range() {
        let (es, ec) = max_error(quarter_sin_cos);
        assert!(es < 1.2e-7 && ec < 1.2e-7, "sin {es:e}, cos {ec:e}");
    }

    #[test]
    fn a_shorter_polynomial_fails_the_bound() {
        // Negative control: the same test rejects sin x ≈ x − x³/6, cos x ≈ 1 − x²/2 + x⁴/24.
        let (es, ec) = max_error(|x| {
            let z = x * x;
            (x - x * z / 6.0, 1.0 - 0.5 * z + z * z / 24.0)
        });
        assert!(!(es < 1.2e-7 && ec < 1.2e-7), "sin {es:e}, cos {ec:e}");
    }

    #[test]
    fn odd_and_even_and_exact_at_zero() {
        assert_eq!(quarter_sin_cos(0.0), (0.0, 1.0));
        for x in [0.1f32, 0.5, 0.785] {
            let ((s, c), (sn, cn)) = (quarter_sin_cos(x), quarter_sin_cos(-x));
            assert_eq!((s, c), (-sn, cn));
        }
    }
}
