//! The coating's terms against independent computations: the dielectric Fresnel term against
//! the complex (conductor) formula with k = 0, the diffuse Fresnel reflectance against adaptive
//! quadrature of its integral, and the rough table against adaptive quadrature of its own.

use super::rough_table::{external_transmission, internal_reflection, table_mu};
use super::*;
use crate::bsdf::MicrofacetDistribution;
use crate::bsdf::fresnel_conductor;
use crate::bsdf::tests::integrate_sphere;
use glam::Vec3;
use radiant_sampling::testing::{LobeDomain, adaptive_simpson};

#[test]
fn dielectric_fresnel_matches_the_complex_formula_without_absorption() {
    for eta in [1.2f32, 1.49, 2.4] {
        for i in 0..=100 {
            let c = i as f32 / 100.0;
            let (got, want) = (fresnel_dielectric(c, eta), fresnel_conductor(c, eta, 0.0));
            assert!(
                (got - want).abs() < 2e-5,
                "η={eta} cos={c}: {got} vs {want}"
            );
        }
        let normal = ((eta - 1.0) / (eta + 1.0)).powi(2);
        assert!((fresnel_dielectric(1.0, eta) - normal).abs() < 1e-6);
        assert_eq!(fresnel_dielectric(0.0, eta), 1.0);
    }
}

#[test]
fn total_internal_reflection_from_the_denser_side() {
    let eta = 1.0 / 1.5f32;
    let critical = (1.0 - eta * eta).sqrt();
    assert_eq!(fresnel_dielectric(critical * 0.99, eta), 1.0);
    assert!(fresnel_dielectric(critical * 1.01, eta) < 1.0);
    // Symmetry of the interface: F(θi, η) = F(θt, 1/η).
    let (cos_i, n) = (0.7f32, 1.5f32);
    let cos_t = (1.0 - (1.0 - cos_i * cos_i) / (n * n)).sqrt();
    assert!((fresnel_dielectric(cos_i, n) - fresnel_dielectric(cos_t, 1.0 / n)).abs() < 1e-6);
}

/// F_dr(η) = 2∫₀¹ F(μ, η) μ dμ, by adaptive quadrature (split at the critical angle).
fn diffuse_reflectance_integral(eta: f64) -> f64 {
    let mut f = |mu: f64| 2.0 * fresnel_dielectric(mu as f32, eta as f32) as f64 * mu;
    let critical = if eta < 1.0 {
        (1.0 - eta * eta).sqrt()
    } else {
        0.0
    };
    adaptive_simpson(&mut f, 0.0, critical, 1e-9, 30)
        + adaptive_simpson(&mut f, critical, 1.0, 1e-9, 30)
}

#[test]
fn the_diffuse_fresnel_reflectance_is_the_integral() {
    for eta in [1.1, 1.33, 1.49, 2.0, 2.419, 3.0, 10.0] {
        for e in [eta, 1.0 / eta] {
            let got = fresnel_diffuse_reflectance(e as f32) as f64;
            let want = diffuse_reflectance_integral(e);
            assert!((got - want).abs() < 2e-6, "η={e}: {got} vs {want}");
        }
    }
    // The reciprocity it is built on, checked on the integrals themselves.
    let (outside, inside) = (
        diffuse_reflectance_integral(1.49),
        diffuse_reflectance_integral(1.0 / 1.49),
    );
    assert!(((1.0 - outside) - 1.49f64.powi(2) * (1.0 - inside)).abs() < 1e-6);
    // Negative control: F_dr at η is not F_dr at 1/η.
    assert!(
        (fresnel_diffuse_reflectance(1.49) as f64 - diffuse_reflectance_integral(1.0 / 1.49)).abs()
            > 0.1
    );
}

#[test]
fn plastic_eta_is_validated() {
    assert_eq!(validate_plastic_eta(1.49), Ok(1.49));
    for bad in [1.0, 0.9, 10.5, f32::NAN, f32::INFINITY, -1.5] {
        assert!(validate_plastic_eta(bad).is_err(), "{bad}");
    }
}

/// ∫ D_wi(m)·g(m) dωm by adaptive quadrature over the sphere of m: the definition of the
/// table's entries, with nothing shared with the table's own quadrature but the integrand.
fn reference_integral(
    dist: MicrofacetDistribution,
    alpha: f32,
    wi: Vec3,
    g: impl Fn(Vec3) -> f32,
) -> f64 {
    let domain = LobeDomain::new(Vec3::Z, alpha.max(0.05) as f64);
    integrate_sphere(&domain, |m| {
        let visible = dist.g1_over_cos(alpha, wi, m) * wi.dot(m).max(0.0) * dist.d(alpha, m);
        (visible * g(m)) as f64
    })
}

