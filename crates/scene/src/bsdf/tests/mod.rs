//! Statistical and numerical tests of the BSDFs: χ² sampling against the pdf, white furnace,
//! sample/eval consistency, reciprocity, and finiteness at the extremes.

mod chi2;
mod consistency;
mod finite;
mod furnace;
mod half_vector_domain;
mod reciprocity;

use super::{Fresnel, MicrofacetDistribution, RoughConductor};
use glam::{DVec2, Vec3};
use proptest::prelude::*;
use radiant_sampling::testing::{Domain, adaptive_simpson_2d};

/// Gold's complex IOR at roughly R, G, B wavelengths (as Mitsuba's "Au" spectrum, in RGB).
pub(crate) const GOLD: Fresnel = Fresnel::Conductor {
    eta: Vec3::new(0.143, 0.374, 1.442),
    k: Vec3::new(3.983, 2.386, 1.603),
};

/// Both microfacet distributions.
pub(crate) const DISTRIBUTIONS: [MicrofacetDistribution; 2] = [
    MicrofacetDistribution::Ggx,
    MicrofacetDistribution::Beckmann,
];

/// The unit direction at polar angle `theta` degrees from +z and azimuth `phi` degrees,
/// computed in f64 (so 89.9° gives cosθ = 1.745e-3 accurately).
pub(crate) fn direction(theta: f64, phi: f64) -> Vec3 {
    let (st, ct) = theta.to_radians().sin_cos();
    let (sp, cp) = phi.to_radians().sin_cos();
    glam::DVec3::new(st * cp, st * sp, ct).as_vec3()
}

/// The unit direction with cosθ = `z` and azimuth `phi` degrees.
pub(crate) fn direction_z(z: f64, phi: f64) -> Vec3 {
    let st = (1.0 - z * z).max(0.0).sqrt();
    let (sp, cp) = phi.to_radians().sin_cos();
    glam::DVec3::new(st * cp, st * sp, z).as_vec3()
}

/// The mirror direction of `wo` about the normal.
pub(crate) fn mirror(wo: Vec3) -> Vec3 {
    Vec3::new(-wo.x, -wo.y, wo.z)
}

/// A rough conductor with unit specular reflectance.
pub(crate) fn rough(dist: MicrofacetDistribution, alpha: f32, fresnel: Fresnel) -> RoughConductor {
    RoughConductor::new(dist, alpha, fresnel, Vec3::ONE)
}

/// ∫ f(ω) dω over the sphere by adaptive Simpson quadrature in the parameters of `domain`
/// (a [`LobeDomain`](radiant_sampling::testing::LobeDomain) or one built on it).
///
/// The polar parameter is cut into intervals that halve towards s.y = 1, where a narrow
/// lobe domain packs the far hemisphere; each piece gets 4 × 4 initial sub-rectangles and
/// an absolute tolerance of 1e-6 (loose enough for integrands with f32 rounding noise).
pub(crate) fn integrate_sphere(domain: &impl Domain<Point = Vec3>, f: impl Fn(Vec3) -> f64) -> f64 {
    let mut density = |x: f64, y: f64| {
        let s = DVec2::new(x, y);
        let value = f(domain.point_at(s)) * domain.jacobian(s);
        assert!(value.is_finite(), "non-finite integrand at {s}");
        value
    };
    let edges: Vec<f64> = (0..=24)
        .map(|i| 1.0 - 0.5f64.powi(i))
        .chain([1.0])
        .collect();
    edges
        .windows(2)
        .map(|e| adaptive_simpson_2d(&mut density, [0.0, 1.0], [e[0], e[1]], 4, 1e-6))
        .sum()
}

/// α log-uniform in [10^lo, 10^hi].
pub(crate) fn log_alpha(lo: f32, hi: f32) -> impl Strategy<Value = f32> {
    (lo..=hi).prop_map(|e| 10f32.powf(e).clamp(1e-4, 1.0))
}

