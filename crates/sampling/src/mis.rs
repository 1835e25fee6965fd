//! Multiple importance sampling weights (Veach 1997, ch. 9).
//!
//! Each technique i draws `count` samples with density `pdf` (all pdfs in the same measure).
//! The weights are computed in f64 after scaling by the largest n·p, so zeros, subnormals,
//! values up to f32::MAX and +inf give finite weights in [0, 1]:
//! - a technique with n = 0 takes no samples, so its n·p is 0 whatever its pdf (even +inf:
//!   the product is taken as 0, not as IEEE inf·0 = NaN);
//! - if some n·p is +inf, those techniques share the weight equally and the others get 0;
//! - if every n·p is 0 (or NaN, or negative), every weight is 0: no technique could have
//!   produced the sample, so it carries no estimate;
//! - otherwise the weights sum to 1 (to rounding).

/// One sampling technique in a MIS combination.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Technique {
    /// Number of samples the technique takes (Veach's n_i).
    pub count: u32,
    /// Its density at the sample being weighted (Veach's p_i(x)), in the shared measure.
    pub pdf: f32,
}

impl Technique {
    /// A technique taking one sample with density `pdf`.
    #[inline]
    pub fn one(pdf: f32) -> Self {
        Self { count: 1, pdf }
    }
}

/// Which heuristic combines the techniques.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Heuristic {
    /// w_i = n_i p_i / Σ_j n_j p_j (Veach 1997, eq. 9.4).
    Balance,
    /// w_i = (n_i p_i)² / Σ_j (n_j p_j)², the power heuristic with β = 2 (Veach 1997, eq. 9.8).
    Power,
}

/// The MIS weight of technique `i` among `techniques` under `heuristic`.
///
/// Selects, no branches, and always inlined (a fixed-size `techniques` unrolls), so that a lane
/// kernel calling [`weight2`] vectorises.
///
/// Panics if `i` is out of range.
#[inline(always)]
pub fn mis_weight(heuristic: Heuristic, i: usize, techniques: &[Technique]) -> f32 {
    let max = techniques.iter().map(|t| raw(*t)).fold(0.0, f64::max);
    let own = term(heuristic, raw(techniques[i]), max);
    let total: f64 = techniques
        .iter()
        .map(|t| term(heuristic, raw(*t), max))
        .sum();
    if total > 0.0 {
        (own / total) as f32
    } else {
        0.0
    }
}

/// Balance-heuristic weight of technique `i` (Veach 1997, eq. 9.4).
#[inline]
pub fn balance_heuristic(i: usize, techniques: &[Technique]) -> f32 {
    mis_weight(Heuristic::Balance, i, techniques)
}

/// Power-heuristic (β = 2) weight of technique `i` (Veach 1997, eq. 9.8).
#[inline]
pub fn power_heuristic(i: usize, techniques: &[Technique]) -> f32 {
    mis_weight(Heuristic::Power, i, techniques)
}

/// The weight of a one-sample technique with density `pdf_a` against one other with `pdf_b`:
/// the common two-strategy case of BSDF sampling against light sampling. Branch-free and
/// always inlined, as [`mis_weight`]: the wavefront's light-sample kernel calls it per lane.
#[inline(always)]
pub fn weight2(heuristic: Heuristic, pdf_a: f32, pdf_b: f32) -> f32 {
    mis_weight(
        heuristic,
        0,
        &[Technique::one(pdf_a), Technique::one(pdf_b)],
    )
}

/// n·p in f64, with non-positive and NaN densities as 0, and 0 for n = 0 whatever p is
/// (so n = 0, p = +inf is 0, not inf·0 = NaN).
#[inline(always)]
fn raw(t: Technique) -> f64 {
    let p = t.pdf as f64;
    if (p > 0.0) & (t.count > 0) {
        p * t.count as f64
    } else {
        0.0
    }
}

