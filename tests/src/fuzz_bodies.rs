//! The checks each fuzz target runs on one input. They panic only when Radiant misbehaves.

use radiant_sampling::discrete::DiscreteDistribution;

/// Build an alias table from the input read as little-endian f64 weights (any bit pattern:
/// NaN, ±inf, negatives, subnormals), then sample it at u values drawn from the same bytes.
/// A table that builds must have Σ pmf = 1 and must sample only entries of positive weight.
pub fn discrete_distribution(data: &[u8]) {
    let weights: Vec<f64> = data
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().expect("chunks of 8")))
        .collect();
    let Ok(table) = DiscreteDistribution::new(&weights) else {
        return;
    };
    let sum: f64 = (0..table.len()).map(|i| table.pmf(i)).sum();
    assert!((sum - 1.0).abs() < 1e-9, "Σ pmf = {sum}");
    for (k, w) in weights.iter().enumerate() {
        let u = (k as f64 + 0.5) / weights.len() as f64;
        for u in [u, w.abs().fract(), 0.0, 1.0 - f64::EPSILON] {
            let (index, pmf) = table.sample(u);
            assert!(
                weights[index] > 0.0 && pmf > 0.0,
                "sampled zero-weight entry {index}"
            );
            assert_eq!(pmf, table.pmf(index));
        }
    }
}
