//! The smooth plastic: a diffuse base under a smooth dielectric coating, as Mitsuba 3's
//! `plastic`. Radiant's first material with both a delta lobe and a non-delta lobe.

use super::BsdfSample;
use super::coating::{fresnel_dielectric, fresnel_diffuse_reflectance};
use super::local::mirror;
use core::f32::consts::FRAC_1_PI;
use glam::{Vec2, Vec3};
use radiant_sampling::warp::{cosine_hemisphere_pdf, sample_cosine_hemisphere};

/// The largest f32 below 1: remapped lobe-selection uniforms are clamped to it.
const ONE_MINUS_EPS: f32 = 1.0 - f32::EPSILON / 2.0;

/// The parameters plastics share (Mitsuba 3's `plastic` and `roughplastic`).
///
/// Invariants (loaders validate): reflectances in [0, 1] per channel; `eta` = int_ior/ext_ior
/// in (1, 3] ([`validate_plastic_eta`](super::validate_plastic_eta)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlasticParams {
    /// ρ, the base's diffuse reflectance per RGB channel (Mitsuba's `diffuse_reflectance`,
    /// default 0.5).
    pub diffuse_reflectance: Vec3,
    /// A dimensionless RGB factor on the coating's specular reflection (Mitsuba's
    /// `specular_reflectance`, default 1).
    pub specular_reflectance: Vec3,
    /// The coating's relative IOR η = int_ior/ext_ior (Mitsuba's default polypropylene in air,
    /// 1.49/1.000277).
    pub eta: f32,
    /// Mitsuba's `nonlinear`: the internal scattering divides ρ by 1 − ρ·F_int (the colour shift
    /// of repeated bounces) instead of by 1 − F_int.
    pub nonlinear: bool,
}

impl PlasticParams {
    /// Mitsuba's specular sampling weight w_s = s̄/(d̄ + s̄) with d̄, s̄ the channel means of the
    /// diffuse and specular reflectances (0.5 when both are black).
    pub(crate) fn specular_sampling_weight(&self) -> f32 {
        let d = self.diffuse_reflectance.element_sum() / 3.0;
        let s = self.specular_reflectance.element_sum() / 3.0;
        if d + s > 0.0 { s / (d + s) } else { 0.5 }
    }

    /// ρ / (1 − F_int) (or ρ / (1 − ρ F_int) when `nonlinear`): the base's reflectance with
    /// the light the coating reflects back in summed over every bounce, for an internal
    /// diffuse reflectance `f_int` < 1.
    pub(crate) fn scattered_albedo(&self, f_int: f32) -> Vec3 {
        let rho = self.diffuse_reflectance;
        let denominator = if self.nonlinear {
            Vec3::ONE - rho * f_int
        } else {
            Vec3::splat(1.0 - f_int)
        };
        rho / denominator.max(Vec3::splat(f32::MIN_POSITIVE))
    }
}

/// Mitsuba's choice between a specular and a diffuse lobe: (P_s, P_d) ∝ (a_s w_s, a_d (1 − w_s))
/// for the lobes' weights a_s, a_d (the Fresnel reflectance and transmittance into the coating)
/// and the specular sampling weight w_s; each in [0, 1], summing to 1. (w_s, 1 − w_s) when both
/// vanish.
#[inline]
pub(crate) fn lobe_probabilities(a_s: f32, a_d: f32, w_s: f32) -> (f32, f32) {
    let (s, d) = (a_s * w_s, a_d * (1.0 - w_s));
    if s + d > 0.0 {
        (s / (s + d), d / (s + d))
    } else {
        (w_s, 1.0 - w_s)
    }
}

/// A uniform `u` ∈ [0, 1) that chose the first of two lobes (u < p_first) or the second,
/// rescaled to [0, 1) within the part it fell in, so one uniform both selects the lobe and
/// samples it (the rescaled value keeps all but log₂(1/p) bits of the chosen part's p).
#[inline]
pub(crate) fn remap_selected(u: f32, p_first: f32, p_second: f32, first: bool) -> f32 {
    let r = if first {
        u / p_first
    } else {
        (u - p_first) / p_second
    };
    r.clamp(0.0, ONE_MINUS_EPS)
}

