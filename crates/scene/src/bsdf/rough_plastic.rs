//! The rough plastic: a diffuse base under a rough dielectric coating, as Mitsuba 3's
//! `roughplastic`.

use super::coating::{RoughCoatingTable, fresnel_dielectric};
use super::local::half_vector;
use super::plastic::{PlasticParams, lobe_probabilities, remap_selected};
use super::{BsdfSample, Fresnel, MicrofacetDistribution, RoughConductor};
use core::f32::consts::FRAC_1_PI;
use glam::{Vec2, Vec3};
use radiant_sampling::warp::{cosine_hemisphere_pdf, sample_cosine_hemisphere};

/// A rough plastic (Mitsuba 3's `roughplastic`, isotropic): the sum of
/// - a microfacet reflection off the coating, f_s = F(wo·m, η)·specular_reflectance·D(m)·G1(wo,
///   m)·G1(wi, m)/(4 cosθo cosθi) with m the half vector (Walter et al. 2007, eq. 20), the
///   dielectric Fresnel term and the distribution, α and Smith G1 of [`RoughConductor`];
/// - a diffuse lobe f_d = ρ′/π · t(cosθo) t(cosθi) / η², ρ′ = ρ/(1 − R_int) (ρ/(1 − ρR_int)
///   when `nonlinear`), with t the coating's transmittance and R_int its internal diffuse
///   reflectance, tabulated at construction as Mitsuba does ([`RoughCoatingTable`]).
///
/// Both lobes have densities, so it is an ordinary non-delta BSDF for the renderer:
/// [`Self::sample`] picks the specular lobe with probability
/// P_s = (1 − t_o) w_s / ((1 − t_o) w_s + t_o (1 − w_s)) (t_o = t(cosθo), w_s the specular
/// sampling weight; Mitsuba's), using u.x for the choice and, rescaled, again for the direction,
/// then samples wi from that lobe's sampler (the microfacet normals of [`RoughConductor`], or
/// the cosine); [`Self::pdf`] is the mixture P_s p_s + P_d p_d, and the sample's weight is the
/// whole f·cosθi over that mixture pdf (one-sample MIS with the balance heuristic, as Mitsuba).
///
/// Invariants: those of [`PlasticParams`]; α ∈ [1e-4, 1] (clamped by [`Self::new`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoughPlastic {
    params: PlasticParams,
    /// The microfacet lobe's shape, with F = 1 and unit reflectance.
    lobe: RoughConductor,
    table: RoughCoatingTable,
    /// ρ′/(π η²), per channel.
    diffuse_scale: Vec3,
    /// w_s ∈ [0, 1].
    specular_sampling_weight: f32,
    /// ρ′·T_ext/η² with T_ext the table's diffuse transmittance: the diffuse lobe's albedo over
    /// t(cosθo).
    diffuse_albedo: Vec3,
}

impl RoughPlastic {
    /// The rough plastic of `params` with microfacet `distribution` and roughness `alpha`
    /// (clamped into [1e-4, 1]). Tabulates the coating ([`RoughCoatingTable::new`]).
    pub fn new(params: PlasticParams, distribution: MicrofacetDistribution, alpha: f32) -> Self {
        let lobe = RoughConductor::new(distribution, alpha, Fresnel::None, Vec3::ONE);
        let table = RoughCoatingTable::new(distribution, lobe.alpha, params.eta);
        let inv_eta2 = 1.0 / (params.eta * params.eta);
        let scattered = params.scattered_albedo(table.internal_reflectance());
        Self {
            params,
            lobe,
            table,
            diffuse_scale: scattered * (FRAC_1_PI * inv_eta2),
            specular_sampling_weight: params.specular_sampling_weight(),
            diffuse_albedo: scattered * (table.diffuse_transmittance() * inv_eta2),
        }
    }

    /// The parameters it was built from.
    pub fn params(&self) -> &PlasticParams {
        &self.params
    }

    /// The microfacet distribution.
    pub fn distribution(&self) -> MicrofacetDistribution {
        self.lobe.distribution
    }

    /// The roughness α ∈ [1e-4, 1].
    pub fn alpha(&self) -> f32 {
        self.lobe.alpha
    }

    /// The coating's tabulated terms.
    pub fn table(&self) -> &RoughCoatingTable {
        &self.table
    }

    /// (P_s, P_d)(wo): the probabilities that [`Self::sample`] picks the specular and the
    /// diffuse lobe, from t_o = t(cosθo) (see the type's docs).
    #[inline]
    pub fn lobe_probabilities(&self, t_o: f32) -> (f32, f32) {
        lobe_probabilities(1.0 - t_o, t_o, self.specular_sampling_weight)
    }

