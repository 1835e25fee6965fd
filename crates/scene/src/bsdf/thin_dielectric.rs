//! The thin dielectric: a pane of glass of negligible thickness, reflecting or passing light
//! straight through, both Dirac deltas.

use super::BsdfSample;
use super::fresnel::fresnel_dielectric;
use super::local::mirror;
use glam::{Vec2, Vec3};

/// A thin dielectric sheet (Mitsuba 3's `thindielectric`): two parallel interfaces of relative
/// index `eta` so close together that a ray leaves where it entered. Light reflects into the
/// mirror direction with the reflectance R' of the pair, summed over every internal bounce, or
/// passes straight through (wi = −wo) with 1 − R': no refraction survives two parallel
/// interfaces, and no radiance scaling either (the medium is the same on both sides).
///
/// The sheet is the same from both sides, so it needs no inside/outside.
///
/// Invariant: `eta` > 0 and finite; the reflectance and transmittance are in [0, 1] per channel
/// (loaders validate).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThinDielectric {
    /// η_sheet/η_outside, the relative index of each of the two interfaces.
    pub eta: f32,
    /// A dimensionless RGB factor on the reflected lobe (Mitsuba's `specular_reflectance`).
    pub specular_reflectance: Vec3,
    /// A dimensionless RGB factor on the transmitted lobe (Mitsuba's `specular_transmittance`).
    pub specular_transmittance: Vec3,
}

/// The reflectance of a thin sheet whose interfaces reflect `r` each: the geometric series of
/// internal reflections R' = R + T²R + T²R³ + … = R + T²R/(1 − R²) with T = 1 − R, which is
/// 2R/(1 + R) (Mitsuba 3's `thindielectric`: `r *= 2 / (1 + r)`).
#[inline]
pub fn thin_sheet_reflectance(r: f32) -> f32 {
    2.0 * r / (1.0 + r)
}

impl ThinDielectric {
    /// R' at `cos_theta` = |cosθo|: each interface's Fresnel term F(|cosθo|, η), summed over
    /// the internal reflections.
    #[inline]
    fn reflectance(&self, cos_theta: f32) -> f32 {
        thin_sheet_reflectance(fresnel_dielectric(cos_theta, self.eta).0)
    }

    /// 0: a delta BSDF has no finite value at any (wo, wi).
    #[inline]
    pub fn eval(&self, _wo: Vec3, _wi: Vec3) -> Vec3 {
        Vec3::ZERO
    }

    /// The mirror direction with probability R' (u.x chooses), weight `specular_reflectance`;
    /// else straight through, wi = −wo, weight `specular_transmittance`. Pdf 1 and `is_delta`,
    /// by convention. `None` for wo on or below the surface.
    #[inline]
    pub fn sample(&self, wo: Vec3, u: Vec2) -> Option<BsdfSample> {
        if !(wo.z > 0.0) {
            return None;
        }
        let (wi, weight) = if u.x < self.reflectance(wo.z) {
            (mirror(wo), self.specular_reflectance)
        } else {
            (-wo, self.specular_transmittance)
        };
        Some(BsdfSample::delta(wi, weight))
    }

    /// 0: no solid-angle density exists for a delta lobe.
    #[inline]
    pub fn pdf(&self, _wo: Vec3, _wi: Vec3) -> f32 {
        0.0
    }

    /// R'·specular_reflectance + (1 − R')·specular_transmittance, the exact expected weight,
    /// clamped to [0, 1].
    #[inline]
    pub fn albedo(&self, wo: Vec3) -> Vec3 {
        if !(wo.z > 0.0) {
            return Vec3::ZERO;
        }
        let r = self.reflectance(wo.z);
        (r * self.specular_reflectance + (1.0 - r) * self.specular_transmittance)
            .clamp(Vec3::ZERO, Vec3::ONE)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pane() -> ThinDielectric {
        ThinDielectric {
            eta: 1.5046,
            specular_reflectance: Vec3::new(1.0, 0.8, 0.6),
            specular_transmittance: Vec3::new(0.5, 0.7, 0.9),
        }
    }

    /// The closed form equals the series summed term by term (R + T²R Σ R^2k).
    #[test]
    fn the_closed_form_sums_the_internal_reflections() {
        for r in [0.0f32, 0.04, 0.3, 0.9, 1.0] {
            let t = 1.0 - r;
            let series = r + (0..200).map(|k| t * t * r * r.powi(2 * k)).sum::<f32>();
            assert!((thin_sheet_reflectance(r) - series).abs() < 1e-5, "{r}");
        }
    }

    /// Straight through or mirrored, never refracted; reflection with probability R' (within
    /// 4σ), and a sampler using the single interface's F instead is rejected (negative control).
    #[test]
    fn transmits_straight_through_and_reflects_with_probability_r_prime() {
        let bsdf = pane();
        let n = 20_000;
        for theta in [0.0f32, 40.0, 75.0, 88.0] {
            let (st, ct) = theta.to_radians().sin_cos();
            let wo = Vec3::new(st * 0.6, st * 0.8, ct);
            let mut reflected = 0;
            for i in 0..n {
                let s = bsdf
                    .sample(wo, Vec2::new((i as f32 + 0.5) / n as f32, 0.2))
                    .unwrap();
                assert!(s.is_delta && s.pdf == 1.0);
                if s.wi.z > 0.0 {
                    assert_eq!(s.wi, Vec3::new(-wo.x, -wo.y, wo.z));
                    assert_eq!(s.weight, bsdf.specular_reflectance);
                    reflected += 1;
                } else {
                    assert_eq!(s.wi, -wo);
                    assert_eq!(s.weight, bsdf.specular_transmittance);
                }
            }
            let p = reflected as f64 / n as f64;
            let r1 = fresnel_dielectric(wo.z, bsdf.eta).0 as f64;
            let r = thin_sheet_reflectance(r1 as f32) as f64;
            let within = |f: f64| (p - f).abs() <= 4.0 * (f * (1.0 - f) / n as f64).sqrt() + 1e-4;
            assert!(within(r), "θ={theta}: {p} vs R' = {r}");
            assert!(
                !within(r1),
                "θ={theta}: {p} also passes one interface's F = {r1}"
            );
            let albedo = r as f32 * bsdf.specular_reflectance
                + (1.0 - r as f32) * bsdf.specular_transmittance;
            assert!((bsdf.albedo(wo) - albedo).abs().max_element() < 1e-6);
        }
    }

    #[test]
    fn a_delta_has_no_value_or_density_and_nothing_below() {
        let bsdf = pane();
        assert_eq!(bsdf.eval(Vec3::Z, -Vec3::Z), Vec3::ZERO);
        assert_eq!(bsdf.pdf(Vec3::Z, -Vec3::Z), 0.0);
        for wo in [Vec3::new(0.6, 0.0, -0.8), Vec3::X, Vec3::splat(f32::NAN)] {
            assert!(bsdf.sample(wo, Vec2::ZERO).is_none());
            assert_eq!(bsdf.albedo(wo), Vec3::ZERO);
        }
    }
}
