//! χ² goodness of fit of every sampler against its own pdf, and negative controls.

use super::half_vector_domain::{GlassDomain, HalfVectorDomain};
use super::{DISTRIBUTIONS, GOLD, direction, direction_z, log_alpha, rough};
use crate::bsdf::{Diffuse, Fresnel, MicrofacetDistribution, RoughConductor};
use glam::Vec3;
use proptest::prelude::*;
use radiant_sampling::testing::{ChiSquareOutcome, ChiSquareTest, SphereDomain, sidak_cases};

/// Family-wise significance level of every χ² family: α = 0.01 with a Šidák correction over
/// its cases (`radiant_sampling::testing::sidak_cases`; ../shared/design.md §3, "Testing
/// method", beside the repository).
const ALPHA_FW: f64 = 0.01;
/// Samples per χ² case.
const SAMPLES: usize = 500_000;
/// Cells: azimuth × polar parameter of the half vector.
const RESOLUTION: [usize; 2] = [32, 40];
/// Random (wo, α) cases per distribution, on top of the fixed ones.
const RANDOM_CASES: u32 = 8;

/// Fixed (wo, α) cases: normal to grazing (89.9° and cosθo = 1e-6), α from 1e-3 to 1.
/// A negative polar angle means "cosθo = 1e-6". Each distribution runs those that are
/// [`resolvable`] for it (all 13 for GGX, 12 for Beckmann).
const FIXED_CASES: [(f64, f32); 13] = [
    (0.0, 1e-3),
    (30.0, 1e-3),
    (85.0, 1e-3),
    (45.0, 1e-2),
    (89.9, 1e-2),
    (80.0, 0.05),
    (89.9, 0.1),
    (0.0, 0.2),
    (60.0, 0.3),
    (89.0, 0.5),
    (30.0, 1.0),
    (89.9, 1.0),
    (-1.0, 0.1),
];

/// Whether f32 directions resolve the lobe finely enough for the χ² cells.
///
/// The cells are laid out on the half vector m = (wo + wi)/|wo + wi|, recomputed from the f32
/// wi; it carries an error of ~ulp(1)/|wo + wi| = 6e-8/(2 wo·m), against cells ~0.08α wide.
/// - Lattice: for accepted samples wo·m ≳ max(cosθo, α)/2, so the error is below 1/200 of a
///   cell when α·max(cosθo, α) ≥ 8e-5. Past that (grazing wo with α ~ 1e-3, e.g. 89.9° and
///   α = 1e-3: a step of 1/4 cell) counts alias against the f32 lattice of wi.
/// - Edge-on facets: Beckmann's sampled density D(m)cosθm does not vanish as wo·m → 0 (the
///   visible-normal GGX density does), and at grazing those samples are accepted down to
///   wo·m = cosθo/2; their m is resolved only if α·cosθo ≥ 2e-6 (cosθo = 1e-6 fails).
///
/// Outside these bounds the χ² test would detect f32 rounding rather than the sampler.
fn resolvable(dist: MicrofacetDistribution, wo: Vec3, alpha: f32) -> bool {
    let lattice = alpha * wo.z.max(alpha) >= 8e-5;
    let edge_on = dist == MicrofacetDistribution::Ggx || alpha * wo.z >= 2e-6;
    lattice && edge_on
}

fn fixed_wo(theta: f64) -> Vec3 {
    if theta < 0.0 {
        direction_z(1e-6, 33.0)
    } else {
        direction(theta, 33.0)
    }
}

/// The χ² test of `sampler`'s directions against `pdf`, on cells laid out in half-vector
/// space with the lobe's width α.
fn chi2_rough(
    sampler: &RoughConductor,
    wo: Vec3,
    alpha: f32,
    pdf: impl Fn(Vec3) -> f64,
) -> ChiSquareOutcome {
    ChiSquareTest::new(HalfVectorDomain::new(wo, alpha))
        .with_samples(SAMPLES)
        .with_resolution(RESOLUTION)
        .with_quadrature_splits(2)
        .with_quadrature_tolerance(1e-5)
        .run(|u| sampler.sample(wo, u).map(|s| s.wi), pdf)
}

