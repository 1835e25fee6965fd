//! Helpers shared by Radiant's criterion benches.
