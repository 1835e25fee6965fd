//! Statistical test harness for sampling code, shared with the other crates' tests
//! (enable the `testing` feature).
//!
//! - [`ChiSquareTest`]: Pearson's χ² goodness-of-fit of a sampling routine against its pdf, the
//!   method of Mitsuba 3's and pbrt-v4's sampling tests.
//! - [`Domain`]s: the sphere (equal-area φ × cosθ cells), the sphere about an axis with cells
//!   concentrated on a narrow lobe ([`LobeDomain`]), the unit disk and a triangle.
//! - [`adaptive_simpson_2d`]: the quadrature that turns a pdf into expected cell counts.
//! - [`sidak_cases`]: a deterministic proptest configuration for multi-case statistical tests.

mod chi2;
mod domain;
mod lobe_domain;
mod proptest_config;
mod quadrature;

pub use chi2::{ChiSquareOutcome, ChiSquareTest, chi_square_counts, sidak_alpha};
pub use domain::{DiskDomain, Domain, SphereDomain, TriangleDomain};
pub use lobe_domain::LobeDomain;
pub use proptest_config::sidak_cases;
pub use quadrature::{adaptive_simpson, adaptive_simpson_2d};
