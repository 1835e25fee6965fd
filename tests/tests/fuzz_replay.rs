//! Replays every fuzz-corpus input through its target's body on the stable toolchain.

use radiant_tests::corpus::corpus_inputs;
use radiant_tests::fuzz_bodies;

#[test]
fn discrete_distribution_corpus() {
    let inputs = corpus_inputs("discrete_distribution");
    for (name, bytes) in &inputs {
        let result = std::panic::catch_unwind(|| fuzz_bodies::discrete_distribution(bytes));
        assert!(result.is_ok(), "corpus input {name} panicked");
    }
}
