//! Helmholtz reciprocity: f(wo, wi) = f(wi, wo).

use super::{log_alpha, model, upper_direction};
use crate::bsdf::{Dielectric, Diffuse, RoughConductor, fresnel_dielectric};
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

/// The smooth dielectric's delta transport is reciprocal in Veach's generalised sense
/// (1997, §5.2: f(wo→wi)/η_i² = f(wi→wo)/η_o²): refracting wo into wi from one side and −wi's
/// mirror back from the other are chosen with the same probability 1 − F (the Fresnel term is
/// the same from both sides of the interface), and their weights are T/η² and T·η², so
/// both equal the transmittance T once the radiance scaling is taken out.
#[test]
fn dielectric_transmission_is_reciprocal_up_to_the_radiance_scaling() {
    let t = Vec3::new(0.9, 0.7, 0.4);
    for eta in [1.333f32, 1.5046, 2.419] {
        let outside = Dielectric {
            eta,
            specular_reflectance: Vec3::ONE,
            specular_transmittance: t,
        };
        let inside = outside.seen_from_inside();
        for i in 0..90 {
            let wo = super::direction(i as f64, 40.0);
            let (f_in, cos_t) = fresnel_dielectric(wo.z, eta);
            let into = outside.sample(wo, glam::Vec2::new(0.999_999, 0.0)).unwrap();
            if f_in >= 0.999_999 {
                continue;
            }
            assert!(into.wi.z < 0.0 && (into.wi.z + cos_t).abs() < 1e-6);
            // From inside, looking back along the refracted ray (frame flipped to its side).
            let back_wo = Vec3::new(into.wi.x, into.wi.y, -into.wi.z);
            let (f_out, _) = fresnel_dielectric(back_wo.z, eta.recip());
            assert!(
                (f_in - f_out).abs() < 1e-4,
                "η={eta} θ={i}: F {f_in} vs {f_out}"
            );
            let out = inside
                .sample(back_wo, glam::Vec2::new(0.999_999, 0.0))
                .unwrap();
            assert!((Vec3::new(out.wi.x, out.wi.y, -out.wi.z) - wo).length() < 1e-4);
            let (a, b) = (into.weight * eta * eta, out.weight / (eta * eta));
            assert!((a - t).abs().max_element() < 1e-6 && (b - t).abs().max_element() < 1e-6);
        }
    }
}
proptest! {
    #![proptest_config(sidak_cases(20_000))]

    #[test]
    fn plastics_are_reciprocal(
        i in 0usize..10, j in 0usize..3, wo in upper_direction(), wi in upper_direction()
    ) {
        let rough = &super::rough_plastics()[i];
        assert_reciprocal(rough.eval(wo, wi), rough.eval(wi, wo))?;
        let smooth = super::smooth_plastics()[j];
        assert_reciprocal(smooth.eval(wo, wi), smooth.eval(wi, wo))?;
    }
}

/// Negative control: a diffuse lobe with the Fresnel transmittance of wo alone, squared
/// (instead of (1 − F_o)(1 − F_i)), is not reciprocal, and the same check rejects it.
#[test]
fn a_one_sided_fresnel_product_is_not_reciprocal() {
    let bsdf = super::smooth_plastics()[0];
    let one_sided = |wo: Vec3| {
        let t = 1.0 - crate::bsdf::coating::fresnel_dielectric(wo.z, bsdf.params().eta);
        bsdf.eval(Vec3::Z, Vec3::Z) * t * t
    };
    let (wo, wi) = (super::direction(80.0, 0.0), super::direction(10.0, 90.0));
    assert!(assert_reciprocal(one_sided(wo), one_sided(wi)).is_err());
}

