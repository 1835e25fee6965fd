//! The rough conductor: a microfacet BRDF with Smith masking-shadowing, as Mitsuba 3's
//! `roughconductor`.

use super::local::{half_vector_parts, reflect};
#[cfg(doc)]
use super::microfacet::visible_disk_angle;
use super::microfacet::{MAX_ALPHA, MIN_ALPHA, sample_visible_at};
use super::{BsdfSample, Fresnel, MicrofacetDistribution};
use glam::{Vec2, Vec3};

/// A rough conductor (Mitsuba 3's `roughconductor`, isotropic):
/// f(wo, wi) = F(wo·m)·specular_reflectance·D(m)·G1(wo, m)·G1(wi, m) / (4 cosθo cosθi), with m
/// the half vector (Walter et al. 2007, eq. 20) and Smith's separable G = G1·G1 (eq. 23).
///
/// Invariants: `alpha` ∈ [[`MIN_ALPHA`], [`MAX_ALPHA`]] = [1e-4, 1], the isotropic roughness
/// (Beckmann: the RMS slope; GGX: the width of Walter et al. 2007). The methods evaluate with
/// α clamped into that range (NaN as 1e-4), and [`Self::new`] clamps. `specular_reflectance`
/// is a dimensionless RGB factor in [0, 1]. Loaders validate with [`validate_alpha`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoughConductor {
    /// The distribution of microfacet normals.
    pub distribution: MicrofacetDistribution,
    /// Roughness α ∈ [1e-4, 1] (see the type's invariants).
    pub alpha: f32,
    /// The Fresnel term (a complex IOR, or none = 1).
    pub fresnel: Fresnel,
    /// RGB factor on the Fresnel reflectance (Mitsuba's `specular_reflectance`).
    pub specular_reflectance: Vec3,
}

/// Checks a roughness from a scene file: `Err` for NaN, α ≤ 0 or α > 1; α below 1e-4 is
/// raised to 1e-4 (as Mitsuba 3 does).
pub fn validate_alpha(alpha: f32) -> Result<f32, String> {
    if alpha > 0.0 && alpha <= MAX_ALPHA {
        Ok(alpha.max(MIN_ALPHA))
    } else {
        Err(format!("roughness alpha must be in (0, 1], got {alpha}"))
    }
}

impl RoughConductor {
    /// A rough conductor with α clamped into [1e-4, 1] (NaN becomes 1e-4).
    pub fn new(
        distribution: MicrofacetDistribution,
        alpha: f32,
        fresnel: Fresnel,
        specular_reflectance: Vec3,
    ) -> Self {
        Self {
            distribution,
            alpha: clamp_alpha(alpha),
            fresnel,
            specular_reflectance,
        }
    }

    /// α clamped into the supported range, whatever the public field holds.
    #[inline(always)]
    fn alpha(&self) -> f32 {
        clamp_alpha(self.alpha)
    }

