//! radiant-sampling: the pure sampling math under Radiant's estimators.
//!
//! - [`warp`]: square-to-domain warps with their densities and inverses;
//! - [`frame`]: an orthonormal basis about a normal;
//! - [`guiding`]: the directional quadtree of path guiding (Müller et al. 2017) and its sampler;
//! - [`measure`]: area ↔ solid-angle pdf conversion;
//! - [`mis`]: balance and power heuristics for multiple importance sampling;
//! - [`discrete`]: a Walker–Vose alias table over non-negative weights;
//! - [`piecewise`]: piecewise-constant 1D and 2D densities sampled by CDF inversion;
//! - [`roulette`]: Russian-roulette survival policies;
//! - [`sampler`]: the sampler trait, the independent xoshiro256++ sampler and the
//!   Owen-scrambled Sobol sampler;
//! - `testing` (feature `testing`): the χ² goodness-of-fit harness for other crates' tests.
//!
//! Every pdf in this crate documents its measure: per steradian (solid angle), per unit area,
//! or discrete (a probability mass).

pub mod discrete;
pub mod frame;
pub mod guiding;
pub mod measure;
pub mod mis;
pub mod piecewise;
pub mod roulette;
pub mod sampler;
pub mod warp;

#[cfg(any(test, feature = "testing"))]
pub mod testing;
