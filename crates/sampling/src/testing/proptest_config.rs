//! A proptest configuration for statistical tests.

use proptest::test_runner::{Config, RngAlgorithm, RngSeed};

/// A proptest configuration running exactly `cases` cases from a fixed seed.
///
/// Statistical tests reject a correct sampler with probability α by design; a fixed seed makes
/// the drawn configurations, and so the verdict, repeatable in CI. Use the same `cases` as the
/// Šidák count in [`ChiSquareOutcome::passes`](crate::testing::ChiSquareOutcome::passes).
pub fn sidak_cases(cases: u32) -> Config {
    Config {
        cases,
        rng_algorithm: RngAlgorithm::ChaCha,
        rng_seed: RngSeed::Fixed(0x5241_4449_414e_5421),
        failure_persistence: None,
        max_shrink_iters: 0,
        ..Config::default()
    }
}
