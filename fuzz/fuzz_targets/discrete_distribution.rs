//! Hostile weights for the alias table: construction must return Ok or Err, never panic, and a
//! table that builds must only ever sample entries of positive weight.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    radiant_tests::fuzz_bodies::discrete_distribution(data);
});
