//! Helpers shared by Radiant's criterion benches.
#[cfg(feature = "embree")]
pub mod embree;
pub mod geometry_scenes;
