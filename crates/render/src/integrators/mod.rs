//! The estimators. Each maps one camera ray and a sampler to a radiance sample, and all are
//! unbiased for the same image under every [`Strategy`].

use crate::pixel_filter::sample_film_position;
use crate::strategy::Strategy;
use radiant_geometry::Ray;
use radiant_sampling::sampler::Sampler;
use radiant_scene::Scene;

pub mod path_loop;
pub mod recursive_v0;
pub mod wavefront;

/// Which integrator renders. The default is the fastest correct one, the wavefront: it gives
/// the loop's image bit for bit under every [`Strategy`] (every direction,
/// direct-lighting, light-selection and roulette choice, both pixel filters), 1.3–1.9× faster
/// (the `render` bench, `docs/benchmarks.md`), so no strategy needs the loop.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum IntegratorKind {
    /// The lecture's recursive form with uniform hemisphere sampling.
    RecursiveV0,
    /// The lecture's loop form with throughput, NEE and MIS: the reference implementation.
    Loop,
    /// The same estimator as `Loop`, run a bounce at a time over a wave of paths in SoA
    /// columns ([`wavefront`]); bit-identical images. The default.
    #[default]
    Wavefront,
}

impl IntegratorKind {
    /// The name the command line uses.
    pub fn name(self) -> &'static str {
        match self {
            Self::RecursiveV0 => "recursive-v0",
            Self::Loop => "loop",
            Self::Wavefront => "wavefront",
        }
    }
}

/// The camera ray of one sample of pixel (x, y): the film position placed by `strategy`'s
/// reconstruction from the sampler's first two uniforms, then the camera's ray through it
/// (`Camera::sample_ray`: a thin lens draws two more).
#[inline]
pub fn camera_ray(
    scene: &Scene,
    strategy: &Strategy,
    x: u32,
    y: u32,
    sampler: &mut impl Sampler,
) -> Ray {
    let film_position = sample_film_position(strategy.placement(), x, y, sampler.next_2d());
    let (origin, direction) = scene.camera.sample_ray(film_position, sampler);
    Ray::new(origin, direction)
}
