//! No NaN or inf anywhere in eval, sample or pdf, for α ∈ [1e-4, 1] and directions down to
//! grazing, on random inputs and on the explicit edge cases.

use super::{
    DISTRIBUTIONS, GOLD, direction, direction_z, log_alpha, mirror, model, upper_direction,
};
use crate::bsdf::{
    BsdfSample, Conductor, Dielectric, Diffuse, Fresnel, MicrofacetDistribution, RoughConductor,
    ThinDielectric,
};
use glam::{Vec2, Vec3};
use proptest::prelude::*;
use radiant_sampling::testing::sidak_cases;

/// The largest f32 below 1.
const ONE_MINUS_EPS: f32 = 1.0 - f32::EPSILON / 2.0;

fn check_value(f: Vec3, what: &str) {
    assert!(f.is_finite() && f.min_element() >= 0.0, "{what}: f = {f}");
}

fn check_pdf(pdf: f32, what: &str) {
    assert!(pdf.is_finite() && pdf >= 0.0, "{what}: pdf = {pdf}");
}

fn check_sample(s: Option<BsdfSample>, what: &str) {
    if let Some(s) = s {
        assert!(
            s.wi.is_finite() && (s.wi.length() - 1.0).abs() < 1e-4,
            "{what}: {s:?}"
        );
        assert!(s.wi.z > 0.0, "{what}: wi below the surface: {s:?}");
        assert!(
            s.weight.is_finite() && s.weight.min_element() >= 0.0,
            "{what}: {s:?}"
        );
        assert!(s.pdf.is_finite() && s.pdf > 0.0, "{what}: {s:?}");
    }
}

fn check_rough(bsdf: &RoughConductor, wo: Vec3, wi: Vec3, u: Vec2) {
    let what = format!("{bsdf:?} wo={wo} wi={wi} u={u}");
    check_value(bsdf.eval(wo, wi), &what);
    check_pdf(bsdf.pdf(wo, wi), &what);
    check_sample(bsdf.sample(wo, u), &what);
    let albedo = bsdf.albedo(wo);
    assert!(albedo.is_finite() && albedo.min_element() >= 0.0 && albedo.max_element() <= 1.0);
}

/// Directions above the surface, with cosθ down to 1e-30: beyond the supported 1e-6, where
/// products like α²cos⁴θ underflow.
fn any_upper_direction() -> impl Strategy<Value = Vec3> {
    prop_oneof![
        upper_direction(),
        ((-30.0f64..=0.0), 0.0f64..360.0).prop_map(|(e, phi)| direction_z(10f64.powf(e), phi)),
    ]
}

proptest! {
    #![proptest_config(sidak_cases(50_000))]

    #[test]
    fn rough_conductor_is_finite(
        (dist, fresnel) in model(), alpha in log_alpha(-4.0, 0.0),
        wo in any_upper_direction(), wi in any_upper_direction(),
        u in proptest::array::uniform2(0.0f32..1.0)
    ) {
        let bsdf = RoughConductor::new(dist, alpha, fresnel, Vec3::ONE);
        check_rough(&bsdf, wo, wi, Vec2::from(u));
        // The reflection of wo itself, where D peaks.
        check_rough(&bsdf, wo, mirror(wo), Vec2::from(u));
    }
}

/// Edge directions: normal, 89.9°, cosθ = 1e-6 and smaller, the horizon, below it, NaN.
fn edge_directions() -> Vec<Vec3> {
    let mut dirs = vec![
        Vec3::Z,
        direction(45.0, 30.0),
        direction(89.9, 0.0),
        direction(89.9, 135.0),
        direction_z(1e-6, 0.0),
        direction_z(1e-6, 250.0),
        direction_z(1e-20, 10.0),
        direction_z(1e-20, 100.0),
        direction_z(1e-38, 300.0),
        Vec3::new(1e-30, 0.0, 1.0),
        Vec3::X,
        Vec3::new(0.0, 0.6, -0.8),
        -Vec3::Z,
        Vec3::splat(f32::NAN),
    ];
    let more: Vec<Vec3> = dirs.iter().map(|&w| mirror(w)).collect();
    dirs.extend(more);
    dirs
}

