//! The sampler a path draws from, one of the kinds, as one type the integrators store.

use super::{IndependentSampler, Sampler, SobolSampler};
use glam::Vec2;

/// A path's sampler: independent or Owen-scrambled Sobol numbers. The kind is chosen once per
/// render (every path of a render has the same one), so the match per draw is predicted.
#[derive(Clone, Debug)]
pub enum PathSampler {
    /// [`IndependentSampler`].
    Independent(IndependentSampler),
    /// [`SobolSampler`].
    Sobol(SobolSampler),
}

impl PathSampler {
    /// Sample `sample_index` of pixel `pixel` under `seed`: Sobol if `sobol`, else independent.
    #[inline]
    pub fn new(sobol: bool, pixel: u64, sample_index: u64, seed: u64) -> Self {
        if sobol {
            Self::Sobol(SobolSampler::new(pixel, sample_index, seed))
        } else {
            Self::Independent(IndependentSampler::new(pixel, sample_index, seed))
        }
    }
}

impl Sampler for PathSampler {
    #[inline]
    fn next_1d(&mut self) -> f32 {
        match self {
            Self::Independent(s) => s.next_1d(),
            Self::Sobol(s) => s.next_1d(),
        }
    }

    #[inline]
    fn next_2d(&mut self) -> Vec2 {
        match self {
            Self::Independent(s) => s.next_2d(),
            Self::Sobol(s) => s.next_2d(),
        }
    }

    #[inline]
    fn next_f64(&mut self) -> f64 {
        match self {
            Self::Independent(s) => s.next_f64(),
            Self::Sobol(s) => s.next_f64(),
        }
    }

    #[inline]
    fn next_2d_f64(&mut self) -> (f64, f64) {
        match self {
            Self::Independent(s) => s.next_2d_f64(),
            Self::Sobol(s) => s.next_2d_f64(),
        }
    }
}
