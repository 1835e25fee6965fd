//! sample, eval and pdf describe the same distribution: a sampled direction's weight is
//! f·cosθi/pdf and its pdf is pdf(wo, wi).

use super::{log_alpha, model, upper_direction};
use crate::bsdf::{Diffuse, RoughConductor};
use glam::{Vec2, Vec3};
use proptest::prelude::*;
use radiant_sampling::testing::sidak_cases;

/// Relative tolerance for values recomputed from the half vector of a sampled wi, or `None`
/// where f32 cannot resolve it. m = (wo + wi)/|wo + wi| carries an absolute error of ~2 ulp(1)
/// / |wo + wi| (large when wo and wi are nearly opposite, at grazing), and D changes by
/// ~10/α relative per unit of error in m's tangential part.
fn tolerance(alpha: f32, wo: Vec3, wi: Vec3) -> Option<f32> {
    let conditioning = 10.0 / alpha * (2.0 * f32::EPSILON) / (wo + wi).length();
    (conditioning < 0.01).then_some(2e-4 + conditioning)
}

proptest! {
    #![proptest_config(sidak_cases(20_000))]

    #[test]
    fn rough_conductor_sample_agrees_with_eval_and_pdf(
        (dist, fresnel) in model(), alpha in log_alpha(-4.0, 0.0),
        wo in upper_direction(), u in proptest::array::uniform2(0.0f32..1.0)
    ) {
        let bsdf = RoughConductor::new(dist, alpha, fresnel, Vec3::new(0.9, 0.7, 0.4));
        if let Some(s) = bsdf.sample(wo, Vec2::from(u)) {
            // Pairs f32 cannot resolve are skipped (they are finite: see finite.rs).
            let Some(tol) = tolerance(alpha, wo, s.wi) else {
                return Ok(());
            };
            let pdf = bsdf.pdf(wo, s.wi);
            prop_assert!((s.pdf - pdf).abs() <= tol * pdf, "pdf {} vs {pdf}", s.pdf);
            let expected = bsdf.eval(wo, s.wi) * s.wi.z / pdf;
            let err = (s.weight - expected).abs().max_element();
            let weight = s.weight;
            prop_assert!(err <= tol * expected.max_element() + 1e-6, "{weight} vs {expected}");
            prop_assert!(!s.is_delta);
        }
    }

    /// Wherever f > 0 the pdf is > 0, so BSDF sampling alone misses no light.
    #[test]
    fn rough_conductor_pdf_covers_eval_support(
        (dist, fresnel) in model(), alpha in log_alpha(-4.0, 0.0),
        wo in upper_direction(), wi in upper_direction()
    ) {
        let bsdf = RoughConductor::new(dist, alpha, fresnel, Vec3::ONE);
        let (f, pdf) = (bsdf.eval(wo, wi), bsdf.pdf(wo, wi));
        prop_assert!(!(f.max_element() > 0.0) || pdf > 0.0, "f = {f}, pdf = {pdf}");
    }

    #[test]
    fn diffuse_sample_agrees_with_eval_and_pdf(
        wo in upper_direction(), u in proptest::array::uniform2(0.0f32..1.0)
    ) {
        let bsdf = Diffuse { albedo: Vec3::new(0.9, 0.7, 0.4) };
        if let Some(s) = bsdf.sample(wo, Vec2::from(u)) {
            let pdf = bsdf.pdf(wo, s.wi);
            prop_assert!((s.pdf - pdf).abs() <= 1e-6 * pdf);
            let expected = bsdf.eval(wo, s.wi) * s.wi.z / pdf;
            prop_assert!((s.weight - expected).abs().max_element() <= 1e-5);
        }
    }
}

proptest! {
    #![proptest_config(sidak_cases(20_000))]

    /// A rough plastic's sample has pdf = pdf(wo, wi) and weight f·cosθi/pdf (the mixture).
    #[test]
    fn rough_plastic_sample_agrees_with_eval_and_pdf(
        i in 0usize..10, wo in upper_direction(), u in proptest::array::uniform2(0.0f32..1.0)
    ) {
        let bsdf = &super::rough_plastics()[i];
        if let Some(s) = bsdf.sample(wo, Vec2::from(u)) {
            let pdf = bsdf.pdf(wo, s.wi);
            prop_assert!((s.pdf - pdf).abs() <= 1e-5 * pdf, "pdf {} vs {pdf}", s.pdf);
            let expected = bsdf.eval(wo, s.wi) * s.wi.z / pdf;
            let err = (s.weight - expected).abs().max_element();
            prop_assert!(err <= 1e-5 * expected.max_element() + 1e-7, "{} vs {expected}", s.weight);
            prop_assert!(!s.is_delta);
        }
    }

    /// Wherever a rough plastic's f > 0 its pdf is > 0.
    #[test]
    fn rough_plastic_pdf_covers_eval_support(
        i in 0usize..10, wo in upper_direction(), wi in upper_direction()
    ) {
        let bsdf = &super::rough_plastics()[i];
        let (f, pdf) = (bsdf.eval(wo, wi), bsdf.pdf(wo, wi));
        prop_assert!(!(f.max_element() > 0.0) || pdf > 0.0, "f = {f}, pdf = {pdf}");
    }

    /// A smooth plastic's diffuse sample has pdf = pdf(wo, wi) (which includes P_d) and weight
    /// f·cosθi/pdf; its mirror sample is the mirror direction with weight
    /// F·specular_reflectance/P_s.
    #[test]
    fn plastic_sample_agrees_with_eval_and_pdf(
        j in 0usize..3, wo in upper_direction(), u in proptest::array::uniform2(0.0f32..1.0)
    ) {
        let bsdf = super::smooth_plastics()[j];
        let Some(s) = bsdf.sample(wo, Vec2::from(u)) else {
            return Ok(());
        };
        let f_o = crate::bsdf::coating::fresnel_dielectric(wo.z, bsdf.params().eta);
        let (p_s, p_d) = bsdf.lobe_probabilities(f_o);
        if s.is_delta {
            prop_assert_eq!(s.wi, super::mirror(wo));
            let expected = bsdf.params().specular_reflectance * (f_o / p_s);
            prop_assert!((s.weight - expected).abs().max_element() <= 1e-5 * expected.max_element());
            prop_assert!(u[0] < p_s);
        } else {
            let pdf = bsdf.pdf(wo, s.wi);
            prop_assert!((s.pdf - pdf).abs() <= 1e-5 * pdf, "pdf {} vs {pdf}", s.pdf);
            prop_assert!((pdf - p_d * s.wi.z * core::f32::consts::FRAC_1_PI).abs() <= 1e-5 * pdf);
            let expected = bsdf.eval(wo, s.wi) * s.wi.z / pdf;
            let err = (s.weight - expected).abs().max_element();
            prop_assert!(err <= 1e-4 * expected.max_element() + 1e-7, "{} vs {expected}", s.weight);
        }
    }
}
