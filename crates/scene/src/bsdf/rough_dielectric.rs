//! The rough dielectric: microfacet reflection and transmission through a rough interface
//! between two dielectrics (Walter, Marschner, Li and Torrance 2007, "Microfacet Models for
//! Refraction through Rough Surfaces"), as Mitsuba 3's `roughdielectric`.

use super::fresnel::fresnel_dielectric;
use super::local::{half_vector, reflect};
use super::rough_conductor::clamp_alpha;
use super::{BsdfSample, MicrofacetDistribution};
use glam::{Vec2, Vec3};

/// A rough interface between two dielectrics (Mitsuba 3's `roughdielectric`, isotropic): rough
/// glass, frosted water.
///
/// With wo on the +z side (as for every BSDF here), the microfacet normal m of a pair (wo, wi)
/// is the half vector of a reflection (wi.z > 0) and the generalised half vector
/// m ∝ −(η_o wo + η_i wi) of a transmission (wi.z < 0), oriented to m.z > 0 (Walter et al.
/// 2007, eq. 16; η_o is the index on wo's side, η_i on wi's, so with η = η_i/η_o this is
/// m ∝ ±(wo + η wi)). Then, with F = F(wo·m) the dielectric Fresnel term of the microfacet,
/// D the distribution and G = G1(wo, m)·G1(wi, m) Smith's separable masking-shadowing
/// (eq. 23):
/// - reflection: f_r = F·D·G / (4 cosθo cosθi) · specular_reflectance (eq. 20);
/// - transmission: f_t = |wi·m||wo·m| / (cosθo |cosθi|) · (1 − F)·D·G / (wo·m + η wi·m)² ·
///   specular_transmittance (eq. 21 with η_o² moved into the denominator: Walter's f_t times
///   the radiance scaling (η_o/η_i)² that Mitsuba applies in radiance mode, the same 1/η² as
///   the smooth [`Dielectric`](super::Dielectric)'s refracted weight).
///
/// The sides: as for [`Dielectric`](super::Dielectric), `eta` is relative to wo's side
/// (int_ior/ext_ior seen from outside, its reciprocal from inside, [`Self::seen_from_inside`]),
/// and `MaterialTable` files both rows. Below the surface wo gives 0 and no sample.
///
/// Invariants: `alpha` ∈ [1e-4, 1] (the methods clamp it, as
/// [`RoughConductor`](super::RoughConductor) does; NaN as 1e-4); `eta` > 0, finite and ≠ 1 (loaders validate:
/// at η = 1 the transmission lobe is a delta); the reflectance and transmittance are
/// dimensionless RGB factors in [0, 1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoughDielectric {
    /// The distribution of microfacet normals.
    pub distribution: MicrofacetDistribution,
    /// Roughness α ∈ [1e-4, 1].
    pub alpha: f32,
    /// η = η_i/η_o: the index on the far side over the index on wo's side.
    pub eta: f32,
    /// RGB factor on the reflected lobe (Mitsuba's `specular_reflectance`).
    pub specular_reflectance: Vec3,
    /// RGB factor on the transmitted lobe (Mitsuba's `specular_transmittance`).
    pub specular_transmittance: Vec3,
}

/// The microfacet normal of a pair (wo, wi) and the cosines with it: `(m, wo·m, wi·m, |h|²)`
/// where h is the unnormalised (generalised) half vector (|h|² is 4(wo·m)² for a reflection
/// and (wo·m + η wi·m)² for a transmission), or `None` where m is undefined (h = 0) or lies in
/// the tangent plane.
#[inline]
fn microfacet_normal(wo: Vec3, wi: Vec3, eta: f32) -> Option<(Vec3, f32, f32, f32)> {
    if wi.z > 0.0 {
        // The symmetric cosine of `half_vector` keeps F(wo·m) and f_r reciprocal at grazing.
        let (m, cos) = half_vector(wo, wi)?;
        return (m.z > 0.0).then_some((m, cos, cos, 4.0 * cos * cos));
    }
    let h = wo + eta * wi;
    let len2 = h.length_squared();
    if !(len2 > 0.0) {
        return None;
    }
    let m = h * len2.sqrt().recip();
    let m = if m.z < 0.0 { -m } else { m };
    (m.z > 0.0).then(|| (m, wo.dot(m), wi.dot(m), len2))
}