/// A smooth plastic (Mitsuba 3's `plastic`): a mirror lobe F(cosθo)·specular_reflectance, a
/// Dirac delta, and a diffuse lobe
/// f_d(wo, wi) = ρ′/π · (1 − F(cosθo))(1 − F(cosθi)) / η², ρ′ = ρ/(1 − F_dr(1/η)),
/// with F the dielectric Fresnel term and F_dr(1/η) the coating's internal diffuse reflectance,
/// the exact hemispherical average of F (Mitsuba uses a polynomial fit there, 0.0005 too large at
/// η = 1.49, which lets its white plastic reflect 1.0012; see docs/mitsuba-import.md).
/// Mitsuba's plugin documentation and Weidlich & Wilkie 2007 ("Arbitrarily layered
/// micro-facet surfaces") describe the model.
///
/// How Radiant handles its two lobes (mod.rs's conventions for a mixed material):
/// - [`Self::eval`] and [`Self::pdf`] are the diffuse lobe only: the delta has no value at any
///   pair of directions. `pdf` includes the probability of choosing that lobe,
///   P_d(wo) = 1 − P_s(wo), so it is the density with which [`Self::sample`] produces wi;
/// - [`Self::sample`] picks the mirror with probability
///   P_s = F_o w_s / (F_o w_s + (1 − F_o)(1 − w_s)) (w_s the specular sampling weight
///   s̄/(d̄ + s̄), Mitsuba's), using u.x for the choice and, rescaled, again for the direction.
///   A mirror sample has `is_delta`, pdf 1 and weight F_o·specular_reflectance/P_s; a diffuse
///   one is cosine-distributed with pdf P_d·cosθi/π and weight f_d·cosθi/pdf.
///
/// Renderers follow the delta lobe only through `sample` (uniform or cosine direction
/// sampling cannot find it), run next-event estimation for the diffuse lobe, and weight
/// emission found after a diffuse sample by MIS with its `pdf`, after a mirror sample by 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plastic {
    params: PlasticParams,
    /// ρ′/(π η²), per channel.
    diffuse_scale: Vec3,
    /// w_s ∈ [0, 1].
    specular_sampling_weight: f32,
    /// ρ′(1 − F_dr(η))/η²: the diffuse lobe's hemispherical albedo over (1 − F_o).
    diffuse_albedo: Vec3,
}

impl Plastic {
    /// The smooth plastic of `params` (see [`PlasticParams`] for the invariants).
    pub fn new(params: PlasticParams) -> Self {
        let inv_eta2 = 1.0 / (params.eta * params.eta);
        let scattered = params.scattered_albedo(fresnel_diffuse_reflectance(1.0 / params.eta));
        let f_ext = fresnel_diffuse_reflectance(params.eta);
        Self {
            params,
            diffuse_scale: scattered * (FRAC_1_PI * inv_eta2),
            specular_sampling_weight: params.specular_sampling_weight(),
            diffuse_albedo: scattered * ((1.0 - f_ext) * inv_eta2),
        }
    }

    /// The parameters it was built from.
    pub fn params(&self) -> &PlasticParams {
        &self.params
    }

    /// (P_s, P_d)(wo): the probabilities that [`Self::sample`] picks the mirror and the
    /// diffuse lobe, from the Fresnel reflectance `f_o` = F(cosθo) (see the type's docs).
    #[inline]
    pub fn lobe_probabilities(&self, f_o: f32) -> (f32, f32) {
        lobe_probabilities(f_o, 1.0 - f_o, self.specular_sampling_weight)
    }

    /// F(cosθ) of the coating.
    #[inline]
    fn fresnel(&self, cos_theta: f32) -> f32 {
        fresnel_dielectric(cos_theta, self.params.eta)
    }

