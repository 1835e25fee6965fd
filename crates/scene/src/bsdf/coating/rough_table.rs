//! The rough coating's Fresnel-averaged terms, tabulated at load time as Mitsuba 3's
//! `roughplastic` does (`parameters_changed`, with `eval_transmittance` and `eval_reflectance`
//! of include/mitsuba/render/microfacet.h).

use super::fresnel::fresnel_dielectric;
use super::gauss_legendre::gauss_legendre;
use crate::bsdf::MicrofacetDistribution;
use crate::bsdf::local::reflect;
use glam::{Vec2, Vec3};

/// Entries of the transmittance table, at cosθ = k/63 (Mitsuba's
/// `MI_ROUGH_TRANSMITTANCE_RES`).
pub const ROUGH_TABLE_RES: usize = 64;

/// Gauss–Legendre nodes per dimension for a transmittance into the denser side (η > 1), and
/// for a reflectance from inside (η < 1, where total internal reflection makes the integrand
/// steep). Mitsuba uses 32 and 128. Radiant uses 32 for GGX's transmittance and 64 for
/// Beckmann's (its integrand in the D(m)cosθm sampler's square has a kink where wi·m = 0, which
/// costs accuracy at grazing wi), and 64 for the reflectance: R_int is a mean over 64 cosines,
/// and 64² nodes give it within 4e-5 of adaptive quadrature (the unit tests), as 128² do, at a
/// quarter of the cost (the table then takes ~0.3 million integrand evaluations for GGX, 0.5
/// for Beckmann).
const NODES_INTO_DENSER: usize = 32;
const NODES_INTO_DENSER_BECKMANN: usize = 64;
const NODES_FROM_INSIDE: usize = 64;

/// What a rough dielectric interface (microfacet distribution and α, relative IOR η > 1) does
/// to light crossing it, as Mitsuba's `roughplastic` precomputes it:
/// - the external transmittance t(μ) = ∫ D_wi(m) (1 − F(wi·m, η)) G1(wt, m) dωm for wi at
///   cosθ = μ: the fraction of light from outside that refracts into the coating (wt is wi
///   refracted through m; D_wi the visible normals, Heitz 2014), at μ_k = max(k/63, 1e-6),
///   looked up with linear interpolation;
/// - the internal reflectance R_int = 2·mean_k(μ_k r(μ_k)), the cosine-weighted average over
///   the same 64 μ_k of r(μ) = ∫ D_wi(m) F(wi·m, 1/η) G1(wr, m) dωm (wr = wi reflected about m):
///   the fraction of diffuse light from inside that the interface sends back in. Mitsuba
///   averages with `dr::mean` (equal weights on a grid with both ends), which this follows.
///
/// The m-integrals are tensor Gauss–Legendre rules in the unit square of a normal sampler
/// (32² nodes for GGX's t, 64² for Beckmann's t and for r; Mitsuba uses 128² for r): for GGX
/// the visible-normal sampler, whose density is D_wi itself (as Mitsuba); for Beckmann, for
/// which Radiant has no visible-normal sampler, the sampler of D(m)cosθm with the integrand
/// multiplied by D_wi/(D cosθm) = G1(wi, m) max(0, wi·m)/(cosθi cosθm). Both are quadratures of the same integrals; the unit
/// tests check them against adaptive quadrature over the sphere.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoughCoatingTable {
    transmittance: [f32; ROUGH_TABLE_RES],
    internal_reflectance: f32,
    diffuse_transmittance: f32,
}

impl RoughCoatingTable {
    /// The table of the interface (`distribution`, `alpha` ∈ [1e-4, 1], relative IOR
    /// `eta` > 1). About 0.3 (GGX) or 0.5 (Beckmann) million integrand evaluations.
    pub fn new(distribution: MicrofacetDistribution, alpha: f32, eta: f32) -> Self {
        let outer = gauss_legendre(match distribution {
            MicrofacetDistribution::Ggx => NODES_INTO_DENSER,
            MicrofacetDistribution::Beckmann => NODES_INTO_DENSER_BECKMANN,
        });
        let inner = gauss_legendre(NODES_FROM_INSIDE);
        let mut transmittance = [0.0f32; ROUGH_TABLE_RES];
        let (mut reflectance_sum, mut transmittance_sum) = (0.0f64, 0.0f64);
        for (k, t) in transmittance.iter_mut().enumerate() {
            let mu = table_mu(k);
            let wi = Vec3::new((1.0 - mu * mu).sqrt(), 0.0, mu);
            *t = integrate_visible(distribution, alpha, wi, &outer, |m| {
                external_transmission(distribution, alpha, wi, m, eta)
            }) as f32;
            let r = integrate_visible(distribution, alpha, wi, &inner, |m| {
                internal_reflection(distribution, alpha, wi, m, 1.0 / eta)
            });
            reflectance_sum += r * mu as f64;
            transmittance_sum += *t as f64 * mu as f64;
        }
        let mean = |sum: f64| (2.0 * sum / ROUGH_TABLE_RES as f64).clamp(0.0, 1.0) as f32;
        Self {
            transmittance,
            internal_reflectance: mean(reflectance_sum),
            diffuse_transmittance: mean(transmittance_sum),
        }
    }

