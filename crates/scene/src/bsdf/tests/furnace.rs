//! White furnace: ∫ f cosθi dωi ≤ 1 for energy-conserving BSDFs (design.md §3), by quadrature,
//! cross-checked against the mean sample weight.

use super::half_vector_domain::HalfVectorDomain;
use super::{DISTRIBUTIONS, direction, direction_z, integrate_sphere, rough};
use crate::bsdf::{Diffuse, Fresnel, RoughConductor};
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
