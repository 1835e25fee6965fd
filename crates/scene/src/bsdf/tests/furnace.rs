//! White furnace: ∫ f cosθi dωi ≤ 1 for energy-conserving BSDFs (the normalisation check of
//! ../shared/design.md §3, "Testing method", beside the repository), by quadrature,
//! cross-checked against the mean sample weight.

use super::half_vector_domain::{GlassDomain, HalfVectorDomain};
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

/// E[weight] (red channel) of any sampler over a stratified n × n grid of u, delta samples
/// included.
fn mean_sample_weight(sample: impl Fn(Vec2) -> Option<crate::bsdf::BsdfSample>, n: usize) -> f64 {
    let mut sum = 0.0;
    for j in 0..n {
        for i in 0..n {
            let u = Vec2::new((i as f32 + 0.5) / n as f32, (j as f32 + 0.5) / n as f32);
            if let Some(s) = sample(u) {
                sum += s.weight.x as f64;
            }
        }
    }
    sum / (n * n) as f64
}

/// The smooth plastic's directional albedo: the mirror's F(cosθo)·specular_reflectance plus
/// ∫ f_d cosθi dωi by quadrature.
fn plastic_albedo(bsdf: &crate::bsdf::Plastic, wo: Vec3) -> f64 {
    let f_o = crate::bsdf::coating::fresnel_dielectric(wo.z, bsdf.params().eta) as f64;
    let domain = LobeDomain::new(Vec3::Z, 1.0);
    let diffuse = integrate_sphere(&domain, |wi| (bsdf.eval(wo, wi).x * wi.z.max(0.0)) as f64);
    f_o * bsdf.params().specular_reflectance.x as f64 + diffuse
}

/// A white plastic (ρ = 1, unit specular reflectance) reflects at most everything at every
/// angle, and exactly everything: the coating's internal diffuse reflectance is the exact
/// F_dr(1/η), which makes F + (1 − F)(1 − F_dr(η))/(η²(1 − F_dr(1/η))) = 1 by reciprocity.
/// The mean sample weight (mirror and diffuse samples alike) agrees.
#[test]
fn white_plastic_reflects_everything() {
    for eta in [1.05, 1.49, 2.419, 10.0] {
        for nonlinear in [false, true] {
            let bsdf = crate::bsdf::Plastic::new(super::plastic_params(Vec3::ONE, eta, nonlinear));
            for theta in THETAS {
                let wo = direction(theta, 15.0);
                let quad = plastic_albedo(&bsdf, wo);
                let mc = mean_sample_weight(|u| bsdf.sample(wo, u), 300);
                eprintln!(
                    "furnace plastic η={eta} nonlinear={nonlinear} θo={theta}: {quad:.6}, E[w] = {mc:.6}"
                );
                assert!(quad <= 1.0 + 1e-4, "η={eta} θo={theta}: {quad}");
                assert!(
                    (quad - 1.0).abs() < 1e-3 || nonlinear && quad < 1.0,
                    "η={eta} θo={theta}: {quad}"
                );
                assert!(
                    (quad - mc).abs() < 5e-3,
                    "η={eta} θo={theta}: {quad} vs {mc}"
                );
            }
        }
    }
}

/// A white rough plastic (ρ = 1, unit specular reflectance: every other one reflects less)
/// stays at or below 1 at every angle, by quadrature in half-vector cells, and its mean sample
/// weight agrees. It is below 1 by the masking losses of the coating (measured: 0.98 at
/// α = 0.01, 0.69 for GGX and 0.88 for Beckmann at α = 0.3: like Mitsuba's, the model has no
/// multiple scattering between facets).
#[test]
fn rough_plastic_conserves_energy() {
    let mut plastics = Vec::new();
    for dist in DISTRIBUTIONS {
        for alpha in [0.01, 0.3, 1.0] {
            let white = super::plastic_params(Vec3::ONE, 1.49, false);
            plastics.push(crate::bsdf::RoughPlastic::new(white, dist, alpha));
        }
    }
    for bsdf in &plastics {
        for theta in THETAS {
            let wo = direction(theta, 15.0);
            let domain = HalfVectorDomain::new(wo, bsdf.alpha().max(0.01));
            let quad = integrate_sphere(&domain, |wi| (bsdf.eval(wo, wi).x * wi.z.max(0.0)) as f64);
            let mc = mean_sample_weight(|u| bsdf.sample(wo, u), 300);
            eprintln!(
                "furnace rough plastic {:?} α={} ρ={} θo={theta}: {quad:.6}, E[w] = {mc:.6}",
                bsdf.distribution(),
                bsdf.alpha(),
                bsdf.params().diffuse_reflectance.x
            );
            assert!(quad <= 1.0 + 1e-3, "{bsdf:?} θo={theta}: {quad}");
            assert!(
                (quad - mc).abs() < 1e-2,
                "α={} θo={theta}: {quad} vs {mc}",
                bsdf.alpha()
            );
        }
    }
}