    /// The diffuse lobe f_d(wo, wi) per steradian for wo, wi above the surface; 0 otherwise
    /// (the mirror lobe is a delta: see the type's docs).
    #[inline]
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        if !(wo.z > 0.0 && wi.z > 0.0) {
            return Vec3::ZERO;
        }
        self.diffuse_scale * ((1.0 - self.fresnel(wo.z)) * (1.0 - self.fresnel(wi.z)))
    }

    /// The mirror with probability P_s, else a cosine-distributed wi (see the type's docs).
    /// `None` for wo on or below the surface, or a diffuse wi on the horizon.
    #[inline]
    pub fn sample(&self, wo: Vec3, u: Vec2) -> Option<BsdfSample> {
        if !(wo.z > 0.0) {
            return None;
        }
        let f_o = self.fresnel(wo.z);
        let (p_s, p_d) = self.lobe_probabilities(f_o);
        if u.x < p_s {
            return Some(BsdfSample::delta(
                mirror(wo),
                self.params.specular_reflectance * (f_o / p_s),
            ));
        }
        let wi = sample_cosine_hemisphere(Vec2::new(remap_selected(u.x, p_s, p_d, false), u.y));
        let pdf = p_d * cosine_hemisphere_pdf(wi);
        if !(pdf > 0.0 && wi.z > 0.0) {
            return None;
        }
        // f_d·cosθi/(P_d cosθi/π): the cosine cancels.
        let weight = self.diffuse_scale
            * (core::f32::consts::PI * (1.0 - f_o) * (1.0 - self.fresnel(wi.z)) / p_d);
        Some(BsdfSample {
            wi,
            weight,
            pdf,
            is_delta: false,
        })
    }

    /// The density of [`Self::sample`]'s diffuse samples: P_d(wo)·cosθi/π per steradian, for
    /// wo, wi above the surface; 0 otherwise.
    #[inline]
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if !(wo.z > 0.0 && wi.z > 0.0) {
            return 0.0;
        }
        self.lobe_probabilities(self.fresnel(wo.z)).1 * cosine_hemisphere_pdf(wi)
    }

    /// The directional albedo: F(cosθo)·specular_reflectance + (1 − F(cosθo))·ρ′(1 −
    /// F_dr(η))/η² (exact for the model), clamped to [0, 1].
    #[inline]
    pub fn albedo(&self, wo: Vec3) -> Vec3 {
        if !(wo.z > 0.0) {
            return Vec3::ZERO;
        }
        let f_o = self.fresnel(wo.z);
        (self.params.specular_reflectance * f_o + self.diffuse_albedo * (1.0 - f_o))
            .clamp(Vec3::ZERO, Vec3::ONE)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn white() -> Plastic {
        Plastic::new(PlasticParams {
            diffuse_reflectance: Vec3::new(0.8, 0.5, 0.2),
            specular_reflectance: Vec3::ONE,
            eta: 1.49,
            nonlinear: false,
        })
    }

    #[test]
    fn the_lobe_choice_follows_fresnel_and_the_weights() {
        let bsdf = white();
        let wo = Vec3::new(0.6, 0.0, 0.8);
        let f_o = fresnel_dielectric(0.8, 1.49);
        let w_s = 1.0 / (1.0 + 0.5);
        let p_s = f_o * w_s / (f_o * w_s + (1.0 - f_o) * (1.0 - w_s));
        assert!((bsdf.lobe_probabilities(f_o).0 - p_s).abs() < 1e-7);
        let mirror = bsdf.sample(wo, Vec2::new(0.5 * p_s, 0.3)).unwrap();
        assert!(mirror.is_delta && mirror.pdf == 1.0);
        assert_eq!(mirror.wi, Vec3::new(-0.6, 0.0, 0.8));
        assert!((mirror.weight - Vec3::splat(f_o / p_s)).abs().max_element() < 1e-5);
        let diffuse = bsdf
            .sample(wo, Vec2::new(p_s + 0.5 * (1.0 - p_s), 0.3))
            .unwrap();
        assert!(!diffuse.is_delta);
        let pdf = bsdf.pdf(wo, diffuse.wi);
        assert!((diffuse.pdf - pdf).abs() < 1e-6 * pdf);
        assert!((pdf - (1.0 - p_s) * diffuse.wi.z * FRAC_1_PI).abs() < 1e-6);
        let expected = bsdf.eval(wo, diffuse.wi) * diffuse.wi.z / pdf;
        assert!((diffuse.weight - expected).abs().max_element() < 1e-5);
    }

    #[test]
    fn nonlinear_darkens_and_saturates() {
        let linear = white();
        let nonlinear = Plastic::new(PlasticParams {
            nonlinear: true,
            ..*linear.params()
        });
        let (wo, wi) = (Vec3::Z, Vec3::new(0.0, 0.6, 0.8));
        let (a, b) = (linear.eval(wo, wi), nonlinear.eval(wo, wi));
        assert!(b.max_element() < a.max_element());
        assert!(b.x / b.z > a.x / a.z, "{a} {b}");
    }

    #[test]
    fn below_the_surface_is_black() {
        let bsdf = white();
        let (up, down) = (Vec3::Z, Vec3::new(0.0, 0.6, -0.8));
        assert_eq!(bsdf.eval(down, up), Vec3::ZERO);
        assert_eq!(bsdf.eval(up, down), Vec3::ZERO);
        assert_eq!(bsdf.pdf(up, down), 0.0);
        assert!(bsdf.sample(down, Vec2::splat(0.5)).is_none());
        assert_eq!(bsdf.albedo(down), Vec3::ZERO);
    }
}
