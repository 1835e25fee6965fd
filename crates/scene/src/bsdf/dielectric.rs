//! The smooth dielectric: Fresnel reflection and Snell refraction, both Dirac deltas.

use super::BsdfSample;
use super::fresnel::fresnel_dielectric;
use super::local::mirror;
use glam::{Vec2, Vec3};

/// A smooth interface between two dielectrics (Mitsuba 3's `dielectric`): glass, water.
///
/// The local frame's +z is the side of wo (as for every BSDF here), and `eta` = η_below/η_above
/// is the index on the far side over the index on wo's side: int_ior/ext_ior when wo is outside
/// (on the front), its reciprocal when wo is inside. [`Self::seen_from_inside`] gives the other
/// side's BSDF; `MaterialTable` files both, and shading picks by the side it hits.
///
/// Both lobes are Dirac deltas, so [`Self::eval`] and [`Self::pdf`] are 0: only
/// [`Self::sample`] produces its light transport.
///
/// Invariant: `eta` > 0 and finite; the reflectance and transmittance are in [0, 1] per channel
/// (loaders validate).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dielectric {
    /// η_t/η_i: the relative index of refraction across the interface from wo's side.
    pub eta: f32,
    /// A dimensionless RGB factor on the reflected lobe (Mitsuba's `specular_reflectance`).
    pub specular_reflectance: Vec3,
    /// A dimensionless RGB factor on the refracted lobe (Mitsuba's `specular_transmittance`).
    pub specular_transmittance: Vec3,
}

/// The refracted direction of `wo` (local frame, wo.z > 0) through an interface of relative
/// index `eta` = η_t/η_i, given cosθt from [`fresnel_dielectric`]: by Snell's law its tangential
/// part is −wo_t/η and it leaves below the surface, wi = (−wo.x/η, −wo.y/η, −cosθt)
/// (pbrt-v4 §9.3, `Refract`; Mitsuba's `refract`).
#[inline]
pub fn refract(wo: Vec3, eta: f32, cos_theta_t: f32) -> Vec3 {
    let s = eta.recip();
    Vec3::new(-s * wo.x, -s * wo.y, -cos_theta_t)
}

impl Dielectric {
    /// The same interface seen from the other side: η → 1/η, the same reflectance and
    /// transmittance (Mitsuba applies them on both sides).
    #[inline]
    pub fn seen_from_inside(&self) -> Self {
        Self {
            eta: self.eta.recip(),
            ..*self
        }
    }

    /// 0: a delta BSDF has no finite value at any (wo, wi).
    #[inline]
    pub fn eval(&self, _wo: Vec3, _wi: Vec3) -> Vec3 {
        Vec3::ZERO
    }

    /// Reflection with probability F(cosθo) (the exact Fresnel term, so under total internal
    /// reflection always), else refraction; u.x chooses. The delta and the choice cancel
    /// (Mitsuba 3's `dielectric`, pbrt-v4 §9.3): the reflected weight is
    /// `specular_reflectance`, the refracted one `specular_transmittance`/η², the radiance
    /// scaling (η_i/η_t)² of light compressed into a smaller solid angle as it enters the denser
    /// medium (Veach 1997 §5.2; Mitsuba's `eta_ti²` in radiance mode). Pdf 1 and `is_delta`, by
    /// convention. `None` for wo on or below the surface.
    #[inline]
    pub fn sample(&self, wo: Vec3, u: Vec2) -> Option<BsdfSample> {
        if !(wo.z > 0.0) {
            return None;
        }
        let (f, cos_t) = fresnel_dielectric(wo.z, self.eta);
        let (wi, weight) = if u.x < f {
            (mirror(wo), self.specular_reflectance)
        } else {
            let w = self.specular_transmittance / (self.eta * self.eta);
            (refract(wo, self.eta, cos_t), w)
        };
        Some(BsdfSample::delta(wi, weight))
    }

    /// 0: no solid-angle density exists for a delta lobe.
    #[inline]
    pub fn pdf(&self, _wo: Vec3, _wi: Vec3) -> f32 {
        0.0
    }

    /// The fraction of energy the interface passes on, F·specular_reflectance +
    /// (1 − F)·specular_transmittance, clamped to [0, 1]: 1 for a lossless interface. The
    /// radiance scaling 1/η² of the refracted weight is left out: it is no loss of energy, and
    /// it is undone on the way out of the medium.
    #[inline]
    pub fn albedo(&self, wo: Vec3) -> Vec3 {
        interface_albedo(
            wo,
            self.eta,
            self.specular_reflectance,
            self.specular_transmittance,
        )
    }
}