fn check_rough(
    dist: MicrofacetDistribution,
    fresnel: Fresnel,
    wo: Vec3,
    alpha: f32,
    cases: usize,
) -> ChiSquareOutcome {
    let bsdf = rough(dist, alpha, fresnel);
    let start = std::time::Instant::now();
    let outcome = chi2_rough(&bsdf, wo, alpha, |wi| bsdf.pdf(wo, wi) as f64);
    eprintln!(
        "χ² {dist:?} α={alpha:.3e} wo.z={:.3e}: {outcome} ({:.2?})",
        wo.z,
        start.elapsed()
    );
    let accepted = (SAMPLES - outcome.declined_samples) as f64 / SAMPLES as f64;
    // Declined samples are those below the horizon: ∫ pdf over the upper hemisphere must
    // equal the accepted fraction (binomial noise plus quadrature error).
    let sigma = (accepted * (1.0 - accepted) / SAMPLES as f64).sqrt();
    assert!(
        (outcome.pdf_integral - accepted).abs() < 6.0 * sigma + 1e-3,
        "{dist:?} α={alpha} wo={wo}: ∫pdf = {} but {accepted} of samples accepted",
        outcome.pdf_integral
    );
    assert!(
        outcome.passes(ALPHA_FW, cases),
        "{dist:?} α={alpha} wo={wo}: {outcome}"
    );
    outcome
}

fn fixed_cases(dist: MicrofacetDistribution) {
    let cases: Vec<(Vec3, f32)> = FIXED_CASES
        .iter()
        .map(|&(theta, alpha)| (fixed_wo(theta), alpha))
        .filter(|&(wo, alpha)| resolvable(dist, wo, alpha))
        .collect();
    assert!(cases.len() >= 12, "{dist:?}: only {} cases", cases.len());
    for (i, &(wo, alpha)) in cases.iter().enumerate() {
        let fresnel = if i % 2 == 0 { Fresnel::None } else { GOLD };
        check_rough(dist, fresnel, wo, alpha, cases.len());
    }
}

#[test]
fn ggx_sampling_matches_pdf_fixed_cases() {
    fixed_cases(MicrofacetDistribution::Ggx);
}

#[test]
fn beckmann_sampling_matches_pdf_fixed_cases() {
    fixed_cases(MicrofacetDistribution::Beckmann);
}

proptest! {
    #![proptest_config(sidak_cases(RANDOM_CASES))]

    #[test]
    fn ggx_sampling_matches_pdf_random_cases(
        theta in 0.0f64..=89.9, phi in 0.0f64..360.0, alpha in log_alpha(-3.0, 0.0)
    ) {
        prop_assume!(resolvable(MicrofacetDistribution::Ggx, direction(theta, phi), alpha));
        let cases = RANDOM_CASES as usize;
        check_rough(MicrofacetDistribution::Ggx, GOLD, direction(theta, phi), alpha, cases);
    }

    #[test]
    fn beckmann_sampling_matches_pdf_random_cases(
        theta in 0.0f64..=89.9, phi in 0.0f64..360.0, alpha in log_alpha(-3.0, 0.0)
    ) {
        prop_assume!(resolvable(MicrofacetDistribution::Beckmann, direction(theta, phi), alpha));
        let cases = RANDOM_CASES as usize;
        check_rough(MicrofacetDistribution::Beckmann, GOLD, direction(theta, phi), alpha, cases);
    }
}

#[test]
fn diffuse_sampling_matches_pdf() {
    let bsdf = Diffuse {
        albedo: Vec3::new(0.8, 0.5, 0.2),
    };
    let wos = [Vec3::Z, direction(60.0, 10.0), direction(89.9, 200.0)];
    for wo in wos {
        let outcome = ChiSquareTest::new(SphereDomain).with_samples(SAMPLES).run(
            |u| bsdf.sample(wo, u).map(|s| s.wi),
            |wi| bsdf.pdf(wo, wi) as f64,
        );
        eprintln!("χ² diffuse wo.z={:.3e}: {outcome}", wo.z);
        assert!(outcome.passes(ALPHA_FW, wos.len()), "{outcome}");
        assert!((outcome.pdf_integral - 1.0).abs() < 1e-3, "{outcome}");
    }
}