fn edge_us() -> [Vec2; 7] {
    [
        Vec2::ZERO,
        Vec2::new(ONE_MINUS_EPS, ONE_MINUS_EPS),
        Vec2::new(0.0, ONE_MINUS_EPS),
        Vec2::new(ONE_MINUS_EPS, 0.0),
        Vec2::splat(0.5),
        Vec2::new(0.25, 0.75),
        Vec2::new(1e-9, 0.5),
    ]
}

#[test]
fn rough_conductor_edge_cases_are_finite() {
    // α beyond the invariant too (the methods clamp it): 0, NaN, 2.
    let alphas = [1e-4, 1e-3, 0.5, 1.0, 0.0, f32::NAN, 2.0];
    for dist in DISTRIBUTIONS {
        for fresnel in [Fresnel::None, GOLD] {
            for alpha in alphas {
                let bsdf = RoughConductor {
                    distribution: dist,
                    alpha,
                    fresnel,
                    specular_reflectance: Vec3::ONE,
                };
                for wo in edge_directions() {
                    for wi in edge_directions().into_iter().chain([wo]) {
                        for u in edge_us() {
                            check_rough(&bsdf, wo, wi, u);
                        }
                    }
                }
            }
        }
    }
}

/// The microfacet terms on their own, for any m (including m.z ≤ 0 and m.z → 0) and v.
#[test]
fn microfacet_terms_are_finite() {
    for dist in DISTRIBUTIONS {
        for alpha in [1e-4, 1e-3, 0.5, 1.0] {
            for m in edge_directions() {
                let d = dist.d(alpha, m);
                assert!(
                    d.is_finite() && d >= 0.0,
                    "{dist:?} α={alpha} m={m}: D = {d}"
                );
                for v in edge_directions() {
                    let g1 = dist.g1(alpha, v, m);
                    assert!(
                        (0.0..=1.0).contains(&g1),
                        "{dist:?} α={alpha} v={v} m={m}: {g1}"
                    );
                    let pdf = dist.pdf_m(alpha, v, m);
                    assert!(
                        pdf.is_finite() && pdf >= 0.0,
                        "{dist:?} α={alpha} v={v} m={m}"
                    );
                }
            }
            for wo in edge_directions().into_iter().filter(|w| w.z > 0.0) {
                for u in edge_us() {
                    let m = dist.sample_m(alpha, wo, u);
                    assert!(
                        m.is_finite() && (m.length() - 1.0).abs() < 1e-4,
                        "{dist:?} {wo} {u}"
                    );
                    assert!(m.z >= 0.0, "{dist:?} α={alpha} wo={wo} u={u}: {m}");
                }
            }
        }
    }
}

#[test]
fn below_the_surface_is_zero() {
    let down = Vec3::new(0.0, 0.6, -0.8);
    for dist in DISTRIBUTIONS {
        let bsdf = RoughConductor::new(dist, 0.3, GOLD, Vec3::ONE);
        assert_eq!(bsdf.eval(down, Vec3::Z), Vec3::ZERO);
        assert_eq!(bsdf.eval(Vec3::Z, down), Vec3::ZERO);
        assert_eq!(bsdf.pdf(Vec3::Z, down), 0.0);
        assert_eq!(bsdf.pdf(down, Vec3::Z), 0.0);
        assert!(bsdf.sample(down, Vec2::splat(0.3)).is_none());
        assert_eq!(bsdf.albedo(down), Vec3::ZERO);
    }
}

#[test]
fn diffuse_and_mirror_edge_cases_are_finite() {
    let diffuse = Diffuse { albedo: Vec3::ONE };
    let mirror_bsdf = Conductor {
        fresnel: GOLD,
        specular_reflectance: Vec3::ONE,
    };
    for wo in edge_directions() {
        for wi in edge_directions() {
            check_value(diffuse.eval(wo, wi), "diffuse");
            check_pdf(diffuse.pdf(wo, wi), "diffuse");
            check_value(mirror_bsdf.eval(wo, wi), "mirror");
            check_pdf(mirror_bsdf.pdf(wo, wi), "mirror");
        }
        for u in edge_us() {
            check_sample(diffuse.sample(wo, u), "diffuse");
            let s = mirror_bsdf.sample(wo, u);
            if let Some(s) = s {
                assert!(
                    s.wi.is_finite() && s.weight.is_finite() && s.wi.z > 0.0,
                    "{s:?}"
                );
            }
        }
    }
}

