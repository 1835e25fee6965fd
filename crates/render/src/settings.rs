//! What, with the scene, determines an image: the settings a render is run with. Its own module
//! (below the driver in `render.rs` and the integrators that both read it), so that no
//! integrator imports the driver that calls it.

use crate::integrators::IntegratorKind;
use crate::strategy::Strategy;

/// Side of the square tiles the image is split into (pixels): the unit of work of the driver,
/// the guide's training and the film's splatting bands.
pub const TILE_SIZE: u32 = 16;

/// Everything that, with the scene, determines an image.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RenderSettings {
    /// The estimator's sampling choices.
    pub strategy: Strategy,
    /// Which integrator.
    pub integrator: IntegratorKind,
    /// Samples per pixel to take.
    pub spp: u32,
    /// Index of the first sample (samples `first_sample .. first_sample + spp` are taken), so a
    /// render can be continued with fresh streams.
    pub first_sample: u32,
    /// Seed of every random stream.
    pub seed: u64,
    /// Worker threads; 0 means all cores.
    pub threads: usize,
}

impl Default for RenderSettings {
    fn default() -> Self {
        Self {
            strategy: Strategy::default(),
            integrator: IntegratorKind::default(),
            spp: 16,
            first_sample: 0,
            seed: 0,
            threads: 0,
        }
    }
}
