//! Samplers: where the uniform numbers that drive every warp come from.
//!
//! - [`IndependentSampler`]: independent uniform numbers (xoshiro256++);
//! - [`SobolSampler`]: Owen-scrambled Sobol points, stratified over a pixel's samples in every
//!   1D and 2D request of its paths;
//! - [`PathSampler`]: either, chosen once per render, as one type the integrators store.
//!
//! Every sampler's stream is a function of (pixel, sample index, seed) alone, never of the
//! thread or the order in which samples are taken, so images are the same for any thread count.

mod independent;
mod path;
mod sobol;

pub use independent::IndependentSampler;
pub use path::PathSampler;
pub use sobol::{SobolDraw, SobolSampler, sobol_draw};

use glam::Vec2;

/// A source of uniform samples for one pixel sample's path.
pub trait Sampler {
    /// A uniform f32 in [0, 1).
    fn next_1d(&mut self) -> f32;

    /// Two uniform f32s in [0, 1)².
    #[inline]
    fn next_2d(&mut self) -> Vec2 {
        let x = self.next_1d();
        Vec2::new(x, self.next_1d())
    }

    /// A uniform f64 in [0, 1), with 53 random bits (for alias tables over many entries).
    fn next_f64(&mut self) -> f64;

    /// Two uniform f64s in [0, 1)², 53 bits each: one 2D draw (stratified jointly by a
    /// stratifying sampler), by default two [`Sampler::next_f64`] in order.
    #[inline]
    fn next_2d_f64(&mut self) -> (f64, f64) {
        let x = self.next_f64();
        (x, self.next_f64())
    }
}
