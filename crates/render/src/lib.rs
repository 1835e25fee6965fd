//! radiant-render: path tracing estimators over a scene, the film, and image output.
//!
//! - [`film`]: per-pixel weighted sample statistics (Σw, Σw², Σw·L, Σ(w·L)², Σw²·L, count,
//!   rejected non-finite samples) and the fixed tile grid;
//! - [`pixel_filter`]: the reconstruction filters (box, tent, Gaussian), splatted or importance
//!   sampled, and where camera samples land in a pixel; [`splat`]: adding a batch of samples to
//!   the film in an order independent of threads and passes;
//! - [`output`]: atomic writes, linear f32 EXR with render metadata (for resume and merge),
//!   8-bit sRGB PNG;
//! - [`guiding`]: the SD-tree of path guiding (Müller et al. 2017) and what a path records
//!   into it; [`training`]: its doubling training iterations before a guided render (loop
//!   integrator; the guide mixture is [`shading::guided`]);
//! - [`compare`]: RMSE, relMSE, mean absolute error, and a Šidák-corrected per-pixel z-test.
//!
//! - [`strategy`]: the sampling choices of a run (with the feature `fault-injection`, also the
//!   deliberate faults of negative-control tests); [`integrators`]: recursive v0 and the loop;
//!   [`shading`]: surface hits, BSDF dispatch by kind, direction and light sampling with MIS;
//! - [`render`](mod@render): the tiled, deterministic driver; [`progressive`]: the same render in
//!   passes of whole spp (cancel, checkpoint, resume), with [`control`]'s cancel flag and
//!   counters; [`merge`]: renders of other seeds summed by sample count.
//!
//! Radiance values are linear RGB throughout; only [`output::png`] encodes to sRGB.

pub mod compare;
pub mod control;
mod fault;
#[cfg(feature = "fault-injection")]
mod fault_kind;
pub mod film;
pub mod guiding;
pub mod integrators;
pub mod merge;
pub mod output;
pub mod pixel_filter;
pub mod progressive;
pub mod render;
pub mod settings;
pub mod shading;
pub mod splat;
pub mod strategy;
pub mod training;

pub use integrators::IntegratorKind;
pub use render::{RenderSettings, render};
pub use strategy::Strategy;