const TABLE_CASES: [(MicrofacetDistribution, f32, f32); 7] = [
    (MicrofacetDistribution::Ggx, 0.1, 1.49),
    (MicrofacetDistribution::Ggx, 0.5, 1.49),
    (MicrofacetDistribution::Ggx, 0.3, 2.4),
    (MicrofacetDistribution::Beckmann, 0.1, 1.49),
    (MicrofacetDistribution::Beckmann, 0.5, 1.33),
    (MicrofacetDistribution::Beckmann, 0.6, 1.49),
    (MicrofacetDistribution::Beckmann, 1.0, 1.49),
];

#[test]
fn the_transmittance_table_matches_its_integral() {
    for (dist, alpha, eta) in TABLE_CASES {
        let table = RoughCoatingTable::new(dist, alpha, eta);
        for k in [0, 1, 8, 16, 20, 31, 40, 42, 59, 63] {
            let mu = table_mu(k);
            let wi = Vec3::new((1.0 - mu * mu).sqrt(), 0.0, mu);
            let want = reference_integral(dist, alpha, wi, |m| {
                external_transmission(dist, alpha, wi, m, eta)
            });
            let got = table.transmittance(mu) as f64;
            eprintln!("{dist:?} α={alpha} η={eta} μ={mu:.4}: table {got:.5} integral {want:.5}");
            assert!(
                (got - want).abs() < 2e-3,
                "{dist:?} α={alpha} μ={mu}: {got} vs {want}"
            );
        }
    }
}

#[test]
fn the_internal_reflectance_matches_its_integral() {
    for (dist, alpha, eta) in [TABLE_CASES[0], TABLE_CASES[4]] {
        let table = RoughCoatingTable::new(dist, alpha, eta);
        let sum: f64 = (0..ROUGH_TABLE_RES)
            .map(|k| {
                let mu = table_mu(k);
                let wi = Vec3::new((1.0 - mu * mu).sqrt(), 0.0, mu);
                mu as f64
                    * reference_integral(dist, alpha, wi, |m| {
                        internal_reflection(dist, alpha, wi, m, 1.0 / eta)
                    })
            })
            .sum();
        let want = 2.0 * sum / ROUGH_TABLE_RES as f64;
        let got = table.internal_reflectance() as f64;
        eprintln!("{dist:?} α={alpha} η={eta}: R_int {got:.5} integral {want:.5}");
        assert!(
            (got - want).abs() < 2e-3,
            "{dist:?} α={alpha}: {got} vs {want}"
        );
        // At α = 0.1 the smooth interface's F_dr(1/η) is near (roughness lowers it: the
        // masked part of the internally reflected light is lost).
        if alpha <= 0.1 {
            let smooth = fresnel_diffuse_reflectance(1.0 / eta) as f64;
            assert!(
                got < smooth && smooth - got < 0.06,
                "{got} vs smooth {smooth}"
            );
        }
    }
}

/// Negative control: a table built for another η is rejected by the same comparison.
#[test]
fn a_table_for_another_eta_is_rejected() {
    let (dist, alpha) = (MicrofacetDistribution::Ggx, 0.3);
    let wrong = RoughCoatingTable::new(dist, alpha, 1.7);
    let mu = table_mu(40);
    let wi = Vec3::new((1.0 - mu * mu).sqrt(), 0.0, mu);
    let want = reference_integral(dist, alpha, wi, |m| {
        external_transmission(dist, alpha, wi, m, 1.49)
    });
    assert!((wrong.transmittance(mu) as f64 - want).abs() > 2e-3);
}

/// The smooth limit: as α → 0, t(μ) → 1 − F(μ) (the facets are the mean surface).
#[test]
fn the_smooth_limit_transmits_one_minus_fresnel() {
    for dist in [
        MicrofacetDistribution::Ggx,
        MicrofacetDistribution::Beckmann,
    ] {
        let table = RoughCoatingTable::new(dist, 1e-3, 1.49);
        for mu in [0.2f32, 0.5, 0.9] {
            let want = 1.0 - fresnel_dielectric(mu, 1.49);
            assert!(
                (table.transmittance(mu) - want).abs() < 3e-3,
                "{dist:?} μ={mu}"
            );
        }
    }
}
