//! sample, eval and pdf describe the same distribution: a sampled direction's weight is
//! f·cosθi/pdf and its pdf is pdf(wo, wi).

use super::{log_alpha, model, upper_direction};
use crate::bsdf::{Diffuse, RoughConductor};
use glam::{Vec2, Vec3};
use proptest::prelude::*;
use radiant_sampling::testing::sidak_cases;
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};

/// Counts the cases a property ran and those it could not check (no sample drawn, or a pair f32
/// cannot resolve), so a property that checked nothing fails instead of passing vacuously.
struct Tally {
    cases: AtomicUsize,
    no_sample: AtomicUsize,
    unresolved: AtomicUsize,
}

impl Tally {
    const fn new() -> Self {
        Self {
            cases: AtomicUsize::new(0),
            no_sample: AtomicUsize::new(0),
            unresolved: AtomicUsize::new(0),
        }
    }

    fn case(&self) {
        self.cases.fetch_add(1, Relaxed);
    }

    /// Counts a case without a sample and returns `Ok(())` to end it.
    fn no_sample(&self) -> Result<(), TestCaseError> {
        self.no_sample.fetch_add(1, Relaxed);
        Ok(())
    }

    /// Counts a case f32 cannot resolve and returns `Ok(())` to end it.
    fn unresolved(&self) -> Result<(), TestCaseError> {
        self.unresolved.fetch_add(1, Relaxed);
        Ok(())
    }

    /// Runs `property`, prints how many cases it checked and skipped, and fails if it checked none.
    fn run(&self, name: &str, property: impl FnOnce()) {
        property();
        let cases = self.cases.load(Relaxed);
        let (none, unresolved) = (self.no_sample.load(Relaxed), self.unresolved.load(Relaxed));
        let checked = cases - none - unresolved;
        println!(
            "{name}: {checked} of {cases} cases checked; skipped {none} without a sample, \
             {unresolved} beyond f32 resolution"
        );
        assert!(checked > 0, "{name}: every case was skipped");
    }
}

static ROUGH_CONDUCTOR: Tally = Tally::new();
static DIFFUSE: Tally = Tally::new();
static ROUGH_PLASTIC: Tally = Tally::new();
static PLASTIC: Tally = Tally::new();

#[test]
fn rough_conductor_sample_agrees_with_eval_and_pdf() {
    ROUGH_CONDUCTOR.run("rough conductor", rough_conductor_sample_property);
}

#[test]
fn diffuse_sample_agrees_with_eval_and_pdf() {
    DIFFUSE.run("diffuse", diffuse_sample_property);
}

#[test]
fn rough_plastic_sample_agrees_with_eval_and_pdf() {
    ROUGH_PLASTIC.run("rough plastic", rough_plastic_sample_property);
}

#[test]
fn plastic_sample_agrees_with_eval_and_pdf() {
    PLASTIC.run("smooth plastic", plastic_sample_property);
}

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

    /// Run (and its skips counted) by [`rough_conductor_sample_agrees_with_eval_and_pdf`].
    fn rough_conductor_sample_property(
        (dist, fresnel) in model(), alpha in log_alpha(-4.0, 0.0),
        wo in upper_direction(), u in proptest::array::uniform2(0.0f32..1.0)
    ) {
        ROUGH_CONDUCTOR.case();
        let bsdf = RoughConductor::new(dist, alpha, fresnel, Vec3::new(0.9, 0.7, 0.4));
        let Some(s) = bsdf.sample(wo, Vec2::from(u)) else {
            return ROUGH_CONDUCTOR.no_sample();
        };
        // Pairs f32 cannot resolve are skipped (they are finite: see finite.rs).
        let Some(tol) = tolerance(alpha, wo, s.wi) else {
            return ROUGH_CONDUCTOR.unresolved();
        };
        let pdf = bsdf.pdf(wo, s.wi);
        prop_assert!((s.pdf - pdf).abs() <= tol * pdf, "pdf {} vs {pdf}", s.pdf);
        let expected = bsdf.eval(wo, s.wi) * s.wi.z / pdf;
        let err = (s.weight - expected).abs().max_element();
        let weight = s.weight;
        prop_assert!(err <= tol * expected.max_element() + 1e-6, "{weight} vs {expected}");
        prop_assert!(!s.is_delta);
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

    /// Run (and its skips counted) by [`diffuse_sample_agrees_with_eval_and_pdf`].
    fn diffuse_sample_property(
        wo in upper_direction(), u in proptest::array::uniform2(0.0f32..1.0)
    ) {
        DIFFUSE.case();
        let bsdf = Diffuse { albedo: Vec3::new(0.9, 0.7, 0.4) };
        let Some(s) = bsdf.sample(wo, Vec2::from(u)) else {
            return DIFFUSE.no_sample();
        };
        let pdf = bsdf.pdf(wo, s.wi);
        prop_assert!((s.pdf - pdf).abs() <= 1e-6 * pdf);
        let expected = bsdf.eval(wo, s.wi) * s.wi.z / pdf;
        prop_assert!((s.weight - expected).abs().max_element() <= 1e-5);
    }
}