impl RoughDielectric {
    /// A rough dielectric with α clamped into [1e-4, 1] (NaN becomes 1e-4).
    pub fn new(
        distribution: MicrofacetDistribution,
        alpha: f32,
        eta: f32,
        specular_reflectance: Vec3,
        specular_transmittance: Vec3,
    ) -> Self {
        Self {
            distribution,
            alpha: clamp_alpha(alpha),
            eta,
            specular_reflectance,
            specular_transmittance,
        }
    }

    /// The same interface seen from the other side: η → 1/η, the same roughness, reflectance
    /// and transmittance (Mitsuba applies them on both sides).
    #[inline]
    pub fn seen_from_inside(&self) -> Self {
        Self {
            eta: self.eta.recip(),
            ..*self
        }
    }

    /// α clamped into the supported range, whatever the public field holds.
    #[inline(always)]
    fn alpha(&self) -> f32 {
        clamp_alpha(self.alpha)
    }

    /// G(wo, wi, m)/(cosθo |cosθi|) = (G1/cos)(wo)·(G1/cos)(wi) (Walter et al. 2007, eq. 23),
    /// finite at grazing; 0 where either direction sees the back of m (G1's χ⁺: wo·m > 0, and
    /// wi·m of the sign of wi.z). A transmitted wi is mirrored through the origin, which keeps
    /// its |tanθ| and the sign of (wi·m)·wi.z that G1 tests.
    #[inline]
    fn g_over_cos(&self, wo: Vec3, wi: Vec3, m: Vec3) -> f32 {
        let (dist, alpha) = (self.distribution, self.alpha());
        let wi_up = if wi.z < 0.0 { -wi } else { wi };
        dist.g1_over_cos(alpha, wo, m) * dist.g1_over_cos(alpha, wi_up, m)
    }

