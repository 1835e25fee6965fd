//! Shared helpers for Radiant's cross-crate tests and fuzz-corpus replay.