/// Directions above the surface: cosθ uniform in (0, 1] or log-uniform down to 1e-7 (grazing).
pub(crate) fn upper_direction() -> impl Strategy<Value = Vec3> {
    let z = prop_oneof![1e-9f64..=1.0, (-7.0f64..=0.0).prop_map(|e| 10f64.powf(e))];
    (z, 0.0f64..360.0).prop_map(|(z, phi)| direction_z(z, phi))
}

/// A distribution and a Fresnel term (none or gold).
pub(crate) fn model() -> impl Strategy<Value = (MicrofacetDistribution, Fresnel)> {
    (
        prop::sample::select(DISTRIBUTIONS.to_vec()),
        prop::sample::select(vec![Fresnel::None, GOLD]),
    )
}

/// Plastic parameters with reflectance `rho`, unit specular reflectance and relative IOR `eta`.
pub(crate) fn plastic_params(rho: Vec3, eta: f32, nonlinear: bool) -> crate::bsdf::PlasticParams {
    crate::bsdf::PlasticParams {
        diffuse_reflectance: rho,
        specular_reflectance: Vec3::ONE,
        eta,
        nonlinear,
    }
}

/// Rough plastics for the property tests, built once (each tabulates its coating): both
/// distributions at α = 1e-4, 1e-3, 0.05, 0.3 and 1, alternately linear at η = 1.49 and
/// nonlinear at η = 2.4, with a coloured base.
pub(crate) fn rough_plastics() -> &'static [crate::bsdf::RoughPlastic] {
    static TABLE: std::sync::OnceLock<Vec<crate::bsdf::RoughPlastic>> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        let mut out = Vec::new();
        for dist in DISTRIBUTIONS {
            for (i, alpha) in [1e-4, 1e-3, 0.05, 0.3, 1.0].into_iter().enumerate() {
                let (eta, nonlinear) = if i % 2 == 0 {
                    (1.49, false)
                } else {
                    (2.4, true)
                };
                let params = plastic_params(Vec3::new(0.9, 0.6, 0.3), eta, nonlinear);
                out.push(crate::bsdf::RoughPlastic::new(params, dist, alpha));
            }
        }
        out
    })
}

/// Smooth plastics for the property tests: linear at η = 1.49, nonlinear at η = 2.4, and one
/// with a black base (the mirror lobe only).
pub(crate) fn smooth_plastics() -> [crate::bsdf::Plastic; 3] {
    [
        crate::bsdf::Plastic::new(plastic_params(Vec3::new(0.9, 0.6, 0.3), 1.49, false)),
        crate::bsdf::Plastic::new(plastic_params(Vec3::new(0.9, 0.6, 0.3), 2.4, true)),
        crate::bsdf::Plastic::new(plastic_params(Vec3::ZERO, 1.49, false)),
    ]
}

/// Rough dielectrics for the property tests: both distributions at α = 1e-4, 0.05, 0.3 and 1,
/// each seen from outside (η = 1.5) and from inside (η = 1/1.5).
pub(crate) fn rough_dielectrics() -> Vec<crate::bsdf::RoughDielectric> {
    let mut out = Vec::new();
    for dist in DISTRIBUTIONS {
        for alpha in [1e-4, 0.05, 0.3, 1.0] {
            let glass = crate::bsdf::RoughDielectric::new(
                dist,
                alpha,
                1.5,
                Vec3::new(0.9, 0.8, 0.7),
                Vec3::new(0.6, 0.8, 1.0),
            );
            out.push(glass);
            out.push(glass.seen_from_inside());
        }
    }
    out
}

/// A stream of uniforms in [0, 1) for the rough dielectric's choice of lobe (its third
/// uniform, beside the u a test feeds it): SplitMix64 (Steele et al. 2014) from `seed`.
pub(crate) struct LobeUniforms(u64);

impl LobeUniforms {
    pub(crate) fn new(seed: u64) -> Self {
        Self(seed)
    }

    pub(crate) fn next(&mut self) -> f32 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 40) as f32 / (1u64 << 24) as f32
    }
}