proptest! {
    #![proptest_config(sidak_cases(20_000))]

    /// A rough plastic's sample has pdf = pdf(wo, wi) and weight f·cosθi/pdf (the mixture).
    /// Run (and its skips counted) by [`rough_plastic_sample_agrees_with_eval_and_pdf`].
    fn rough_plastic_sample_property(
        i in 0usize..10, wo in upper_direction(), u in proptest::array::uniform2(0.0f32..1.0)
    ) {
        ROUGH_PLASTIC.case();
        let bsdf = &super::rough_plastics()[i];
        let Some(s) = bsdf.sample(wo, Vec2::from(u)) else {
            return ROUGH_PLASTIC.no_sample();
        };
        let pdf = bsdf.pdf(wo, s.wi);
        prop_assert!((s.pdf - pdf).abs() <= 1e-5 * pdf, "pdf {} vs {pdf}", s.pdf);
        let expected = bsdf.eval(wo, s.wi) * s.wi.z / pdf;
        let err = (s.weight - expected).abs().max_element();
        prop_assert!(err <= 1e-5 * expected.max_element() + 1e-7, "{} vs {expected}", s.weight);
        prop_assert!(!s.is_delta);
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
    /// F·specular_reflectance/P_s. Run (and its skips counted) by
    /// [`plastic_sample_agrees_with_eval_and_pdf`].
    fn plastic_sample_property(
        j in 0usize..3, wo in upper_direction(), u in proptest::array::uniform2(0.0f32..1.0)
    ) {
        PLASTIC.case();
        let bsdf = super::smooth_plastics()[j];
        let Some(s) = bsdf.sample(wo, Vec2::from(u)) else {
            return PLASTIC.no_sample();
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

static ROUGH_DIELECTRIC: Tally = Tally::new();

#[test]
fn rough_dielectric_sample_agrees_with_eval_and_pdf() {
    ROUGH_DIELECTRIC.run("rough dielectric", rough_dielectric_sample_property);
}

/// Relative tolerance for a transmitted pair, or `None` beyond f32 resolution: the generalised
/// half vector m ∝ wo + η wi of the f32 wi carries ~2 ulp(1)·(1 + η)/|wo + η wi| of error,
/// against D's ~10/α relative change per unit of m.
fn transmission_tolerance(alpha: f32, eta: f32, wo: Vec3, wi: Vec3) -> Option<f32> {
    let conditioning = 10.0 / alpha * (2.0 * f32::EPSILON) * (1.0 + eta) / (wo + eta * wi).length();
    (conditioning < 0.01).then_some(2e-4 + conditioning)
}

proptest! {
    #![proptest_config(sidak_cases(20_000))]

    /// A rough dielectric's sample (reflected or transmitted) has pdf = pdf(wo, wi) and weight
    /// f·|cosθi|/pdf. Run (and its skips counted) by
    /// [`rough_dielectric_sample_agrees_with_eval_and_pdf`].
    fn rough_dielectric_sample_property(
        i in 0usize..16, wo in upper_direction(), u in proptest::array::uniform3(0.0f32..1.0)
    ) {
        ROUGH_DIELECTRIC.case();
        let bsdf = super::rough_dielectrics()[i];
        let Some(s) = bsdf.sample(wo, Vec2::new(u[0], u[1]), u[2]) else {
            return ROUGH_DIELECTRIC.no_sample();
        };
        let tol = if s.wi.z > 0.0 {
            tolerance(bsdf.alpha, wo, s.wi)
        } else {
            transmission_tolerance(bsdf.alpha, bsdf.eta, wo, s.wi)
        };
        let Some(tol) = tol else {
            return ROUGH_DIELECTRIC.unresolved();
        };
        let pdf = bsdf.pdf(wo, s.wi);
        prop_assert!((s.pdf - pdf).abs() <= tol * pdf, "pdf {} vs {pdf}", s.pdf);
        let expected = bsdf.eval(wo, s.wi) * s.wi.z.abs() / pdf;
        let err = (s.weight - expected).abs().max_element();
        let weight = s.weight;
        prop_assert!(err <= tol * expected.max_element() + 1e-6, "{weight} vs {expected}");
        prop_assert!(!s.is_delta);
    }

    /// Wherever a rough dielectric's f > 0 its pdf is > 0, on both sides.
    #[test]
    fn rough_dielectric_pdf_covers_eval_support(
        i in 0usize..16, wo in upper_direction(), wi in upper_direction(), below in any::<bool>()
    ) {
        let bsdf = super::rough_dielectrics()[i];
        let wi = if below { -wi } else { wi };
        let (f, pdf) = (bsdf.eval(wo, wi), bsdf.pdf(wo, wi));
        prop_assert!(!(f.max_element() > 0.0) || pdf > 0.0, "f = {f}, pdf = {pdf}");
    }
}
