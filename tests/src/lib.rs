//! Shared helpers for Radiant's cross-crate tests, and the bodies of the fuzz targets, so that
//! `cargo test` replays every input of `fuzz/corpus/` on the stable toolchain.

pub mod corpus;
pub mod furnace_mean;
pub mod fuzz_bodies;
pub mod strategies;