    /// f(wo, wi) per steradian (not multiplied by |cosθi|): f_r for wi above the surface, f_t
    /// below it (Walter et al. 2007, eqs. 20 and 21; see the type's docs). 0 for wo on or below
    /// the surface, wi in the tangent plane, or a pair whose microfacet normal either direction
    /// sees from behind. Finite for unit inputs (the transmission denominator is |h|² ≥
    /// (1 − η)²).
    #[inline]
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        if !(wo.z > 0.0) || wi.z == 0.0 {
            return Vec3::ZERO;
        }
        let Some((m, wo_m, wi_m, len2)) = microfacet_normal(wo, wi, self.eta) else {
            return Vec3::ZERO;
        };
        if !(wo_m > 0.0 && wi_m * wi.z > 0.0) {
            return Vec3::ZERO;
        }
        let d_g = self.distribution.d(self.alpha(), m) * self.g_over_cos(wo, wi, m);
        let (f, _) = fresnel_dielectric(wo_m, self.eta);
        let value = if wi.z > 0.0 {
            self.specular_reflectance * (f * d_g * 0.25)
        } else {
            self.specular_transmittance * ((1.0 - f) * d_g * (wo_m * -wi_m / len2))
        };
        if value.is_finite() { value } else { Vec3::ZERO }
    }

    /// The density of m as [`Self::sample`] draws it (per steradian of m):
    /// [`MicrofacetDistribution::pdf_m`], GGX's visible normals or Beckmann's D(m)·cosθm.
    #[inline]
    fn pdf_m(&self, wo: Vec3, m: Vec3) -> f32 {
        self.distribution.pdf_m(self.alpha(), wo, m)
    }

    /// The density of [`Self::sample`] per steradian of wi: the lobe's probability times the
    /// density of m times the jacobian dωm/dωi of the (generalised) half vector (Walter et al.
    /// 2007, eqs. 38–39 with eqs. 14 and 17):
    /// - reflection: F(wo·m)·pdf_m(m) / (4 wo·m);
    /// - transmission: (1 − F(wo·m))·pdf_m(m)·η²|wi·m| / (wo·m + η wi·m)².
    ///
    /// pdf_m is GGX's visible-normal density G1(wo, m)(wo·m)D(m)/cosθo (Heitz 2018) or
    /// Beckmann's D(m)cosθm (eq. 28). 0 where [`Self::eval`] is 0 by the side tests; finite.
    #[inline]
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if !(wo.z > 0.0) || wi.z == 0.0 {
            return 0.0;
        }
        let Some((m, wo_m, wi_m, len2)) = microfacet_normal(wo, wi, self.eta) else {
            return 0.0;
        };
        if !(wo_m > 0.0 && wi_m * wi.z > 0.0) {
            return 0.0;
        }
        let (f, _) = fresnel_dielectric(wo_m, self.eta);
        let pdf = if wi.z > 0.0 {
            f * self.reflection_density(wo, m, wo_m)
        } else {
            (1.0 - f) * self.pdf_m(wo, m) * (self.eta * self.eta * -wi_m / len2)
        };
        finite_density(pdf)
    }

    /// pdf_m(m)/(4 wo·m), the density of a reflection off m per steradian of wi (eq. 14); for
    /// GGX in the cancelled form G1(wo, m)·D(m)/(4 cosθo), finite as wo·m → 0.
    #[inline]
    fn reflection_density(&self, wo: Vec3, m: Vec3, wo_m: f32) -> f32 {
        let (dist, alpha) = (self.distribution, self.alpha());
        match dist {
            MicrofacetDistribution::Ggx => 0.25 * dist.g1_over_cos(alpha, wo, m) * dist.d(alpha, m),
            MicrofacetDistribution::Beckmann => self.pdf_m(wo, m) / (4.0 * wo_m),
        }
    }

    /// A direction by Walter et al. 2007, §5.3 (Mitsuba 3's `roughdielectric::sample`): a
    /// microfacet normal m from u ([`MicrofacetDistribution::sample_m`]: GGX's visible normals
    /// of wo, Heitz 2018; Beckmann's D(m)·cosθm, eq. 28), then reflection off m with
    /// probability F(wo·m) (chosen by `u_lobe`, a third uniform independent of u: F depends on
    /// m, so u cannot be reused for the choice), else refraction through m (eq. 40:
    /// wi = (wo·m/η − cosθt)·m − wo/η; total internal reflection has F = 1). The choice's
    /// probability cancels against F or 1 − F in f, so the weight f·|cosθi|/pdf is
    /// - GGX: G1(wi, m) (Heitz 2018: G2/G1(wo) with the separable G2);
    /// - Beckmann: G(wo, wi, m)·(wo·m)/(cosθo cosθm) (eq. 41),
    ///
    /// times `specular_reflectance`, or `specular_transmittance`/η² (the radiance scaling) for
    /// a transmission. `None` when wo is on or below the surface, m faces away from wo, the
    /// reflection falls below or the refraction above the surface, or the pdf is 0.
    #[inline]
    pub fn sample(&self, wo: Vec3, u: Vec2, u_lobe: f32) -> Option<BsdfSample> {
        if !(wo.z > 0.0) {
            return None;
        }
        let (dist, alpha, eta) = (self.distribution, self.alpha(), self.eta);
        let m = dist.sample_m(alpha, wo, u);
        let wo_m = wo.dot(m);
        if !(wo_m > 0.0 && m.z > 0.0) {
            return None;
        }
        let (f, cos_t) = fresnel_dielectric(wo_m, eta);
        let reflected = u_lobe < f;
        let (wi, colour, pdf) = if reflected {
            let wi = reflect(wo, m);
            if !(wi.z > 0.0) {
                return None;
            }
            let pdf = f * self.reflection_density(wo, m, wo_m);
            (wi, self.specular_reflectance, pdf)
        } else {
            let wi = (wo_m / eta - cos_t) * m - wo / eta;
            if !(wi.z < 0.0) {
                return None;
            }
            // wi·m = −cosθt and wo·m + η wi·m = wo·m − η cosθt: eq. 17's jacobian.
            let denom = wo_m - eta * cos_t;
            let jacobian = eta * eta * cos_t / (denom * denom);
            let pdf = (1.0 - f) * self.pdf_m(wo, m) * jacobian;
            (wi, self.specular_transmittance / (eta * eta), pdf)
        };
        let wi_up = if reflected { wi } else { -wi };
        let g1_wi = dist.g1(alpha, wi_up, m);
        let weight = match dist {
            MicrofacetDistribution::Ggx => g1_wi,
            MicrofacetDistribution::Beckmann => g1_wi * dist.g1_over_cos(alpha, wo, m) * wo_m / m.z,
        };
        let pdf = finite_density(pdf);
        let weight = colour * weight;
        (pdf > 0.0 && weight.is_finite()).then_some(BsdfSample {
            wi,
            weight,
            pdf,
            is_delta: false,
        })
    }

    /// A cheap estimate of the directional albedo for Russian roulette, the smooth interface's:
    /// F(cosθo)·specular_reflectance + (1 − F)·specular_transmittance, clamped to [0, 1] (as
    /// [`Dielectric::albedo`](super::Dielectric::albedo): the radiance scaling is no loss).
    #[inline]
    pub fn albedo(&self, wo: Vec3) -> Vec3 {
        super::dielectric::interface_albedo(
            wo,
            self.eta,
            self.specular_reflectance,
            self.specular_transmittance,
        )
    }
}

