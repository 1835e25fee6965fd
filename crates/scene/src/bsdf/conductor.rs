//! The smooth conductor: a Fresnel-weighted mirror, a Dirac delta in direction.

use super::local::mirror;
use super::{BsdfSample, Fresnel};
use glam::{Vec2, Vec3};

/// A perfectly smooth conductor (Mitsuba 3's `conductor`): it reflects wo into the mirror
/// direction (−wo.x, −wo.y, wo.z) with reflectance F(cosθo)·specular_reflectance.
///
/// Its BRDF is a Dirac delta, so [`Self::eval`] and [`Self::pdf`] are 0 for every pair of
/// directions: only [`Self::sample`] can produce its light transport.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conductor {
    /// The Fresnel term (a complex IOR, or none = 1).
    pub fresnel: Fresnel,
    /// A dimensionless RGB factor on the Fresnel reflectance, in [0, 1] for energy
    /// conservation (Mitsuba's `specular_reflectance`).
    pub specular_reflectance: Vec3,
}

impl Conductor {
    /// 0: a delta BRDF has no finite value at any (wo, wi).
    #[inline]
    pub fn eval(&self, _wo: Vec3, _wi: Vec3) -> Vec3 {
        Vec3::ZERO
    }

    /// The mirror direction wi = (−wo.x, −wo.y, wo.z), with the delta cancelled:
    /// weight = F(cosθo)·specular_reflectance, pdf 1 by convention (pbrt-v4), `is_delta`.
    /// `None` for wo on or below the surface. `u` is unused.
    #[inline]
    pub fn sample(&self, wo: Vec3, _u: Vec2) -> Option<BsdfSample> {
        (wo.z > 0.0).then(|| {
            BsdfSample::delta(
                mirror(wo),
                self.fresnel.eval(wo.z) * self.specular_reflectance,
            )
        })
    }

    /// 0: no solid-angle density exists for a delta lobe.
    #[inline]
    pub fn pdf(&self, _wo: Vec3, _wi: Vec3) -> f32 {
        0.0
    }

    /// F(cosθo)·specular_reflectance, the exact directional albedo, clamped to [0, 1].
    #[inline]
    pub fn albedo(&self, wo: Vec3) -> Vec3 {
        if wo.z > 0.0 {
            (self.fresnel.eval(wo.z) * self.specular_reflectance).clamp(Vec3::ZERO, Vec3::ONE)
        } else {
            Vec3::ZERO
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::fresnel::fresnel_conductor;
    use super::*;

    const GOLD_ETA: Vec3 = Vec3::new(0.143, 0.374, 1.442);
    const GOLD_K: Vec3 = Vec3::new(3.983, 2.386, 1.603);

    fn gold_mirror() -> Conductor {
        Conductor {
            fresnel: Fresnel::Conductor {
                eta: GOLD_ETA,
                k: GOLD_K,
            },
            specular_reflectance: Vec3::new(1.0, 0.9, 0.5),
        }
    }

    #[test]
    fn samples_the_mirror_direction_with_fresnel_weight() {
        let bsdf = gold_mirror();
        for wo in [
            Vec3::Z,
            Vec3::new(0.6, 0.0, 0.8),
            Vec3::new(-0.3, 0.4, (1.0f32 - 0.25).sqrt()),
            Vec3::new(0.0, 1.0, 1e-6).normalize(),
        ] {
            let s = bsdf.sample(wo, Vec2::new(0.3, 0.9)).unwrap();
            assert_eq!(s.wi, Vec3::new(-wo.x, -wo.y, wo.z));
            assert!(s.is_delta && s.pdf == 1.0);
            let f = Vec3::new(
                fresnel_conductor(wo.z, GOLD_ETA.x, GOLD_K.x),
                fresnel_conductor(wo.z, GOLD_ETA.y, GOLD_K.y),
                fresnel_conductor(wo.z, GOLD_ETA.z, GOLD_K.z),
            );
            assert!(
                (s.weight - f * bsdf.specular_reflectance)
                    .abs()
                    .max_element()
                    < 1e-6
            );
            assert!((bsdf.albedo(wo) - s.weight).abs().max_element() < 1e-6);
            assert_eq!(bsdf.eval(wo, s.wi), Vec3::ZERO);
            assert_eq!(bsdf.pdf(wo, s.wi), 0.0);
        }
    }

    #[test]
    fn fresnel_none_reflects_specular_reflectance() {
        let bsdf = Conductor {
            fresnel: Fresnel::None,
            specular_reflectance: Vec3::new(0.25, 0.5, 1.0),
        };
        let s = bsdf.sample(Vec3::new(0.0, 0.6, 0.8), Vec2::ZERO).unwrap();
        assert_eq!(s.weight, Vec3::new(0.25, 0.5, 1.0));
    }

    #[test]
    fn below_the_surface_gives_nothing() {
        let bsdf = gold_mirror();
        for wo in [Vec3::new(0.6, 0.0, -0.8), Vec3::X, Vec3::splat(f32::NAN)] {
            assert!(bsdf.sample(wo, Vec2::ZERO).is_none());
            assert_eq!(bsdf.albedo(wo), Vec3::ZERO);
        }
    }
}