/// F(cosθo)·`reflectance` + (1 − F)·`transmittance` clamped to [0, 1], 0 for wo below the
/// surface: the energy a dielectric interface of relative index `eta` passes on (the radiance
/// scaling of the refracted weight is no loss). [`Dielectric::albedo`] and the rough
/// dielectric's estimate for roulette.
#[inline]
pub(crate) fn interface_albedo(wo: Vec3, eta: f32, reflectance: Vec3, transmittance: Vec3) -> Vec3 {
    if !(wo.z > 0.0) {
        return Vec3::ZERO;
    }
    let (f, _) = fresnel_dielectric(wo.z, eta);
    (f * reflectance + (1.0 - f) * transmittance).clamp(Vec3::ZERO, Vec3::ONE)
}

#[cfg(test)]
mod tests {
    use super::*;

    const GLASS: f32 = 1.5046;

    fn glass() -> Dielectric {
        Dielectric {
            eta: GLASS,
            specular_reflectance: Vec3::ONE,
            specular_transmittance: Vec3::ONE,
        }
    }

    fn wo_at(theta_deg: f32, phi_deg: f32) -> Vec3 {
        let (st, ct) = theta_deg.to_radians().sin_cos();
        let (sp, cp) = phi_deg.to_radians().sin_cos();
        Vec3::new(st * cp, st * sp, ct)
    }

    /// The refracted direction obeys Snell's law η_i sinθi = η_t sinθt, stays in the plane of
    /// incidence on the far side of the normal, is unit, and refracting it back from inside
    /// returns wo.
    #[test]
    fn refraction_obeys_snells_law() {
        for bsdf in [glass(), glass().seen_from_inside()] {
            for theta in [0.0f32, 10.0, 30.0, 40.0, 60.0, 85.0] {
                let wo = wo_at(theta, 35.0);
                let (f, cos_t) = fresnel_dielectric(wo.z, bsdf.eta);
                if f == 1.0 {
                    continue;
                }
                let s = bsdf.sample(wo, Vec2::new(0.999_999, 0.5)).unwrap();
                assert!(s.is_delta && s.pdf == 1.0);
                let wi = s.wi;
                assert!((wi.length() - 1.0).abs() < 1e-5, "{wi}");
                assert!(wi.z < 0.0 && (wi.z + cos_t).abs() < 1e-6);
                let sin_o = wo.truncate().length();
                let sin_i = wi.truncate().length();
                assert!((sin_o - bsdf.eta * sin_i).abs() < 1e-5, "θ={theta}");
                // Same plane, opposite azimuth: the tangential parts are antiparallel.
                assert!(wo.truncate().perp_dot(wi.truncate()).abs() < 1e-6);
                assert!(wo.truncate().dot(wi.truncate()) <= 0.0);
                // Back through the interface from the other side (frame flipped to −wi's side).
                let back_wo = Vec3::new(wi.x, wi.y, -wi.z);
                let (_, cos_back) = fresnel_dielectric(back_wo.z, bsdf.eta.recip());
                let back = refract(back_wo, bsdf.eta.recip(), cos_back);
                assert!((Vec3::new(back.x, back.y, -back.z) - wo).length() < 1e-5);
            }
        }
    }

    /// Seen from inside, beyond the critical angle arcsin(1/η), every u reflects, with weight 1.
    #[test]
    fn total_internal_reflection_reflects_every_sample() {
        let inside = glass().seen_from_inside();
        let critical = (1.0 / GLASS).asin().to_degrees();
        for theta in [critical + 0.1, 60.0, 89.0] {
            let wo = wo_at(theta, 200.0);
            for u in [0.0, 0.5, 0.999_999] {
                let s = inside.sample(wo, Vec2::new(u, 0.3)).unwrap();
                assert_eq!(s.wi, Vec3::new(-wo.x, -wo.y, wo.z));
                assert_eq!(s.weight, Vec3::ONE);
            }
            assert_eq!(inside.albedo(wo), Vec3::ONE);
        }
        // Just inside the critical angle, some light gets out.
        let wo = wo_at(critical - 0.5, 0.0);
        assert!(inside.sample(wo, Vec2::new(0.999_999, 0.0)).unwrap().wi.z < 0.0);
    }