/// A density made finite: NaN and underflow to 0, +inf to f32::MAX.
#[inline]
fn finite_density(pdf: f32) -> f32 {
    if pdf > 0.0 { pdf.min(f32::MAX) } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn glass(dist: MicrofacetDistribution, alpha: f32) -> RoughDielectric {
        RoughDielectric::new(dist, alpha, 1.5, Vec3::ONE, Vec3::ONE)
    }

    /// At normal incidence and straight through (wo = n, wi = −n): m = n, G1 = 1, and
    /// f_t = (1 − F)·D(n)/(1 − η)² with D(n) = 1/(πα²) for both distributions; the mirror pair
    /// gives f_r = F·D(n)/4.
    #[test]
    fn normal_incidence_matches_the_formulas() {
        for dist in [
            MicrofacetDistribution::Ggx,
            MicrofacetDistribution::Beckmann,
        ] {
            let alpha = 0.2;
            let bsdf = glass(dist, alpha);
            let d = 1.0 / (core::f32::consts::PI * alpha * alpha);
            let (f, _) = fresnel_dielectric(1.0, 1.5);
            let ft = bsdf.eval(Vec3::Z, -Vec3::Z).x;
            let want_t = (1.0 - f) * d / (0.5 * 0.5);
            assert!(
                (ft - want_t).abs() < 1e-5 * want_t,
                "{dist:?}: {ft} vs {want_t}"
            );
            let fr = bsdf.eval(Vec3::Z, Vec3::Z).x;
            let want_r = f * d / 4.0;
            assert!(
                (fr - want_r).abs() < 1e-5 * want_r,
                "{dist:?}: {fr} vs {want_r}"
            );
        }
    }

    /// A transmitted sample's direction obeys Snell's law about its microfacet normal, which
    /// is the generalised half vector eval recovers from (wo, wi).
    #[test]
    fn refraction_obeys_snells_law_about_m() {
        let bsdf = glass(MicrofacetDistribution::Ggx, 0.3);
        for eta_bsdf in [bsdf, bsdf.seen_from_inside()] {
            let wo = Vec3::new(0.5, 0.1, 0.86).normalize();
            let mut checked = 0;
            for i in 0..64 {
                let u = Vec2::new((i as f32 + 0.5) / 64.0, 0.37);
                let Some(s) = eta_bsdf.sample(wo, u, 0.999_999) else {
                    continue;
                };
                if s.wi.z > 0.0 {
                    continue;
                }
                let (m, wo_m, wi_m, _) = microfacet_normal(wo, s.wi, eta_bsdf.eta).unwrap();
                let sin_o = (1.0 - wo_m * wo_m).sqrt();
                let sin_i = (1.0 - wi_m * wi_m).sqrt();
                assert!(
                    (sin_o - eta_bsdf.eta * sin_i).abs() < 1e-4,
                    "{sin_o} {sin_i}"
                );
                // wo, wi and m are coplanar.
                assert!(wo.cross(s.wi).dot(m).abs() < 1e-4);
                checked += 1;
            }
            assert!(checked > 10, "{checked}");
        }
    }

    #[test]
    fn below_the_surface_is_black_and_alpha_is_clamped() {
        let bsdf = glass(MicrofacetDistribution::Beckmann, 0.3);
        let down = Vec3::new(0.0, 0.6, -0.8);
        assert_eq!(bsdf.eval(down, Vec3::Z), Vec3::ZERO);
        assert_eq!(bsdf.pdf(down, Vec3::Z), 0.0);
        assert!(bsdf.sample(down, Vec2::splat(0.5), 0.5).is_none());
        assert_eq!(bsdf.albedo(down), Vec3::ZERO);
        assert_eq!(glass(MicrofacetDistribution::Ggx, f32::NAN).alpha, 1e-4);
        assert_eq!(glass(MicrofacetDistribution::Ggx, 3.0).alpha, 1.0);
    }
}