proptest! {
    #![proptest_config(sidak_cases(20_000))]

    /// A rough dielectric's reflection is reciprocal, f_r(wo, wi) = f_r(wi, wo), on each side;
    /// its transmission in Veach's generalised sense (1997, §5.2, with the radiance scaling):
    /// f_t(wo, wi)/η_o² = f_t(wi, wo)/η_i², the reverse pair being evaluated by the other
    /// side's BSDF (η → 1/η, the frame flipped to wi's side), i.e.
    /// f_t(wo, wi; η)·η² = f_t(−wi, −wo; 1/η) with η = η_i/η_o.
    #[test]
    fn rough_dielectric_is_reciprocal(
        i in 0usize..16, wo in upper_direction(), wi in upper_direction()
    ) {
        let bsdf = super::rough_dielectrics()[i];
        assert_reciprocal(bsdf.eval(wo, wi), bsdf.eval(wi, wo))?;
        // wi below the surface; seen from its side, −wi is up and −wo down.
        let below = -wi;
        let other = bsdf.seen_from_inside();
        let forward = bsdf.eval(wo, below) * (bsdf.eta * bsdf.eta);
        let backward = other.eval(wi, -wo);
        // The two sides form the generalised half vector from different f32 sums (wo + η wi
        // and wi + wo/η): its rounding δm ~ 2 ulp(1)(1 + η)/|wo + η wi| moves D by ~10/α
        // relative per unit near the peak (in the tails, see below), and the cosines wo·m, wi·m (in f_t, and in 1 − F, which near
        // grazing is ∝ cos) by (δm + ε)/cos relative (in two factors, on two sides). Where one
        // side's cosine is small the other side is near its critical angle, where its
        // cosθt = √(1 − sin²θ/η²) cancels to a relative error ~ε/cos²θt. Pairs beyond 1% of
        // these bounds are beyond f32 resolution.
        let h = wo + bsdf.eta * below;
        let m = h.normalize();
        let (cos_o, cos_t) = (wo.dot(m).abs(), below.dot(m).abs());
        let dm = 2.0 * f32::EPSILON * (1.0 + bsdf.eta) / h.length();
        // Beckmann's exp(−tan²θm/α²) takes δm times d(tan²θm/α²)/dθm = 2 sinθm/(α² cos³θm).
        let (sin_m, cos_m) = (m.truncate().length(), m.z.abs());
        let conditioning = 10.0 / bsdf.alpha * dm
            + 4.0 * sin_m * dm / (bsdf.alpha * bsdf.alpha * cos_m * cos_m * cos_m)
            + 4.0 * (dm + f32::EPSILON) / cos_o.min(cos_t)
            + 4.0 * f32::EPSILON / (cos_o.min(cos_t) * cos_o.min(cos_t));
        if conditioning < 0.01 {
            assert_transmission_reciprocal(forward, backward, 1e-5 + conditioning)?;
        }
    }
}

fn assert_transmission_reciprocal(a: Vec3, b: Vec3, tol: f32) -> Result<(), TestCaseError> {
    for (x, y) in a.to_array().into_iter().zip(b.to_array()) {
        prop_assert!(
            (x - y).abs() <= tol * x.abs().max(y.abs()),
            "f_t(wo, wi)·η² = {a} but f_t(−wi, −wo) from the other side = {b}"
        );
    }
    Ok(())
}

/// Negative control: the transmission without the radiance scaling's η² (comparing
/// f_t(wo, wi) with f_t(−wi, −wo) of the other side directly) is not reciprocal, and the same
/// check rejects it.
#[test]
fn rough_dielectric_transmission_needs_the_radiance_scaling() {
    let bsdf = super::rough_dielectrics()[4];
    let (wo, wi) = (super::direction(30.0, 0.0), -super::direction(20.0, 0.0));
    let other = bsdf.seen_from_inside();
    let (a, b) = (bsdf.eval(wo, wi), other.eval(-wi, -wo));
    assert!(a.max_element() > 0.0 && b.max_element() > 0.0, "{a} {b}");
    assert!(assert_transmission_reciprocal(a, b, 1e-4).is_err());
    assert!(assert_transmission_reciprocal(a * (bsdf.eta * bsdf.eta), b, 1e-4).is_ok());
}