/// Negative control: Beckmann's sampler against GGX's pdf (the same α and wo) is rejected, at
/// the Šidák level of the family it controls (the fixed cases, the largest rough family).
#[test]
fn beckmann_sampler_with_ggx_pdf_is_rejected() {
    let cases = [(0.0, 1e-3), (30.0, 0.05), (60.0, 0.3), (45.0, 1.0)];
    for (theta, alpha) in cases {
        let wo = direction(theta, 33.0);
        let sampler = rough(MicrofacetDistribution::Beckmann, alpha, Fresnel::None);
        let ggx = rough(MicrofacetDistribution::Ggx, alpha, Fresnel::None);
        let outcome = chi2_rough(&sampler, wo, alpha, |wi| ggx.pdf(wo, wi) as f64);
        eprintln!("χ² negative control (Beckmann vs GGX pdf) α={alpha}: {outcome}");
        assert!(
            !outcome.passes(ALPHA_FW, FIXED_CASES.len()),
            "not rejected: θo={theta} α={alpha}: {outcome}"
        );
    }
}

/// Negative control: each distribution's pdf scaled by 1.05 is rejected (at the fixed cases'
/// level).
#[test]
fn scaled_pdf_is_rejected() {
    for dist in DISTRIBUTIONS {
        let (wo, alpha) = (direction(40.0, 0.0), 0.02);
        let bsdf = rough(dist, alpha, Fresnel::None);
        let outcome = chi2_rough(&bsdf, wo, alpha, |wi| 1.05 * bsdf.pdf(wo, wi) as f64);
        assert!(
            !outcome.passes(ALPHA_FW, FIXED_CASES.len()),
            "not rejected: {dist:?}: {outcome}"
        );
    }
}

/// The smooth plastic's sampler: its diffuse samples against `pdf` (the mirror samples are
/// declined, so ∫pdf must be the diffuse lobe's selection probability P_d), and the fraction of
/// mirror samples against P_s by a binomial z-test. Returns the χ² outcome and that z.
fn chi2_plastic(
    bsdf: &crate::bsdf::Plastic,
    wo: Vec3,
    pdf: impl Fn(Vec3) -> f64,
) -> (ChiSquareOutcome, f64) {
    let mirror = Vec3::new(-wo.x, -wo.y, wo.z);
    let outcome = ChiSquareTest::new(SphereDomain).with_samples(SAMPLES).run(
        |u| {
            let s = bsdf.sample(wo, u)?;
            assert!(
                !s.is_delta || s.wi == mirror,
                "a delta sample off the mirror: {s:?}"
            );
            (!s.is_delta).then_some(s.wi)
        },
        pdf,
    );
    let p_s = bsdf
        .lobe_probabilities(crate::bsdf::coating::fresnel_dielectric(
            wo.z,
            bsdf.params().eta,
        ))
        .0 as f64;
    let n = SAMPLES as f64;
    let z = (outcome.declined_samples as f64 - n * p_s) / (n * p_s * (1.0 - p_s)).sqrt().max(1e-9);
    (outcome, z)
}

#[test]
fn plastic_sampling_matches_its_lobe_probabilities_and_pdf() {
    let wos = [Vec3::Z, direction(60.0, 10.0), direction(85.0, 200.0)];
    let plastics = super::smooth_plastics();
    let cases = PLASTIC_CASES;
    assert_eq!(cases, wos.len() * 2);
    // |z| of a binomial count beyond the Šidák-corrected two-sided normal quantile fails.
    let z_limit = 4.0;
    for bsdf in &plastics[..2] {
        for wo in wos {
            let (outcome, z) = chi2_plastic(bsdf, wo, |wi| bsdf.pdf(wo, wi) as f64);
            eprintln!(
                "χ² plastic η={} wo.z={:.3e}: {outcome}, mirror z {z:.2}",
                bsdf.params().eta,
                wo.z
            );
            assert!(outcome.passes(ALPHA_FW, cases), "{outcome}");
            let accepted = 1.0 - outcome.declined_samples as f64 / SAMPLES as f64;
            assert!((outcome.pdf_integral - accepted).abs() < 6e-3, "{outcome}");
            assert!(z.abs() < z_limit, "mirror fraction off P_s: z = {z}");
        }
    }
}

/// Cases of the smooth plastic's χ² family (three wo on two plastics).
const PLASTIC_CASES: usize = 6;

/// Negative control: the diffuse pdf without the lobe-selection probability (cosθi/π alone)
/// is rejected, at the level of the family it controls.
#[test]
fn plastic_pdf_without_the_selection_probability_is_rejected() {
    let bsdf = super::smooth_plastics()[0];
    for wo in [Vec3::Z, direction(60.0, 10.0)] {
        let (outcome, _) = chi2_plastic(&bsdf, wo, |wi| {
            (wi.z.max(0.0) * core::f32::consts::FRAC_1_PI) as f64
        });
        assert!(
            !outcome.passes(ALPHA_FW, PLASTIC_CASES),
            "not rejected: {outcome}"
        );
    }
}

