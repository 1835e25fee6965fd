//! Path guiding's spatio-directional tree (SD-tree) of Müller, Gross and Novák 2017,
//! "Practical Path Guiding for Efficient Light-Transport Simulation": a binary tree over the
//! scene's bounds whose leaves each hold a directional quadtree
//! ([`radiant_sampling::guiding::Quadtree`]) of the incident flux there.
//!
//! - [`config`]: the training parameters (ρ, the spatial split constant c, depth and memory
//!   caps);
//! - [`records`]: a thread's or tile's flux records for one iteration, merged exactly;
//! - [`sd_tree`]: the tree, its lookup and sampling, and the end-of-iteration training;
//! - [`error`]: why the tree refuses a configuration, records or a refinement.
//!
//! This first slice is the data structure only; the integrators do not use it yet.

pub mod config;
pub mod error;
pub mod records;
pub mod sd_tree;

pub use config::GuidingConfig;
pub use error::GuidingError;
pub use records::GuideRecords;
pub use sd_tree::{IterationReport, SdTree};