    /// f(wo, wi) = f_s + f_d per steradian for wo, wi above the surface; 0 otherwise.
    #[inline]
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        if !(wo.z > 0.0 && wi.z > 0.0) {
            return Vec3::ZERO;
        }
        let diffuse =
            self.diffuse_scale * (self.table.transmittance(wo.z) * self.table.transmittance(wi.z));
        diffuse + self.specular(wo, wi)
    }

    /// f_s(wo, wi), for wo, wi above the surface.
    #[inline]
    fn specular(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        let Some((_, cos_om)) = half_vector(wo, wi) else {
            return Vec3::ZERO;
        };
        let shape = self.lobe.eval(wo, wi).x;
        if !(shape > 0.0) {
            return Vec3::ZERO;
        }
        self.params.specular_reflectance * (fresnel_dielectric(cos_om, self.params.eta) * shape)
    }

    /// A lobe chosen with (P_s, P_d), then wi from its sampler; weight f·cosθi/pdf with the
    /// mixture pdf (see the type's docs). `None` when wo is below the surface, or the chosen
    /// sampler gives nothing or a direction on or below the horizon.
    #[inline]
    pub fn sample(&self, wo: Vec3, u: Vec2) -> Option<BsdfSample> {
        if !(wo.z > 0.0) {
            return None;
        }
        let (p_s, p_d) = self.lobe_probabilities(self.table.transmittance(wo.z));
        let specular = u.x < p_s;
        let u = Vec2::new(remap_selected(u.x, p_s, p_d, specular), u.y);
        let wi = if specular {
            self.lobe.sample(wo, u)?.wi
        } else {
            sample_cosine_hemisphere(u)
        };
        if !(wi.z > 0.0) {
            return None;
        }
        let pdf = self.pdf_with(wo, wi, p_s, p_d);
        let weight = self.eval(wo, wi) * (wi.z / pdf);
        (pdf > 0.0 && weight.is_finite()).then_some(BsdfSample {
            wi,
            weight,
            pdf,
            is_delta: false,
        })
    }

    /// The density of [`Self::sample`]: P_s·p_s(wi) + P_d·cosθi/π per steradian, with p_s the
    /// microfacet sampler's density ([`RoughConductor::pdf`]); 0 unless wo and wi are above the
    /// surface.
    #[inline]
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if !(wo.z > 0.0 && wi.z > 0.0) {
            return 0.0;
        }
        let (p_s, p_d) = self.lobe_probabilities(self.table.transmittance(wo.z));
        self.pdf_with(wo, wi, p_s, p_d)
    }

    #[inline]
    fn pdf_with(&self, wo: Vec3, wi: Vec3, p_s: f32, p_d: f32) -> f32 {
        let specular = if p_s > 0.0 {
            p_s * self.lobe.pdf(wo, wi)
        } else {
            0.0
        };
        (specular + p_d * cosine_hemisphere_pdf(wi)).min(f32::MAX)
    }

    /// A cheap estimate of the directional albedo for Russian roulette:
    /// (1 − t(cosθo))·specular_reflectance + t(cosθo)·ρ′T_ext/η², clamped to [0, 1] (the
    /// specular part is the energy not transmitted, ignoring masking losses, so it errs towards
    /// survival).
    #[inline]
    pub fn albedo(&self, wo: Vec3) -> Vec3 {
        if !(wo.z > 0.0) {
            return Vec3::ZERO;
        }
        let t_o = self.table.transmittance(wo.z);
        (self.params.specular_reflectance * (1.0 - t_o) + self.diffuse_albedo * t_o)
            .clamp(Vec3::ZERO, Vec3::ONE)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> PlasticParams {
        PlasticParams {
            diffuse_reflectance: Vec3::new(0.8, 0.5, 0.2),
            specular_reflectance: Vec3::ONE,
            eta: 1.49,
            nonlinear: false,
        }
    }

    #[test]
    fn eval_is_the_sum_of_the_two_lobes() {
        let bsdf = RoughPlastic::new(params(), MicrofacetDistribution::Ggx, 0.2);
        let (wo, wi) = (Vec3::new(0.6, 0.0, 0.8), Vec3::new(-0.6, 0.0, 0.8));
        // The mirror configuration: m = n, wo·m = 0.8, G1·G1 and D from the conductor's lobe.
        let shape = bsdf.lobe.eval(wo, wi).x;
        let f_s = fresnel_dielectric(0.8, 1.49) * shape;
        let t = bsdf.table.transmittance(0.8);
        let rho = params().diffuse_reflectance / (1.0 - bsdf.table.internal_reflectance());
        let f_d = rho * (t * t * FRAC_1_PI / (1.49 * 1.49));
        let f = bsdf.eval(wo, wi);
        assert!((f - (f_d + Vec3::splat(f_s))).abs().max_element() < 1e-5 * f.max_element());
    }

    #[test]
    fn below_the_surface_is_black() {
        let bsdf = RoughPlastic::new(params(), MicrofacetDistribution::Beckmann, 0.3);
        let (up, down) = (Vec3::Z, Vec3::new(0.0, 0.6, -0.8));
        assert_eq!(bsdf.eval(down, up), Vec3::ZERO);
        assert_eq!(bsdf.eval(up, down), Vec3::ZERO);
        assert_eq!(bsdf.pdf(up, down), 0.0);
        assert!(bsdf.sample(down, Vec2::splat(0.5)).is_none());
        assert_eq!(bsdf.albedo(down), Vec3::ZERO);
    }
}