    /// The reflected fraction of many stratified u is F (within 4σ of the binomial), for
    /// several angles on both sides; a sampler that picks reflection with the wrong side's
    /// F, F(cosθo, 1/η), is rejected by the same test at grazing angles (negative control).
    #[test]
    fn reflection_is_chosen_with_probability_f() {
        let n = 20_000;
        let reflected = |bsdf: &Dielectric, wo: Vec3| {
            (0..n)
                .filter(|&i| {
                    let u = Vec2::new((i as f32 + 0.5) / n as f32, 0.5);
                    bsdf.sample(wo, u).unwrap().wi.z > 0.0
                })
                .count() as f64
                / n as f64
        };
        let within =
            |p: f64, f: f64| (p - f).abs() <= 4.0 * (f * (1.0 - f) / n as f64).sqrt() + 1e-4;
        for bsdf in [glass(), glass().seen_from_inside()] {
            for theta in [0.0, 30.0, 41.0, 60.0, 80.0] {
                let wo = wo_at(theta, 10.0);
                let f = fresnel_dielectric(wo.z, bsdf.eta).0 as f64;
                let p = reflected(&bsdf, wo);
                assert!(within(p, f), "η={} θ={theta}: {p} vs F = {f}", bsdf.eta);
                // Negative control: the other side's Fresnel term is a different number.
                let wrong = fresnel_dielectric(wo.z, bsdf.eta.recip()).0 as f64;
                if theta >= 30.0 {
                    assert!(!within(p, wrong), "θ={theta}: {p} also passes F = {wrong}");
                }
            }
        }
    }

    /// Energy: E[weight] over the choice is F·R + (1 − F)·T/η² (the albedo up to the radiance
    /// scaling), and R + T = 1 with R = F, T = 1 − F the two lobes' shares; through the
    /// interface and back out the radiance scaling cancels, η² · 1/η² = 1.
    #[test]
    fn the_lobes_share_the_energy() {
        let bsdf = Dielectric {
            eta: 1.33,
            specular_reflectance: Vec3::new(0.9, 0.8, 0.7),
            specular_transmittance: Vec3::new(0.5, 0.6, 1.0),
        };
        let n = 10_000;
        for theta in [0.0, 45.0, 70.0, 88.0] {
            let wo = wo_at(theta, 0.0);
            let (f, _) = fresnel_dielectric(wo.z, bsdf.eta);
            let mut sum = Vec3::ZERO;
            let mut transmitted = 0;
            for i in 0..n {
                let s = bsdf
                    .sample(wo, Vec2::new((i as f32 + 0.5) / n as f32, 0.0))
                    .unwrap();
                sum += s.weight;
                transmitted += usize::from(s.wi.z < 0.0);
            }
            let t = transmitted as f32 / n as f32;
            assert!((f + t - 1.0).abs() < 2.0 / n as f32, "R + T = {}", f + t);
            let mean = sum / n as f32;
            let want = f * bsdf.specular_reflectance
                + (1.0 - f) * bsdf.specular_transmittance / (bsdf.eta * bsdf.eta);
            assert!((mean - want).abs().max_element() < 2e-4, "{mean} vs {want}");
            let albedo = f * bsdf.specular_reflectance + (1.0 - f) * bsdf.specular_transmittance;
            assert!((bsdf.albedo(wo) - albedo).abs().max_element() < 1e-6);
        }
        let inside = bsdf.seen_from_inside();
        let into = bsdf.sample(Vec3::Z, Vec2::new(0.99, 0.0)).unwrap().weight;
        let out = inside.sample(Vec3::Z, Vec2::new(0.99, 0.0)).unwrap().weight;
        let round_trip = into * out / (bsdf.specular_transmittance * bsdf.specular_transmittance);
        assert!((round_trip - Vec3::ONE).abs().max_element() < 1e-6);
    }

    #[test]
    fn a_delta_has_no_value_or_density_and_nothing_below() {
        let bsdf = glass();
        let wo = wo_at(30.0, 0.0);
        assert_eq!(bsdf.eval(wo, Vec3::new(-wo.x, -wo.y, wo.z)), Vec3::ZERO);
        assert_eq!(bsdf.pdf(wo, Vec3::new(-wo.x, -wo.y, wo.z)), 0.0);
        for wo in [Vec3::new(0.6, 0.0, -0.8), Vec3::X, Vec3::splat(f32::NAN)] {
            assert!(bsdf.sample(wo, Vec2::ZERO).is_none());
            assert_eq!(bsdf.albedo(wo), Vec3::ZERO);
        }
    }
}