/// A delta sample of a transmissive BSDF: unit wi on either side (never on the horizon),
/// finite non-negative weight, pdf 1, `is_delta`.
fn check_transmissive_sample(s: Option<BsdfSample>, what: &str) {
    if let Some(s) = s {
        assert!(
            s.wi.is_finite() && (s.wi.length() - 1.0).abs() < 1e-4 && s.wi.z != 0.0,
            "{what}: {s:?}"
        );
        assert!(
            s.weight.is_finite() && s.weight.min_element() >= 0.0,
            "{what}: {s:?}"
        );
        assert!(s.pdf == 1.0 && s.is_delta, "{what}: {s:?}");
    }
}

/// The dielectrics at the edge directions and u, for indices from nearly matched to diamond
/// and beyond, from both sides (η and 1/η).
#[test]
fn dielectric_edge_cases_are_finite() {
    for eta in [1.0f32, 1.000277, 1.0001, 1.333, 1.5046, 2.419, 10.0] {
        for eta in [eta, eta.recip()] {
            let (r, t) = (Vec3::new(1.0, 0.5, 0.0), Vec3::new(0.0, 0.5, 1.0));
            let glass = Dielectric {
                eta,
                specular_reflectance: r,
                specular_transmittance: t,
            };
            let pane = ThinDielectric {
                eta,
                specular_reflectance: r,
                specular_transmittance: t,
            };
            for wo in edge_directions() {
                let what = format!("η={eta} wo={wo}");
                for wi in edge_directions() {
                    check_value(glass.eval(wo, wi), &what);
                    check_pdf(glass.pdf(wo, wi), &what);
                    check_value(pane.eval(wo, wi), &what);
                    check_pdf(pane.pdf(wo, wi), &what);
                }
                for u in edge_us() {
                    check_transmissive_sample(glass.sample(wo, u), &what);
                    check_transmissive_sample(pane.sample(wo, u), &what);
                }
                for a in [glass.albedo(wo), pane.albedo(wo)] {
                    assert!(a.is_finite() && a.min_element() >= 0.0 && a.max_element() <= 1.0);
                }
            }
        }
    }
}

/// A smooth plastic's every method is finite on the edge directions and uniforms, for every
/// test plastic and the extreme IORs (just above 1, and 10).
#[test]
fn plastic_edge_cases_are_finite() {
    let mut plastics = super::smooth_plastics().to_vec();
    for eta in [1.0001, 10.0] {
        plastics.push(crate::bsdf::Plastic::new(super::plastic_params(
            Vec3::ONE,
            eta,
            true,
        )));
    }
    for bsdf in &plastics {
        for wo in edge_directions() {
            for wi in edge_directions() {
                check_value(bsdf.eval(wo, wi), "plastic");
                check_pdf(bsdf.pdf(wo, wi), "plastic");
            }
            for u in edge_us() {
                let s = bsdf.sample(wo, u);
                match s {
                    Some(s) if s.is_delta => {
                        assert!(s.wi == mirror(wo) && s.weight.is_finite(), "{s:?}");
                        assert!(s.weight.min_element() >= 0.0 && s.pdf == 1.0, "{s:?}");
                    }
                    other => check_sample(other, &format!("plastic wo={wo} u={u}")),
                }
            }
            let albedo = bsdf.albedo(wo);
            assert!(
                albedo.is_finite() && albedo.min_element() >= 0.0 && albedo.max_element() <= 1.0
            );
        }
    }
}

/// Every test rough plastic (α from 1e-4 to 1, both distributions, two IORs) is finite on the
/// edge directions and uniforms.
#[test]
fn rough_plastic_edge_cases_are_finite() {
    let mut plastics = super::rough_plastics().to_vec();
    for eta in [1.0001, 10.0] {
        let params = super::plastic_params(Vec3::ONE, eta, false);
        plastics.push(crate::bsdf::RoughPlastic::new(
            params,
            MicrofacetDistribution::Ggx,
            0.2,
        ));
    }
    for bsdf in &plastics {
        for wo in edge_directions() {
            for wi in edge_directions().into_iter().chain([wo]) {
                let what = format!(
                    "{:?} α={} wo={wo} wi={wi}",
                    bsdf.distribution(),
                    bsdf.alpha()
                );
                check_value(bsdf.eval(wo, wi), &what);
                check_pdf(bsdf.pdf(wo, wi), &what);
            }
            for u in edge_us() {
                check_sample(bsdf.sample(wo, u), &format!("rough plastic wo={wo} u={u}"));
            }
            let albedo = bsdf.albedo(wo);
            assert!(
                albedo.is_finite() && albedo.min_element() >= 0.0 && albedo.max_element() <= 1.0
            );
        }
    }
}

