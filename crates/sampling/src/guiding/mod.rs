//! Path guiding's directional distribution: the quadtree of Müller, Gross and Novák 2017,
//! "Practical Path Guiding for Efficient Light-Transport Simulation" (§3–4), with no scene
//! knowledge (the spatial tree that holds one quadtree per region lives in radiant-render).
//!
//! - [`cylindrical`]: the equal-area map between unit directions and the square
//!   (cosθ, φ) ∈ [0,1)², whose Jacobian is the constant 4π sr;
//! - [`flux_sum`]: fixed-point flux sums, exact and so independent of the order of records;
//! - [`quadtree`]: the adaptive quadtree over that square: record flux, train, refine by the
//!   flux threshold ρ, sample a direction with its pdf per steradian.

pub mod cylindrical;
pub mod flux_sum;
pub mod quadtree;

pub use cylindrical::{CYLINDRICAL_JACOBIAN, direction_to_square, square_to_direction};
pub use flux_sum::FluxSum;
pub use quadtree::{
    DEFAULT_MAX_DEPTH, DEFAULT_RHO, GuideSample, Quadtree, QuadtreeError, RefineParams,
};
