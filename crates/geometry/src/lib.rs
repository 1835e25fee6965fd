//! radiant-geometry: the ray engine (SoA triangles, a CWBVH built with obvhs, SIMD traversal).
//!
//! This crate is under construction; see issue 3.
