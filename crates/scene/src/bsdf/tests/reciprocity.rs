//! Helmholtz reciprocity: f(wo, wi) = f(wi, wo).

use super::{log_alpha, model, upper_direction};
use crate::bsdf::{Diffuse, RoughConductor};
use glam::Vec3;
use proptest::prelude::*;
use radiant_sampling::testing::sidak_cases;

fn assert_reciprocal(a: Vec3, b: Vec3) -> Result<(), TestCaseError> {
    for (x, y) in a.to_array().into_iter().zip(b.to_array()) {
        prop_assert!(
            (x - y).abs() <= 1e-5 * x.abs().max(y.abs()),
            "f(wo, wi) = {a} but f(wi, wo) = {b}"
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(sidak_cases(20_000))]

    #[test]
    fn rough_conductor_is_reciprocal(
        (dist, fresnel) in model(), alpha in log_alpha(-4.0, 0.0),
        wo in upper_direction(), wi in upper_direction()
    ) {
        let bsdf = RoughConductor::new(dist, alpha, fresnel, Vec3::new(0.9, 0.7, 0.4));
        assert_reciprocal(bsdf.eval(wo, wi), bsdf.eval(wi, wo))?;
    }

    #[test]
    fn diffuse_is_reciprocal(wo in upper_direction(), wi in upper_direction()) {
        let bsdf = Diffuse { albedo: Vec3::new(0.9, 0.7, 0.4) };
        assert_reciprocal(bsdf.eval(wo, wi), bsdf.eval(wi, wo))?;
    }
}

/// Reciprocity with the mirror configuration, where D peaks.
#[test]
fn rough_conductor_is_reciprocal_at_the_peak() {
    let wo = Vec3::new(0.6, 0.0, 0.8);
    let wi = Vec3::new(-0.6, 0.0, 0.8);
    for (dist, fresnel) in [
        (crate::bsdf::MicrofacetDistribution::Ggx, super::GOLD),
        (crate::bsdf::MicrofacetDistribution::Beckmann, super::GOLD),
    ] {
        let bsdf = RoughConductor::new(dist, 1e-4, fresnel, Vec3::ONE);
        let (a, b) = (bsdf.eval(wo, wi), bsdf.eval(wi, wo));
        assert!(
            (a - b).abs().max_element() <= 1e-5 * a.max_element(),
            "{a} vs {b}"
        );
    }
}
