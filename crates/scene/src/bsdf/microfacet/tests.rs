//! Normalisation of D and of the visible normals, and the G1 forms.

use super::{MicrofacetDistribution, ggx};
use crate::bsdf::tests::{direction, integrate_sphere};
use glam::Vec3;
use radiant_sampling::testing::LobeDomain;

const ALPHAS: [f32; 6] = [1e-3, 1e-2, 0.1, 0.3, 0.7, 1.0];

/// ∫ D(m) cosθm dωm = 1 (the projected microfacet area is the macro-surface area).
#[test]
fn d_is_normalised() {
    for dist in [
        MicrofacetDistribution::Ggx,
        MicrofacetDistribution::Beckmann,
    ] {
        for alpha in ALPHAS {
            let domain = LobeDomain::new(Vec3::Z, alpha as f64);
            let total =
                integrate_sphere(&domain, |m| dist.d(alpha, m) as f64 * m.z.max(0.0) as f64);
            assert!(
                (total - 1.0).abs() < 1e-4,
                "{dist:?} α={alpha}: ∫D cos = {total}"
            );
        }
    }
}

/// ∫ D_wo(m) dωm = 1, i.e. ∫ G1(wo, m) max(0, wo·m) D(m) dωm = cosθo (Heitz 2014, the
/// projected-area condition):
/// exact for GGX's Smith G1; within the rational approximation's 0.35% for Beckmann.
#[test]
fn visible_normals_are_normalised() {
    for (dist, tolerance) in [
        (MicrofacetDistribution::Ggx, 1e-4),
        (MicrofacetDistribution::Beckmann, 4e-3),
    ] {
        for alpha in ALPHAS {
            for theta in [0.0, 30.0, 60.0, 80.0, 89.0, 89.9] {
                let wo = direction(theta, 20.0);
                let domain = LobeDomain::new(Vec3::Z, alpha as f64);
                let visible = |m: Vec3| {
                    (dist.g1(alpha, wo, m) * wo.dot(m).max(0.0) * dist.d(alpha, m)) as f64
                        / wo.z as f64
                };
                let total = integrate_sphere(&domain, visible);
                assert!(
                    (total - 1.0).abs() < tolerance,
                    "{dist:?} α={alpha} θo={theta}: ∫D_wo = {total}"
                );
            }
        }
    }
}

#[test]
fn the_sampled_normal_densities_integrate_to_one() {
    for dist in [
        MicrofacetDistribution::Ggx,
        MicrofacetDistribution::Beckmann,
    ] {
        for alpha in [1e-3, 0.2, 1.0] {
            let wo = direction(70.0, -40.0);
            let domain = LobeDomain::new(Vec3::Z, alpha as f64);
            let total = integrate_sphere(&domain, |m| dist.pdf_m(alpha, wo, m) as f64);
            assert!((total - 1.0).abs() < 1e-4, "{dist:?} α={alpha}: {total}");
        }
    }
}

/// The bounded form 2/(cosθ + √(cos²θ + α² sin²θ)) equals G1/cosθ with G1 = 1/(1 + Λ).
#[test]
fn ggx_g1_matches_lambda() {
    for alpha in [1e-4, 0.05, 0.5, 1.0] {
        for theta in [0.0, 10.0, 45.0, 80.0, 89.0, 89.9] {
            let v = direction(theta, 75.0);
            let want = 1.0 / (1.0 + ggx::lambda(alpha, v));
            let got = MicrofacetDistribution::Ggx.g1(alpha, v, Vec3::Z);
            assert!(
                (got - want).abs() < 1e-5 * want.max(1e-3),
                "α={alpha} θ={theta}"
            );
        }
    }
}

#[test]
fn g1_is_one_at_normal_incidence_and_zero_from_behind() {
    for dist in [
        MicrofacetDistribution::Ggx,
        MicrofacetDistribution::Beckmann,
    ] {
        assert_eq!(dist.g1(0.5, Vec3::Z, Vec3::Z), 1.0);
        let m = direction(60.0, 0.0);
        let behind = direction(80.0, 180.0);
        assert!(behind.dot(m) < 0.0);
        assert_eq!(dist.g1(0.5, behind, m), 0.0);
        assert!(dist.g1(0.5, direction(89.99, 0.0), Vec3::Z) < 0.01);
    }
}
