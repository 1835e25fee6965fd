//! Helpers shared by Radiant's criterion benches.
pub mod geometry_scenes;
