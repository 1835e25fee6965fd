//! Deliberate estimator faults for negative-control tests, and the hooks the hot paths call.
//!
//! A statistical test must be able to fail: the integration tests inject a known bug (a light
//! pdf without its pick probability, a lobe's density without its selection probability, two
//! light-selection modes mixed up in MIS) and check that the same test rejects the faulty
//! estimator. The faults exist only with the crate feature `fault-injection`, which the test
//! package enables; without it [`Strategy`] has no `fault` field and every hook below is the
//! correct estimator alone, so shipped builds test nothing per sample. With it, behaviour is
//! that of the faulty estimator when a fault is set and of the correct one otherwise.
//!
//! Each hook is the one place its quantity is taken from (the correct value when no fault is
//! set), so each call site in the integrators is one line.

#[cfg(feature = "fault-injection")]
use crate::fault_kind::Fault;
use crate::shading::surface::SurfaceHit;
use crate::strategy::Strategy;
use radiant_scene::LightTable;
use radiant_scene::bsdf::BsdfSample;

/// The pick probability a next-event light sample's density carries: `pick_pmf`, the
/// probability with which `light_select` chose the light (1 under `Fault::OmitPickProbability`).
#[inline(always)]
#[cfg_attr(not(feature = "fault-injection"), allow(unused_variables))]
pub(crate) fn nee_pick_pmf(strategy: &Strategy, pick_pmf: f64) -> f32 {
    #[cfg(feature = "fault-injection")]
    if strategy.fault == Fault::OmitPickProbability {
        return 1.0;
    }
    pick_pmf as f32
}

/// The pick probability of `light` in the light technique's density that weights emission found
/// by direction sampling: its selection pmf under `light_select` (1 under
/// `Fault::OmitPickProbability`, the uniform pmf under `Fault::UniformPickPmfInMis`).
#[inline(always)]
pub(crate) fn emission_pick_pmf(lights: &LightTable, strategy: &Strategy, light: u32) -> f64 {
    #[cfg(feature = "fault-injection")]
    match strategy.fault {
        Fault::OmitPickProbability => return 1.0,
        Fault::UniformPickPmfInMis => {
            return lights.selection_pmf(crate::strategy::LightSelection::Uniform, light);
        }
        Fault::None
        | Fault::OmitLobeSelection
        | Fault::OmitTrianglePick
        | Fault::GuidePdfOnly
        | Fault::EnvironmentWithoutJacobian => {}
    }
    lights.selection_pmf(strategy.light_select, light)
}

/// The probability `pmf` of the triangle picked within a triangle light, as the density of a
/// point sampled on it by solid angle carries it (1 under `Fault::OmitTrianglePick`).
#[inline(always)]
#[cfg_attr(not(feature = "fault-injection"), allow(unused_variables))]
pub(crate) fn triangle_pick_pmf(strategy: &Strategy, pmf: f64) -> f32 {
    #[cfg(feature = "fault-injection")]
    if strategy.fault == Fault::OmitTrianglePick {
        return 1.0;
    }
    pmf as f32
}

/// The density per steradian `pdf` of the environment map `map` at unit world direction `w`
/// as the light technique takes it: `pdf` (times sin θ, leaving out the Jacobian, under
/// `Fault::EnvironmentWithoutJacobian`).
#[inline(always)]
#[cfg_attr(not(feature = "fault-injection"), allow(unused_variables))]
pub(crate) fn environment_pdf(
    strategy: &Strategy,
    map: &radiant_scene::EnvironmentMap,
    w: glam::Vec3,
    pdf: f32,
) -> f32 {
    #[cfg(feature = "fault-injection")]
    if strategy.fault == Fault::EnvironmentWithoutJacobian {
        let local = map.to_local * w;
        return pdf * (local.x * local.x + local.z * local.z).sqrt();
    }
    pdf
}

/// The continuation's direction sample `bs` at `s` as the estimator uses it: `bs` itself
/// (rewritten by `Fault::OmitLobeSelection`, see `omit_lobe_selection`).
#[inline(always)]
#[cfg_attr(not(feature = "fault-injection"), allow(unused_variables))]
pub(crate) fn direction_sample(strategy: &Strategy, s: &SurfaceHit, bs: BsdfSample) -> BsdfSample {
    #[cfg(feature = "fault-injection")]
    if strategy.fault == Fault::OmitLobeSelection {
        return omit_lobe_selection(s, bs);
    }
    bs
}

/// `Fault::OmitLobeSelection`: a non-delta sample of a material with a delta lobe beside others
/// gets the cosine density of its diffuse lobe alone, as if that lobe were always chosen.
#[cfg(feature = "fault-injection")]
fn omit_lobe_selection(s: &SurfaceHit, mut bs: BsdfSample) -> BsdfSample {
    use crate::shading::bsdf_dispatch;
    use radiant_sampling::warp::cosine_hemisphere_pdf;
    let mixed = bsdf_dispatch::has_delta_lobe(s.material) && !bsdf_dispatch::is_delta(s.material);
    let p = cosine_hemisphere_pdf(bs.wi);
    if mixed && !bs.is_delta && p > 0.0 {
        bs.weight *= bs.pdf / p;
        bs.pdf = p;
    }
    bs
}

/// The density a guided continuation divides by: `p_mixture`, the one-sample mixture's
/// (`p_guide`, the guide's alone, under `Fault::GuidePdfOnly`).
#[inline(always)]
#[cfg_attr(not(feature = "fault-injection"), allow(unused_variables))]
pub(crate) fn guided_pdf(strategy: &Strategy, p_guide: f32, p_mixture: f32) -> f32 {
    #[cfg(feature = "fault-injection")]
    if strategy.fault == Fault::GuidePdfOnly {
        return p_guide;
    }
    p_mixture
}