/// Negative control: a base reflectance of 1.05 (which loaders refuse) makes the white furnace
/// exceed 1, and the same check rejects it (for the rough plastic at α = 0.01, where the white
/// one's masking losses are smallest, 2%).
#[test]
fn a_plastic_base_above_one_fails_the_furnace() {
    let wo = direction(30.0, 0.0);
    let smooth = crate::bsdf::Plastic::new(super::plastic_params(Vec3::splat(1.05), 1.49, false));
    let quad = plastic_albedo(&smooth, wo);
    assert!(quad > 1.0 + 1e-3, "{quad}");
    for dist in DISTRIBUTIONS {
        let params = super::plastic_params(Vec3::splat(1.05), 1.49, false);
        let rough = crate::bsdf::RoughPlastic::new(params, dist, 0.01);
        let quad = integrate_sphere(&HalfVectorDomain::new(wo, 0.01), |wi| {
            (rough.eval(wo, wi).x * wi.z.max(0.0)) as f64
        });
        eprintln!("furnace negative control {dist:?}: {quad}");
        assert!(quad > 1.0 + 1e-3, "{dist:?}: {quad}");
    }
}

/// ∫ f(wo, wi) |cosθi| dωi over the whole sphere (reflection and transmission), by quadrature
/// in [`GlassDomain`] cells, with the radiance scaling 1/η² of the transmitted part taken out
/// (it moves no energy: it is undone on the way out), and the same through the sampler's mean
/// weight (over a stratified n × n grid of u, the lobe uniform from its own stream).
fn glass_energy(bsdf: &crate::bsdf::RoughDielectric, wo: Vec3, n: usize) -> (f64, f64) {
    let scaling = |wi: Vec3| if wi.z < 0.0 { bsdf.eta * bsdf.eta } else { 1.0 };
    let domain = GlassDomain::new(wo, bsdf.alpha.max(0.01), bsdf.eta);
    let quad = integrate_sphere(&domain, |wi| {
        (bsdf.eval(wo, wi).x * wi.z.abs() * scaling(wi)) as f64
    });
    let mut lobe = super::LobeUniforms::new(7);
    let mut sum = 0.0;
    for j in 0..n {
        for i in 0..n {
            let u = Vec2::new((i as f32 + 0.5) / n as f32, (j as f32 + 0.5) / n as f32);
            if let Some(s) = bsdf.sample(wo, u, lobe.next()) {
                sum += (s.weight.x * scaling(s.wi)) as f64;
            }
        }
    }
    (quad, sum / (n * n) as f64)
}

/// A lossless rough dielectric (unit reflectance and transmittance) passes on at most all the
/// energy, from both sides and at every angle (less by the masking losses: like Mitsuba's, the
/// model has no multiple scattering between facets), by quadrature and by the mean sample
/// weight alike.
#[test]
fn rough_dielectric_conserves_energy() {
    for dist in DISTRIBUTIONS {
        for alpha in [0.01, 0.1, 0.3, 1.0] {
            let glass = crate::bsdf::RoughDielectric::new(dist, alpha, 1.5, Vec3::ONE, Vec3::ONE);
            for bsdf in [glass, glass.seen_from_inside()] {
                for theta in [0.0, 45.0, 75.0, 89.0] {
                    let wo = direction(theta, 15.0);
                    let (quad, mc) = glass_energy(&bsdf, wo, 300);
                    eprintln!(
                        "furnace rough dielectric {dist:?} α={alpha} η={:.4} θo={theta}: \
                         ∫f|cos| = {quad:.6}, E[w] = {mc:.6}",
                        bsdf.eta
                    );
                    assert!(quad <= 1.0 + 1e-3, "{dist:?} α={alpha} θo={theta}: {quad}");
                    assert!(
                        (quad - mc).abs() < 1e-2,
                        "{dist:?} α={alpha} η={} θo={theta}: {quad} vs {mc}",
                        bsdf.eta
                    );
                }
            }
        }
    }
}

/// The smooth limit: at α = 1e-4 a lossless rough dielectric passes on all the energy, as the
/// smooth dielectric does (F + (1 − F) = 1), and its reflected share is the smooth
/// interface's F(cosθo); a transmittance of 1.05 (which loaders refuse) exceeds 1 in the same
/// check (negative control).
#[test]
fn smooth_limit_approaches_the_smooth_dielectric() {
    for dist in DISTRIBUTIONS {
        for eta in [1.5f32, 1.0 / 1.5] {
            for theta in [0.0, 30.0, 60.0] {
                let wo = direction(theta, 0.0);
                let bsdf = crate::bsdf::RoughDielectric::new(dist, 1e-4, eta, Vec3::ONE, Vec3::ONE);
                let smooth = Dielectric {
                    eta,
                    specular_reflectance: Vec3::ONE,
                    specular_transmittance: Vec3::ONE,
                };
                let (_, mc) = glass_energy(&bsdf, wo, 200);
                let want = smooth.albedo(wo).x as f64;
                assert!(
                    (mc - want).abs() < 2e-3,
                    "{dist:?} η={eta} θo={theta}: {mc} vs {want}"
                );
                // The reflected share: F of the smooth interface.
                let reflected = Vec3::new(1.0, 0.0, 0.0);
                let only_r = crate::bsdf::RoughDielectric {
                    specular_transmittance: Vec3::ZERO,
                    specular_reflectance: reflected,
                    ..bsdf
                };
                let (_, r) = glass_energy(&only_r, wo, 200);
                let (f, _) = fresnel_dielectric(wo.z, eta);
                assert!(
                    (r - f as f64).abs() < 2e-3,
                    "{dist:?} η={eta} θo={theta}: R {r} vs F {f}"
                );
                let hot = crate::bsdf::RoughDielectric {
                    specular_transmittance: Vec3::splat(1.05),
                    ..bsdf
                };
                let (_, e) = glass_energy(&hot, wo, 200);
                if f < 0.99 {
                    assert!(e > 1.0 + 1e-3, "{dist:?} η={eta} θo={theta}: {e}");
                }
            }
        }
    }
}