/// The rough plastic's mixed sampler (both lobes) against its mixture pdf, in half-vector cells
/// of the microfacet lobe's width.
fn chi2_rough_plastic(
    bsdf: &crate::bsdf::RoughPlastic,
    wo: Vec3,
    pdf: impl Fn(Vec3) -> f64,
) -> ChiSquareOutcome {
    ChiSquareTest::new(HalfVectorDomain::new(wo, bsdf.alpha().max(0.02)))
        .with_samples(SAMPLES)
        .with_resolution(RESOLUTION)
        .with_quadrature_splits(2)
        .with_quadrature_tolerance(1e-5)
        .run(|u| bsdf.sample(wo, u).map(|s| s.wi), pdf)
}

#[test]
fn rough_plastic_sampling_matches_pdf() {
    let plastics = super::rough_plastics();
    // (plastic, θo): GGX and Beckmann at α = 0.05, 0.3 and 1, from normal to 80°.
    let cases: [(usize, f64); ROUGH_PLASTIC_CASES] = [
        (2, 0.0),
        (3, 45.0),
        (4, 80.0),
        (7, 30.0),
        (8, 60.0),
        (9, 80.0),
    ];
    for (i, theta) in cases {
        let bsdf = &plastics[i];
        let wo = direction(theta, 33.0);
        let outcome = chi2_rough_plastic(bsdf, wo, |wi| bsdf.pdf(wo, wi) as f64);
        eprintln!(
            "χ² rough plastic {:?} α={} θo={theta}: {outcome}",
            bsdf.distribution(),
            bsdf.alpha()
        );
        assert!(outcome.passes(ALPHA_FW, cases.len()), "{outcome}");
        let accepted = 1.0 - outcome.declined_samples as f64 / SAMPLES as f64;
        assert!((outcome.pdf_integral - accepted).abs() < 6e-3, "{outcome}");
    }
}

/// Cases of the rough plastic's χ² family.
const ROUGH_PLASTIC_CASES: usize = 6;

/// Negative control: the mixture pdf with the diffuse lobe's selection probability left out
/// (P_s·p_s + cosθi/π) is rejected, at the level of the family it controls.
#[test]
fn rough_plastic_pdf_without_the_selection_probability_is_rejected() {
    let plastics = super::rough_plastics();
    for i in [3, 8] {
        let bsdf = &plastics[i];
        let wo = direction(40.0, 0.0);
        let (p_s, p_d) = bsdf.lobe_probabilities(bsdf.table().transmittance(wo.z));
        let outcome = chi2_rough_plastic(bsdf, wo, |wi| {
            let full = bsdf.pdf(wo, wi) as f64;
            let cosine = (wi.z.max(0.0) * core::f32::consts::FRAC_1_PI) as f64;
            full + (1.0 - p_d as f64) * cosine * (p_s > 0.0) as u8 as f64
        });
        assert!(
            !outcome.passes(ALPHA_FW, ROUGH_PLASTIC_CASES),
            "not rejected: {outcome}"
        );
    }
}

/// The rough dielectric's sampler over the whole sphere (reflections and refractions together)
/// against `pdf`, in [`GlassDomain`] cells (64 × 40: 32 azimuths per lobe). The lobe uniform
/// comes from its own stream; `choose` maps it (the identity for the real sampler).
fn chi2_glass(
    bsdf: &crate::bsdf::RoughDielectric,
    wo: Vec3,
    choose: impl Fn(f32) -> f32,
    pdf: impl Fn(Vec3) -> f64,
) -> ChiSquareOutcome {
    let mut lobe = super::LobeUniforms::new(0x5EED);
    ChiSquareTest::new(GlassDomain::new(wo, bsdf.alpha, bsdf.eta))
        .with_samples(SAMPLES)
        .with_resolution([2 * RESOLUTION[0], RESOLUTION[1]])
        .with_quadrature_splits(2)
        .with_quadrature_tolerance(1e-5)
        .run(
            |u| bsdf.sample(wo, u, choose(lobe.next())).map(|s| s.wi),
            pdf,
        )
}