    /// t(cosθ): the table interpolated linearly (Mitsuba's `lerp_gather`), cosθ clamped to
    /// [0, 1]; in [0, 1].
    #[inline]
    pub fn transmittance(&self, cos_theta: f32) -> f32 {
        let x = cos_theta.clamp(0.0, 1.0) * (ROUGH_TABLE_RES - 1) as f32;
        let i = (x as usize).min(ROUGH_TABLE_RES - 2);
        let w = x - i as f32;
        (1.0 - w) * self.transmittance[i] + w * self.transmittance[i + 1]
    }

    /// R_int, the internal diffuse reflectance of the interface, in [0, 1].
    #[inline]
    pub fn internal_reflectance(&self) -> f32 {
        self.internal_reflectance
    }

    /// 2·mean_k(μ_k t(μ_k)): the external diffuse transmittance (the same average of t as
    /// R_int is of r), for cheap albedo estimates; in [0, 1].
    #[inline]
    pub fn diffuse_transmittance(&self) -> f32 {
        self.diffuse_transmittance
    }
}

/// The k-th tabulated cosine, max(k/63, 1e-6).
pub(super) fn table_mu(k: usize) -> f32 {
    (k as f32 / (ROUGH_TABLE_RES - 1) as f32).max(1e-6)
}

/// ∫ D_wi(m) g(m) dωm by the tensor rule `rule` on the unit square of the normal sampler (see
/// [`RoughCoatingTable`]), accumulated in f64.
fn integrate_visible(
    distribution: MicrofacetDistribution,
    alpha: f32,
    wi: Vec3,
    rule: &[(f64, f64)],
    g: impl Fn(Vec3) -> f32,
) -> f64 {
    let mut sum = 0.0f64;
    for &(x, wx) in rule {
        for &(y, wy) in rule {
            let u = Vec2::new((0.5 * x + 0.5) as f32, (0.5 * y + 0.5) as f32);
            let m = distribution.sample_m(alpha, wi, u);
            let ratio = match distribution {
                MicrofacetDistribution::Ggx => 1.0,
                MicrofacetDistribution::Beckmann if m.z > 0.0 => {
                    distribution.g1_over_cos(alpha, wi, m) * wi.dot(m).max(0.0) / m.z
                }
                MicrofacetDistribution::Beckmann => 0.0,
            };
            if ratio > 0.0 {
                let value = (ratio * g(m)) as f64;
                if value.is_finite() {
                    sum += wx * wy * value;
                }
            }
        }
    }
    0.25 * sum
}

/// (1 − F(wi·m, η))·G1(wt, m) for wi refracted through the facet m into wt; 0 on total
/// internal reflection or when wi sees the back of m.
pub(super) fn external_transmission(
    distribution: MicrofacetDistribution,
    alpha: f32,
    wi: Vec3,
    m: Vec3,
    eta: f32,
) -> f32 {
    let c = wi.dot(m);
    if !(c > 0.0) {
        return 0.0;
    }
    let sin2_t = (1.0 - c * c).max(0.0) / (eta * eta);
    if !(sin2_t < 1.0) {
        return 0.0;
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    // wt = −wi/η + (c/η − cosθt) m, on the far side of both the facet and the surface.
    let wt = (-wi / eta + (c / eta - cos_t) * m).normalize_or_zero();
    if !(wt.z < 0.0) {
        return 0.0;
    }
    // G1 depends on the direction's polar angle only, and (−wt)·m > 0: the mirrored form.
    (1.0 - fresnel_dielectric(c, eta)) * distribution.g1(alpha, -wt, m)
}

/// F(wi·m, η)·G1(wr, m) for wi reflected about the facet m into wr; 0 when wr leaves through
/// the surface's other side or wi sees the back of m.
pub(super) fn internal_reflection(
    distribution: MicrofacetDistribution,
    alpha: f32,
    wi: Vec3,
    m: Vec3,
    eta: f32,
) -> f32 {
    let c = wi.dot(m);
    if !(c > 0.0) {
        return 0.0;
    }
    let wr = reflect(wi, m);
    if !(wr.z > 0.0) {
        return 0.0;
    }
    fresnel_dielectric(c, eta) * distribution.g1(alpha, wr, m)
}
