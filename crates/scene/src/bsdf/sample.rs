//! The result of sampling a BSDF.

use glam::Vec3;

/// An incident direction drawn from a BSDF, with its Monte Carlo weight.
///
/// Units and measures: `weight` is dimensionless (f in sr⁻¹ times cosθi, over a pdf in sr⁻¹);
/// `pdf` is per steradian for non-delta samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BsdfSample {
    /// The sampled incident direction, unit length, in the local shading frame (normal = +z),
    /// pointing away from the surface.
    pub wi: Vec3,
    /// f(wo, wi)·cosθi / pdf per RGB channel; for a delta sample the Dirac delta cancels and
    /// this is the reflectance of the delta lobe. Finite and ≥ 0.
    pub weight: Vec3,
    /// Solid-angle density of `wi` (sr⁻¹), finite and > 0. For delta samples it is 1.0 by
    /// convention (pbrt-v4) and must not be used for MIS.
    pub pdf: f32,
    /// Whether `wi` came from a Dirac delta lobe (a mirror): no other technique can produce it.
    pub is_delta: bool,
}

impl BsdfSample {
    /// A sample of a Dirac delta lobe: direction `wi`, the lobe's `weight` (the delta
    /// cancelled), pdf 1 by convention (pbrt-v4), `is_delta`.
    #[inline]
    pub fn delta(wi: Vec3, weight: Vec3) -> Self {
        Self {
            wi,
            weight,
            pdf: 1.0,
            is_delta: true,
        }
    }
}
