//! Fresnel reflectance of a dielectric interface and its hemispherical average.

use super::gauss_legendre::gauss_legendre;

/// The coating's Fresnel reflectance F(cosθi, η): the reflectance of the shared exact form,
/// [`crate::bsdf::fresnel_dielectric`] (pbrt-v4 §9.3.2; Mitsuba 3's `fresnel`), with η = n_t/n_i
/// across the interface (η < 1 from the denser side: total internal reflection gives 1).
#[inline]
pub fn fresnel_dielectric(cos_theta_i: f32, eta: f32) -> f32 {
    crate::bsdf::fresnel::fresnel_dielectric(cos_theta_i, eta).0
}

/// Gauss–Legendre nodes of [`fresnel_diffuse_reflectance`]'s integral.
const DIFFUSE_NODES: usize = 64;

/// The diffuse Fresnel reflectance F_dr(η) = 2∫₀¹ F(μ, η) μ dμ: the fraction of uniform
/// (cosine-weighted) incident light a smooth interface of relative IOR η reflects (pbrt-v3
/// §11.4.1, `FresnelMoment1`).
///
/// For η ≥ 1 (from the rarer side) the integrand is smooth on [0, 1] and a 64-point
/// Gauss–Legendre rule gives it to f32 precision. From the denser side (η < 1), total internal
/// reflection makes it steep at the critical angle, so it is formed from the other side by
/// reciprocity, 1 − F_dr(η) = (1 − F_dr(1/η))/η² (the radiance transmitted each way; exact).
///
/// Mitsuba 3's `fresnel_diffuse_reflectance` uses polynomial fits instead (Egan & Hilgeman
/// 1973 for η < 1, d'Eon & Irving 2011 for η ≥ 1). Their error does not respect that identity:
/// at the default η = 1.49 the fitted F_dr(1/η) is 0.0005 too large, which makes Mitsuba's
/// white plastic reflect 1.0012 at normal incidence, 3% more at η = 2.419, and the interior fit
/// exceeds 1 near η = 3.9. Radiant uses the integral, so its plastics pass the white furnace;
/// the image difference at η ≤ 2 is below 0.12% of the diffuse lobe.
pub fn fresnel_diffuse_reflectance(eta: f32) -> f32 {
    if eta < 1.0 {
        let outside = fresnel_diffuse_reflectance(1.0 / eta) as f64;
        let eta = eta as f64;
        return (1.0 - (1.0 - outside) * eta * eta).clamp(0.0, 1.0) as f32;
    }
    static RULE: std::sync::OnceLock<Vec<(f64, f64)>> = std::sync::OnceLock::new();
    let rule = RULE.get_or_init(|| gauss_legendre(DIFFUSE_NODES));
    let sum: f64 = rule
        .iter()
        .map(|&(x, w)| {
            let mu = 0.5 * x + 0.5;
            w * mu * fresnel_dielectric(mu as f32, eta) as f64
        })
        .sum();
    // 2∫₀¹ F μ dμ with dμ = dx/2.
    sum.clamp(0.0, 1.0) as f32
}