/// The rough dielectric's χ² family: both distributions, α ∈ {0.05, 0.3, 1}, from outside
/// (η = 1.5) and inside (η = 1/1.5, i.e. wo below the surface's normal, the frame flipped to
/// it), wo at the normal, 60° and 85°. ∫pdf over the sphere equals the fraction of samples
/// accepted (the declined ones are microfacet reflections that leave below the horizon and
/// refractions that leave above it, which Mitsuba discards too: both the sampler and the pdf
/// give them nothing).
#[test]
fn rough_dielectric_sampling_matches_pdf() {
    let cases = ROUGH_DIELECTRIC_CASES;
    let mut ran = 0;
    for dist in DISTRIBUTIONS {
        for alpha in [0.05, 0.3, 1.0] {
            for eta in [1.5, 1.0 / 1.5] {
                for theta in [0.0, 60.0, 85.0] {
                    let bsdf =
                        crate::bsdf::RoughDielectric::new(dist, alpha, eta, Vec3::ONE, Vec3::ONE);
                    let wo = direction(theta, 33.0);
                    let start = std::time::Instant::now();
                    let outcome = chi2_glass(&bsdf, wo, |u| u, |wi| bsdf.pdf(wo, wi) as f64);
                    let accepted = 1.0 - outcome.declined_samples as f64 / SAMPLES as f64;
                    eprintln!(
                        "χ² rough dielectric {dist:?} α={alpha} η={eta:.4} θo={theta}: {outcome} \
                         ({:.2?})",
                        start.elapsed()
                    );
                    assert!(outcome.passes(ALPHA_FW, cases), "{outcome}");
                    let sigma = (accepted * (1.0 - accepted) / SAMPLES as f64).sqrt();
                    assert!(
                        (outcome.pdf_integral - accepted).abs() < 6.0 * sigma + 1e-3,
                        "∫pdf = {} but {accepted} accepted",
                        outcome.pdf_integral
                    );
                    ran += 1;
                }
            }
        }
    }
    assert_eq!(ran, cases);
}

/// Cases of the rough dielectric's χ² family.
const ROUGH_DIELECTRIC_CASES: usize = 36;

/// Negative controls at the family's level: the transmission pdf without the jacobian
/// η²|wi·m|/(wo·m + η wi·m)² of eq. 17 (pdf_m·(1 − F) alone), and a sampler that reflects with
/// probability ½ (whatever F) against the pdf that assumes F. Both are rejected, from outside
/// and inside.
#[test]
fn rough_dielectric_negative_controls_are_rejected() {
    for (dist, eta) in [
        (MicrofacetDistribution::Ggx, 1.5),
        (MicrofacetDistribution::Beckmann, 1.0 / 1.5),
    ] {
        let bsdf = crate::bsdf::RoughDielectric::new(dist, 0.3, eta, Vec3::ONE, Vec3::ONE);
        let wo = direction(40.0, 33.0);
        let no_jacobian = |wi: Vec3| {
            if wi.z >= 0.0 {
                return bsdf.pdf(wo, wi) as f64;
            }
            let h = wo + eta * wi;
            let m = h.normalize();
            let m = if m.z < 0.0 { -m } else { m };
            let full = bsdf.pdf(wo, wi) as f64;
            let jacobian = (eta * eta * -wi.dot(m) / h.length_squared()) as f64;
            if full > 0.0 && jacobian > 0.0 {
                full / jacobian
            } else {
                0.0
            }
        };
        let outcome = chi2_glass(&bsdf, wo, |u| u, no_jacobian);
        eprintln!("χ² negative control (no jacobian) {dist:?} η={eta}: {outcome}");
        assert!(
            !outcome.passes(ALPHA_FW, ROUGH_DIELECTRIC_CASES),
            "{outcome}"
        );
        // Reflect with probability ½: u_lobe 0 always reflects (F > 0), 1⁻ always refracts.
        let half = |u: f32| if u < 0.5 { 0.0 } else { 0.999_999_9 };
        let outcome = chi2_glass(&bsdf, wo, half, |wi| bsdf.pdf(wo, wi) as f64);
        eprintln!("χ² negative control (P(reflect) = ½) {dist:?} η={eta}: {outcome}");
        assert!(
            !outcome.passes(ALPHA_FW, ROUGH_DIELECTRIC_CASES),
            "{outcome}"
        );
    }
}
