//! Shared helpers for Radiant's cross-crate tests, and the bodies of the fuzz targets, so that
//! `cargo test` replays every input of `fuzz/corpus/` on the stable toolchain.

pub mod corpus;
pub mod films;
pub mod furnace_mean;
pub mod fuzz_bodies;
pub mod sphere_scenes;
pub mod split_furnace;
pub mod strategies;