/// The term of a technique with n·p = `r` when the largest n·p is `max`: r / max scaled so the
/// largest is 1; if some n·p is +inf (`max` = +inf), 1 for the infinite ones and 0 for the
/// others; 0 when no technique has positive density (`max` = 0). Squared for the power
/// heuristic.
#[inline(always)]
fn term(heuristic: Heuristic, r: f64, max: f64) -> f64 {
    let x = if max == f64::INFINITY {
        f64::from(r == f64::INFINITY)
    } else if max > 0.0 {
        r / max
    } else {
        0.0
    };
    match heuristic {
        Heuristic::Balance => x,
        Heuristic::Power => x * x,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn pdf() -> impl Strategy<Value = f32> {
        prop_oneof![
            Just(0.0f32),
            Just(f32::MIN_POSITIVE / 4.0),
            Just(f32::from_bits(1)),
            (-30.0f32..30.0).prop_map(|e| 10f32.powf(e)),
            Just(f32::MAX),
            Just(f32::INFINITY),
        ]
    }

    /// Counts include 0 (a technique that takes no samples) so zero counts meet inf, huge and
    /// subnormal pdfs.
    fn count() -> impl Strategy<Value = u32> {
        prop_oneof![Just(0u32), 1u32..8]
    }

    fn techniques() -> impl Strategy<Value = Vec<Technique>> {
        proptest::collection::vec((count(), pdf()), 2..=4).prop_map(|v| {
            v.into_iter()
                .map(|(count, pdf)| Technique { count, pdf })
                .collect()
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(4096))]
        #[test]
        fn weights_are_finite_bounded_and_partition_unity(ts in techniques()) {
            for heuristic in [Heuristic::Balance, Heuristic::Power] {
                let w: Vec<f32> = (0..ts.len()).map(|i| mis_weight(heuristic, i, &ts)).collect();
                for &wi in &w {
                    prop_assert!(wi.is_finite() && (0.0..=1.0).contains(&wi), "{ts:?} {w:?}");
                }
                let sum: f64 = w.iter().map(|&x| x as f64).sum();
                if ts.iter().any(|t| t.count > 0 && t.pdf > 0.0) {
                    prop_assert!((sum - 1.0).abs() < 1e-6, "{ts:?} {w:?}");
                } else {
                    prop_assert_eq!(sum, 0.0);
                }
            }
        }

        #[test]
        fn balance_matches_the_textbook_formula_where_finite(ts in techniques()) {
            let terms: Vec<f64> = ts.iter().map(|t| t.count as f64 * t.pdf as f64).collect();
            let total: f64 = terms.iter().sum();
            for (i, term) in terms.iter().enumerate() {
                let naive = term / total;
                if naive.is_finite() {
                    let got = balance_heuristic(i, &ts) as f64;
                    prop_assert!((got - naive).abs() <= 1e-6 * naive.max(1e-30), "{ts:?}: {got} vs {naive}");
                }
            }
        }
    }

    #[test]
    fn power_heuristic_matches_veach() {
        let ts = [
            Technique { count: 1, pdf: 1.0 },
            Technique { count: 2, pdf: 0.5 },
        ];
        assert_eq!(power_heuristic(0, &ts), 0.5);
        let ts = [Technique::one(3.0), Technique::one(1.0)];
        assert!((power_heuristic(0, &ts) - 0.9).abs() < 1e-7);
        assert!((weight2(Heuristic::Balance, 3.0, 1.0) - 0.75).abs() < 1e-7);
    }

    #[test]
    fn infinite_pdfs_share_the_weight() {
        let ts = [
            Technique::one(f32::INFINITY),
            Technique::one(1.0),
            Technique::one(f32::INFINITY),
        ];
        assert_eq!(balance_heuristic(0, &ts), 0.5);
        assert_eq!(balance_heuristic(1, &ts), 0.0);
    }

    /// A technique that takes no samples gets weight 0 even at pdf = +inf (inf·0 must not
    /// become NaN and zero every weight), and the others still sum to 1.
    #[test]
    fn zero_count_techniques_get_no_weight_at_any_pdf() {
        for pdf in [f32::INFINITY, f32::MAX, f32::from_bits(1), 1.0] {
            let ts = [Technique { count: 0, pdf }, Technique::one(1.0)];
            for heuristic in [Heuristic::Balance, Heuristic::Power] {
                assert_eq!(mis_weight(heuristic, 0, &ts), 0.0, "{ts:?} {heuristic:?}");
                assert_eq!(mis_weight(heuristic, 1, &ts), 1.0, "{ts:?} {heuristic:?}");
            }
        }
    }

    /// Edge values of a density: signed zeros, a negative, the subnormal range, the largest
    /// finite, +inf and NaN.
    const EDGES: [f32; 10] = [
        0.0,
        -0.0,
        -1.0,
        f32::from_bits(1),
        f32::MIN_POSITIVE,
        0.3,
        f32::MAX,
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::NAN,
    ];

    #[test]
    fn weight2_at_edge_densities() {
        for heuristic in [Heuristic::Balance, Heuristic::Power] {
            let w = |a, b| weight2(heuristic, a, b);
            for &a in &EDGES {
                for &b in &EDGES {
                    let (wa, wb) = (w(a, b), w(b, a));
                    assert!((0.0..=1.0).contains(&wa), "{heuristic:?} {a} {b}: {wa}");
                    let positive = |p: f32| p > 0.0;
                    let sum = wa + wb;
                    if positive(a) || positive(b) {
                        assert!((sum - 1.0).abs() < 1e-6, "{heuristic:?} {a} {b}: {sum}");
                    } else {
                        assert_eq!((wa, wb), (0.0, 0.0), "{heuristic:?} {a} {b}");
                    }
                }
                // A positive density against none (0, −0, negative, −inf, NaN) takes it all.
                for none in [0.0, -0.0, -1.0, f32::NEG_INFINITY, f32::NAN] {
                    if a > 0.0 {
                        assert_eq!(w(a, none), 1.0, "{heuristic:?} {a} {none}");
                        assert_eq!(w(none, a), 0.0, "{heuristic:?} {none} {a}");
                    }
                }
            }
            // Equal densities share equally, even at the subnormal and largest ends and +inf.
            for p in [f32::from_bits(1), f32::MAX, f32::INFINITY] {
                assert_eq!(w(p, p), 0.5, "{heuristic:?} {p}");
            }
            // +inf takes everything from any finite density; a subnormal nearly nothing from 1.
            assert_eq!(w(f32::INFINITY, f32::MAX), 1.0);
            assert!(w(f32::from_bits(1), 1.0) <= f32::from_bits(1));
        }
        // Negative control: the two heuristics differ.
        assert_ne!(
            weight2(Heuristic::Balance, 0.3, 1.0),
            weight2(Heuristic::Power, 0.3, 1.0)
        );
    }
}
