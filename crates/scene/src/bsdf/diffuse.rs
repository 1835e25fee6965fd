//! The Lambertian BRDF.

use super::BsdfSample;
use core::f32::consts::FRAC_1_PI;
use glam::{Vec2, Vec3};
use radiant_sampling::warp::{cosine_hemisphere_pdf, sample_cosine_hemisphere};

/// A Lambertian (ideal diffuse) reflector, f = albedo/π.
///
/// Invariant: `albedo` is the hemispherical reflectance per RGB channel, in [0, 1] for energy
/// conservation (loaders validate; values above 1 are evaluated as given).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Diffuse {
    /// Reflectance ρ per channel (dimensionless).
    pub albedo: Vec3,
}

impl Diffuse {
    /// f(wo, wi) = ρ/π per steradian (Lambert), for wo and wi above the surface; 0 otherwise.
    /// A select, always inlined: the wavefront's light-sample kernel calls it per lane.
    #[inline(always)]
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        let f = self.albedo * FRAC_1_PI;
        if wo.z > 0.0 && wi.z > 0.0 {
            f
        } else {
            Vec3::ZERO
        }
    }

    /// wi by cosine-weighted hemisphere sampling (Malley's method, pbrt-v4 §A.5.3), so the
    /// weight f·cosθi/pdf is exactly ρ. `None` when wo is below the surface or wi lands on the
    /// horizon (u on the disk's rim), where the pdf is 0.
    #[inline]
    pub fn sample(&self, wo: Vec3, u: Vec2) -> Option<BsdfSample> {
        let (sampled, bs) = self.sample_parts(wo, u);
        sampled.then_some(bs)
    }

    /// [`Self::sample`] without a branch: `(sampled, sample)`, `sampled` being its `Some`.
    /// Always inlined: the wavefront's continuation kernel calls it per lane.
    #[inline(always)]
    pub fn sample_parts(&self, wo: Vec3, u: Vec2) -> (bool, BsdfSample) {
        let wi = sample_cosine_hemisphere(u);
        let pdf = cosine_hemisphere_pdf(wi);
        let bs = BsdfSample {
            wi,
            weight: self.albedo,
            pdf,
            is_delta: false,
        };
        (wo.z > 0.0 && pdf > 0.0, bs)
    }

    /// The density of [`Self::sample`]: cosθi/π per steradian for wo, wi above the surface.
    /// A select, always inlined, as [`Self::eval`].
    #[inline(always)]
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let pdf = cosine_hemisphere_pdf(wi);
        if wo.z > 0.0 && wi.z > 0.0 { pdf } else { 0.0 }
    }

    /// The directional albedo ∫ f cosθi dωi = ρ (exact), clamped to [0, 1]. A select, always
    /// inlined (the continuation kernel's roulette calls it).
    #[inline(always)]
    pub fn albedo(&self, wo: Vec3) -> Vec3 {
        let a = self.albedo.clamp(Vec3::ZERO, Vec3::ONE);
        if wo.z > 0.0 { a } else { Vec3::ZERO }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_weight_and_pdf_agree() {
        let bsdf = Diffuse {
            albedo: Vec3::new(0.2, 0.5, 0.8),
        };
        let wo = Vec3::new(0.6, 0.0, 0.8);
        let s = bsdf.sample(wo, Vec2::new(0.3, 0.7)).unwrap();
        let f_cos = bsdf.eval(wo, s.wi) * s.wi.z;
        assert!((f_cos / bsdf.pdf(wo, s.wi) - s.weight).abs().max_element() < 1e-6);
        assert!((s.pdf - bsdf.pdf(wo, s.wi)).abs() < 1e-7);
        assert!(!s.is_delta);
    }

    #[test]
    fn below_the_surface_is_black() {
        let bsdf = Diffuse { albedo: Vec3::ONE };
        let (up, down) = (Vec3::Z, Vec3::new(0.0, 0.6, -0.8));
        assert_eq!(bsdf.eval(down, up), Vec3::ZERO);
        assert_eq!(bsdf.eval(up, down), Vec3::ZERO);
        assert_eq!(bsdf.pdf(up, down), 0.0);
        assert!(bsdf.sample(down, Vec2::splat(0.5)).is_none());
        assert!(
            bsdf.sample(up, Vec2::new(0.0, 0.5)).is_none(),
            "rim sample has pdf 0"
        );
    }
}
