//! White furnace: ∫ f cosθi dωi ≤ 1 for energy-conserving BSDFs (design.md §3), by quadrature,
//! cross-checked against the mean sample weight.

use super::half_vector_domain::HalfVectorDomain;
use super::{DISTRIBUTIONS, direction, direction_z, integrate_sphere, rough};
use crate::bsdf::{
    BsdfSample, Dielectric, Diffuse, Fresnel, RoughConductor, ThinDielectric, fresnel_dielectric,
};
use glam::{Vec2, Vec3};
use radiant_sampling::testing::LobeDomain;

const ALPHAS: [f32; 6] = [1e-3, 1e-2, 0.1, 0.3, 0.6, 1.0];
const THETAS: [f64; 5] = [0.0, 45.0, 75.0, 89.0, 89.9];

/// ∫ f(wo, wi) cosθi dωi by quadrature in half-vector space (round lobes of width α even at
/// grazing wo, where the lobe about the mirror direction is a sliver).
fn directional_albedo(bsdf: &RoughConductor, wo: Vec3) -> f64 {
    let domain = HalfVectorDomain::new(wo, bsdf.alpha);
    integrate_sphere(&domain, |wi| (bsdf.eval(wo, wi).x * wi.z.max(0.0)) as f64)
}

/// E[weight] over a stratified n × n grid of u (declined samples count 0): the Monte Carlo
/// estimate of the same integral, through `sample` instead of `eval`.
fn mean_weight(bsdf: &RoughConductor, wo: Vec3, n: usize) -> f64 {
    let mut sum = 0.0;
    for j in 0..n {
        for i in 0..n {
            let u = Vec2::new((i as f32 + 0.5) / n as f32, (j as f32 + 0.5) / n as f32);
            if let Some(s) = bsdf.sample(wo, u) {
                sum += s.weight.x as f64;
            }
        }
    }
    sum / (n * n) as f64
}

#[test]
fn rough_conductor_conserves_energy() {
    for dist in DISTRIBUTIONS {
        for alpha in ALPHAS {
            for theta in THETAS {
                let wo = direction(theta, 15.0);
                let bsdf = rough(dist, alpha, Fresnel::None);
                let quad = directional_albedo(&bsdf, wo);
                let mc = mean_weight(&bsdf, wo, 300);
                eprintln!(
                    "furnace {dist:?} α={alpha} θo={theta}: ∫f cos = {quad:.6}, E[w] = {mc:.6}"
                );
                assert!(quad <= 1.0 + 1e-3, "{dist:?} α={alpha} θo={theta}: {quad}");
                assert!(
                    (quad - mc).abs() < 5e-3,
                    "{dist:?} α={alpha} θo={theta}: quadrature {quad} vs mean weight {mc}"
                );
            }
        }
    }
}

/// With α → 0 a rough conductor approaches a mirror: the albedo approaches 1 away from
/// grazing (this also shows the quadrature resolves the narrowest lobes).
#[test]
fn smooth_limit_reflects_everything() {
    for dist in DISTRIBUTIONS {
        for theta in [0.0, 30.0, 60.0] {
            let bsdf = rough(dist, 1e-3, Fresnel::None);
            let quad = directional_albedo(&bsdf, direction(theta, 0.0));
            assert!((quad - 1.0).abs() < 1e-3, "{dist:?} θo={theta}: {quad}");
        }
    }
}

/// The furnace at cosθo = 1e-6: finite, and ≤ 1.
#[test]
fn grazing_furnace_is_bounded() {
    for dist in DISTRIBUTIONS {
        for alpha in [1e-3, 0.1, 1.0] {
            let bsdf = rough(dist, alpha, Fresnel::None);
            let quad = directional_albedo(&bsdf, direction_z(1e-6, 0.0));
            assert!(
                (0.0..=1.0 + 1e-3).contains(&quad),
                "{dist:?} α={alpha}: {quad}"
            );
        }
    }
}

#[test]
fn diffuse_white_furnace_is_one() {
    let bsdf = Diffuse { albedo: Vec3::ONE };
    for wo in [Vec3::Z, direction(70.0, 0.0), direction(89.9, 90.0)] {
        let domain = LobeDomain::new(Vec3::Z, 1.0);
        let quad = integrate_sphere(&domain, |wi| (bsdf.eval(wo, wi).x * wi.z.max(0.0)) as f64);
        assert!((quad - 1.0).abs() < 1e-3, "{quad}");
    }
}

/// E[energy] of a delta BSDF at wo over a stratified u: the mean sample weight with the
/// dielectric's radiance scaling (1/η² into the far side) taken out, since it moves no energy.
fn mean_energy(sample: impl Fn(Vec2) -> Option<BsdfSample>, eta: f32, n: usize) -> f64 {
    let mut sum = 0.0;
    for i in 0..n {
        if let Some(s) = sample(Vec2::new((i as f32 + 0.5) / n as f32, 0.5)) {
            let scaling = if s.wi.z < 0.0 { eta * eta } else { 1.0 };
            sum += (s.weight.x * scaling) as f64;
        }
    }
    sum / n as f64
}

/// Lossless dielectrics (unit reflectance and transmittance) pass on all the energy at every
/// angle, from both sides, total internal reflection included: E = F + (1 − F) = 1, and their
/// albedo is 1. A sampler that forgets to cancel F in the reflected weight (F² + 1 − F) fails
/// the same check away from normal incidence (negative control).
#[test]
fn lossless_dielectrics_conserve_energy() {
    for eta in [1.333f32, 1.5046, 2.419] {
        let glass = Dielectric {
            eta,
            specular_reflectance: Vec3::ONE,
            specular_transmittance: Vec3::ONE,
        };
        let pane = ThinDielectric {
            eta,
            specular_reflectance: Vec3::ONE,
            specular_transmittance: Vec3::ONE,
        };
        for bsdf in [glass, glass.seen_from_inside()] {
            for theta in THETAS.into_iter().chain([30.0, 60.0]) {
                let wo = direction(theta, 15.0);
                let e = mean_energy(|u| bsdf.sample(wo, u), bsdf.eta, 4000);
                assert!((e - 1.0).abs() < 1e-6, "η={} θo={theta}: {e}", bsdf.eta);
                assert_eq!(bsdf.albedo(wo), Vec3::ONE);
                let e_thin = mean_energy(|u| pane.sample(wo, u), 1.0, 4000);
                assert!(
                    (e_thin - 1.0).abs() < 1e-6,
                    "thin η={eta} θo={theta}: {e_thin}"
                );
                // Negative control: the reflected weight left multiplied by F.
                let (f, _) = fresnel_dielectric(wo.z, bsdf.eta);
                let uncancelled = |u: Vec2| {
                    bsdf.sample(wo, u).map(|s| BsdfSample {
                        weight: if s.wi.z > 0.0 { s.weight * f } else { s.weight },
                        ..s
                    })
                };
                let bad = mean_energy(uncancelled, bsdf.eta, 4000);
                if f * (1.0 - f) > 2e-3 {
                    assert!((bad - 1.0).abs() > 1e-3, "η={} θo={theta}: {bad}", bsdf.eta);
                }
            }
        }
    }
}