proptest! {
    #![proptest_config(sidak_cases(20_000))]

    #[test]
    fn plastics_are_finite(
        i in 0usize..10, j in 0usize..3,
        wo in any_upper_direction(), wi in any_upper_direction(),
        u in proptest::array::uniform2(0.0f32..1.0)
    ) {
        let rough = &super::rough_plastics()[i];
        let smooth = super::smooth_plastics()[j];
        let u = Vec2::from(u);
        let what = format!("α={} wo={wo} wi={wi} u={u}", rough.alpha());
        for wi in [wi, mirror(wo)] {
            check_value(rough.eval(wo, wi), &what);
            check_pdf(rough.pdf(wo, wi), &what);
            check_value(smooth.eval(wo, wi), &what);
            check_pdf(smooth.pdf(wo, wi), &what);
        }
        check_sample(rough.sample(wo, u), &what);
        if let Some(s) = smooth.sample(wo, u) {
            prop_assert!(s.weight.is_finite() && s.weight.min_element() >= 0.0 && s.wi.z > 0.0, "{s:?}");
        }
    }
}

/// A rough dielectric's sample: unit wi on either side (never on the horizon), finite
/// non-negative weight, finite pdf > 0, not a delta.
fn check_rough_glass_sample(s: Option<BsdfSample>, what: &str) {
    if let Some(s) = s {
        assert!(
            s.wi.is_finite() && (s.wi.length() - 1.0).abs() < 1e-4 && s.wi.z != 0.0,
            "{what}: {s:?}"
        );
        assert!(
            s.weight.is_finite() && s.weight.min_element() >= 0.0,
            "{what}: {s:?}"
        );
        assert!(
            s.pdf.is_finite() && s.pdf > 0.0 && !s.is_delta,
            "{what}: {s:?}"
        );
    }
}

fn check_rough_glass(bsdf: &crate::bsdf::RoughDielectric, wo: Vec3, wi: Vec3, u: Vec2, lobe: f32) {
    let what = format!("{bsdf:?} wo={wo} wi={wi} u={u} lobe={lobe}");
    for wi in [wi, -wi] {
        check_value(bsdf.eval(wo, wi), &what);
        check_pdf(bsdf.pdf(wo, wi), &what);
    }
    check_rough_glass_sample(bsdf.sample(wo, u, lobe), &what);
    let albedo = bsdf.albedo(wo);
    assert!(albedo.is_finite() && albedo.min_element() >= 0.0 && albedo.max_element() <= 1.0);
}

/// Rough dielectrics (α from 1e-4 to 1, both distributions, nearly matched to diamond and
/// beyond, from both sides) at the edge directions (each also mirrored below the surface),
/// uniforms and lobe choices, and the straight-through and mirror pairs where D peaks.
#[test]
fn rough_dielectric_edge_cases_are_finite() {
    let mut glasses = super::rough_dielectrics();
    for eta in [1.000277f32, 1.0001, 2.419, 10.0] {
        for dist in DISTRIBUTIONS {
            let g = crate::bsdf::RoughDielectric::new(dist, 1e-4, eta, Vec3::ONE, Vec3::ONE);
            glasses.extend([g, g.seen_from_inside()]);
        }
    }
    for bsdf in &glasses {
        for wo in edge_directions() {
            for wi in edge_directions().into_iter().chain([wo, mirror(wo), -wo]) {
                check_rough_glass(bsdf, wo, wi, Vec2::splat(0.5), 0.5);
            }
            for u in edge_us() {
                for lobe in [0.0, 0.5, ONE_MINUS_EPS] {
                    check_rough_glass(bsdf, wo, Vec3::Z, u, lobe);
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(sidak_cases(20_000))]

    #[test]
    fn rough_dielectric_is_finite(
        i in 0usize..16, wo in any_upper_direction(), wi in any_upper_direction(),
        u in proptest::array::uniform3(0.0f32..1.0)
    ) {
        let bsdf = super::rough_dielectrics()[i];
        check_rough_glass(&bsdf, wo, wi, Vec2::new(u[0], u[1]), u[2]);
        check_rough_glass(&bsdf, wo, mirror(wo), Vec2::new(u[0], u[1]), u[2]);
    }
}