    /// f(wo, wi) per steradian (not multiplied by cosθi) for wo, wi above the surface; 0
    /// otherwise. Formed as F·D·(G1/cosθ)(wo)·(G1/cosθ)(wi)/4, so it stays finite at grazing
    /// angles (≤ ~1/(πα⁴) ≈ 3e15 at α = 1e-4).
    ///
    /// Branch-free (every case a select on values computed regardless, none of which can trap)
    /// and always inlined: the wavefront's light-sample kernel calls it per lane with a constant
    /// distribution and Fresnel term, which fold away.
    #[inline(always)]
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        let above = wo.z > 0.0 && wi.z > 0.0;
        let (m, cos_om, defined) = half_vector_parts(wo, wi);
        let (dist, alpha) = (self.distribution, self.alpha());
        let g_over_cos = dist.g1_over_cos(alpha, wo, m) * dist.g1_over_cos(alpha, wi, m);
        let value = dist.d(alpha, m) * 0.25 * g_over_cos;
        let f = self.reflectance(cos_om) * value;
        if above && defined && value > 0.0 {
            f
        } else {
            Vec3::ZERO
        }
    }

    /// wi = reflect(wo, m) for a microfacet normal m from
    /// [`MicrofacetDistribution::sample_m`] (GGX: visible normals, Heitz 2018; Beckmann:
    /// D(m)·cosθm). The weight f·cosθi/pdf, times F(wo·m)·specular_reflectance, is
    /// - GGX: G1(wi, m) (Heitz 2018: G2/G1(wo) with the separable G2 = G1·G1);
    /// - Beckmann: G·(wo·m)/(cosθo cosθm) (Walter et al. 2007, eq. 41).
    ///
    /// `None` when wo is below the surface, m faces away from wo, or wi falls on or below the
    /// horizon.
    #[inline]
    pub fn sample(&self, wo: Vec3, u: Vec2) -> Option<BsdfSample> {
        let m = self.distribution.sample_m(self.alpha(), wo, u);
        let (sampled, bs) = self.sample_with_normal(wo, m);
        sampled.then_some(bs)
    }

    /// [`Self::sample`] of a GGX conductor given u.x and the sine and cosine of the disk
    /// angle 2π·u.y ([`visible_disk_angle`]), as [`sample_visible_at`] takes them:
    /// `(sampled, sample)`, where `sampled` is [`Self::sample`]'s `Some`. Branch-free and always
    /// inlined, for lane kernels that form the sine and cosine outside their loop.
    #[inline(always)]
    pub fn sample_ggx_at(
        &self,
        wo: Vec3,
        u_x: f32,
        sin_phi: f32,
        cos_phi: f32,
    ) -> (bool, BsdfSample) {
        let m = sample_visible_at(self.alpha(), wo, u_x, sin_phi, cos_phi);
        self.sample_with_normal(wo, m)
    }

    /// The rest of [`Self::sample`] once the microfacet normal m is drawn: `(sampled, sample)`,
    /// the sample meaningless unless `sampled`. Selects only.
    #[inline(always)]
    fn sample_with_normal(&self, wo: Vec3, m: Vec3) -> (bool, BsdfSample) {
        let (dist, alpha) = (self.distribution, self.alpha());
        let wo_m = wo.dot(m);
        let wi = reflect(wo, m);
        let pdf = self.pdf_of_m(wo, m, wo_m);
        let g1_wi = dist.g1(alpha, wi, m);
        let weight = match dist {
            MicrofacetDistribution::Ggx => g1_wi,
            MicrofacetDistribution::Beckmann => g1_wi * dist.g1_over_cos(alpha, wo, m) * wo_m / m.z,
        };
        let sampled = wo.z > 0.0 && wo_m > 0.0 && wi.z > 0.0 && pdf > 0.0 && weight.is_finite();
        let bs = BsdfSample {
            wi,
            weight: self.reflectance(wo_m) * weight,
            pdf,
            is_delta: false,
        };
        (sampled, bs)
    }

    /// The density of [`Self::sample`] per steradian of wi: pdf_m(m)/(4 |wo·m|) with m the
    /// half vector (the reflection jacobian, Walter et al. 2007, eq. 14). For GGX this is
    /// D_wo(m)/(4 wo·m) = G1(wo, m)·D(m)/(4 cosθo) (Heitz 2018; the wo·m cancels).
    /// 0 unless wo and wi are both above the surface. Branch-free and always inlined, as
    /// [`Self::eval`].
    #[inline(always)]
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let above = wo.z > 0.0 && wi.z > 0.0;
        let (m, cos_om, defined) = half_vector_parts(wo, wi);
        let pdf = self.pdf_of_m(wo, m, cos_om);
        if above && defined { pdf } else { 0.0 }
    }

    /// A cheap estimate of the directional albedo for Russian roulette:
    /// F(cosθo)·specular_reflectance, the smooth surface's reflectance (it ignores the
    /// masking loss of rough surfaces, so it errs towards survival), clamped to [0, 1].
    /// A select, always inlined (the continuation kernel's roulette calls it).
    #[inline(always)]
    pub fn albedo(&self, wo: Vec3) -> Vec3 {
        let a = self.reflectance(wo.z).clamp(Vec3::ZERO, Vec3::ONE);
        if wo.z > 0.0 { a } else { Vec3::ZERO }
    }

    /// F(cosθ)·specular_reflectance.
    #[inline(always)]
    fn reflectance(&self, cos_theta: f32) -> Vec3 {
        self.fresnel.eval(cos_theta) * self.specular_reflectance
    }

    /// pdf of wi = reflect(wo, m) per steradian, given wo·m; finite (in [0, f32::MAX]).
    #[inline(always)]
    fn pdf_of_m(&self, wo: Vec3, m: Vec3, wo_m: f32) -> f32 {
        let (dist, alpha) = (self.distribution, self.alpha());
        let pdf = match dist {
            MicrofacetDistribution::Ggx => 0.25 * dist.g1_over_cos(alpha, wo, m) * dist.d(alpha, m),
            MicrofacetDistribution::Beckmann => dist.pdf_m(alpha, wo, m) / (4.0 * wo_m),
        };
        // NaN cannot arise from valid inputs; map it (and underflow) to 0, and +inf to MAX.
        let pdf = if pdf > 0.0 { pdf.min(f32::MAX) } else { 0.0 };
        if wo_m > 0.0 { pdf } else { 0.0 }
    }
}

/// α clamped into [MIN_ALPHA, MAX_ALPHA], with NaN mapped to MIN_ALPHA (`f32::clamp` would
/// keep the NaN). A select, not a branch: the lane kernels call it too.
#[inline(always)]
pub(super) fn clamp_alpha(alpha: f32) -> f32 {
    if alpha >= MIN_ALPHA {
        alpha.min(MAX_ALPHA)
    } else {
        MIN_ALPHA
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn alpha_is_validated_and_clamped() {
        assert_eq!(validate_alpha(0.3), Ok(0.3));
        assert_eq!(validate_alpha(1e-6), Ok(MIN_ALPHA));
        for bad in [0.0, -0.1, 1.5, f32::NAN, f32::INFINITY] {
            assert!(validate_alpha(bad).is_err(), "{bad}");
        }
        let new = |a| RoughConductor::new(MicrofacetDistribution::Ggx, a, Fresnel::None, Vec3::ONE);
        assert_eq!(new(f32::NAN).alpha, MIN_ALPHA);
        assert_eq!(new(0.0).alpha, MIN_ALPHA);
        assert_eq!(new(7.0).alpha, MAX_ALPHA);
        assert_eq!(new(0.25).alpha, 0.25);
    }

    #[test]
    fn normal_incidence_peak_matches_the_formula() {
        // wo = wi = n: m = n, G1 = 1, so f = F(1)·D(n)/4 with D_GGX(n) = D_Beckmann(n) = 1/(πα²).
        for dist in [
            MicrofacetDistribution::Ggx,
            MicrofacetDistribution::Beckmann,
        ] {
            let alpha = 0.1;
            let bsdf = RoughConductor::new(dist, alpha, Fresnel::None, Vec3::splat(0.5));
            let f = bsdf.eval(Vec3::Z, Vec3::Z);
            let want = 0.5 / (4.0 * core::f32::consts::PI * alpha * alpha);
            assert!(
                (f - Vec3::splat(want)).abs().max_element() < 1e-5 * want,
                "{dist:?}: {f}"
            );
        }
    }
}
