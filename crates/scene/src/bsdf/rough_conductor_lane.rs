//! The GGX rough conductor without a Fresnel term, f and pdf in one branch-free function, for
//! SIMD lane kernels (the wavefront integrator's light lanes).

use super::rough_conductor::clamp_alpha;
use core::f32::consts::FRAC_1_PI;
use glam::Vec3;

/// [`RoughConductor::eval`](super::RoughConductor::eval) and
/// [`RoughConductor::pdf`](super::RoughConductor::pdf) of a GGX rough conductor with
/// `Fresnel::None`, roughness `alpha` and `specular_reflectance` at (wo, wi), bit for bit:
/// f = F·D(m)·(G1/cosθ)(wo)·(G1/cosθ)(wi)/4 with F = 1·specular_reflectance (Walter et al. 2007,
/// eqs. 20, 23 and 33), pdf = G1(wo, m)·D(m)/(4 cosθo) (Heitz 2018), m the half vector.
///
/// The scalar methods' IEEE operations in their order, with every early return turned into a
/// select on values computed unconditionally (no operation here can trap, and a discarded value
/// never reaches the result), so a loop calling this has no branches and vectorises.
#[inline(always)]
pub fn ggx_eval_pdf_lane(
    alpha: f32,
    specular_reflectance: Vec3,
    wo: Vec3,
    wi: Vec3,
) -> (Vec3, f32) {
    let alpha = clamp_alpha(alpha);
    let above = wo.z > 0.0 && wi.z > 0.0;
    // half_vector: m = h/|h|, wo·m = |h|/2.
    let h = wo + wi;
    let len = h.length();
    let m = h * len.recip();
    let cos_om = 0.5 * len;
    let defined = above && len > 0.0;
    let g1_over_cos = |v: Vec3| ggx_g1_over_cos_lane(alpha, v, m);
    let d = ggx_d_lane(alpha, m);
    let g_wo = g1_over_cos(wo);
    let g_over_cos = g_wo * g1_over_cos(wi);
    let value = d * 0.25 * g_over_cos;
    let f = if defined && value > 0.0 {
        (Vec3::ONE * specular_reflectance) * value
    } else {
        Vec3::ZERO
    };
    // pdf_of_m for GGX.
    let pdf = 0.25 * g_wo * d;
    let pdf = if pdf > 0.0 { pdf.min(f32::MAX) } else { 0.0 };
    let pdf = if defined && cos_om > 0.0 { pdf } else { 0.0 };
    (f, pdf)
}

/// [`RoughConductor::sample`](super::RoughConductor::sample) of a GGX rough conductor with
/// `Fresnel::None`, roughness `alpha` and `specular_reflectance` for `wo`, given the disk point's
/// r = √u.x and the sine and cosine of 2π·u.y (`(2π·u.y).sin_cos()`, as the scalar code forms
/// them), bit for bit: m by Heitz's visible normals (2018), wi = reflect(wo, m), weight =
/// F·G1(wi, m), pdf = G1(wo, m)·D(m)/(4 cosθo). Returns `(sampled, wi, weight, pdf)`: `sampled`
/// is the scalar method's `Some`. Branch-free, as [`ggx_eval_pdf_lane`].
#[inline(always)]
pub fn ggx_sample_lane(
    alpha: f32,
    specular_reflectance: Vec3,
    wo: Vec3,
    r: f32,
    sin_phi: f32,
    cos_phi: f32,
) -> (bool, Vec3, Vec3, f32) {
    let alpha = clamp_alpha(alpha);
    let m = super::microfacet::sample_visible_at(alpha, wo, r, sin_phi, cos_phi);
    let wo_m = wo.dot(m);
    let wi = super::reflect(wo, m);
    let g1_over_cos = |v: Vec3| ggx_g1_over_cos_lane(alpha, v, m);
    // pdf_of_m for GGX.
    let d = ggx_d_lane(alpha, m);
    let pdf = 0.25 * g1_over_cos(wo) * d;
    let pdf = if pdf > 0.0 { pdf.min(f32::MAX) } else { 0.0 };
    let pdf = if wo_m > 0.0 { pdf } else { 0.0 };
    // G1(wi, m).
    let g1_wi = if wi.z > 0.0 {
        g1_over_cos(wi) * wi.z
    } else {
        0.0
    };
    let sampled = wo.z > 0.0 && wo_m > 0.0 && wi.z > 0.0 && pdf > 0.0 && g1_wi.is_finite();
    let weight = (Vec3::ONE * specular_reflectance) * g1_wi;
    (sampled, wi, weight, pdf)
}

/// [`RoughConductor::albedo`](super::RoughConductor::albedo) of a rough conductor with
/// `Fresnel::None` and `specular_reflectance` at `wo`, bit for bit, without a branch:
/// F·specular_reflectance clamped to [0, 1] above the surface, 0 below.
#[inline(always)]
pub fn no_fresnel_albedo_lane(specular_reflectance: Vec3, wo: Vec3) -> Vec3 {
    let a = (Vec3::ONE * specular_reflectance).clamp(Vec3::ZERO, Vec3::ONE);
    if wo.z > 0.0 { a } else { Vec3::ZERO }
}

/// G1(v, m)/cosθv for GGX (Walter et al. 2007, eq. 34, over cosθv), 0 when v is below the
/// surface or sees the back of m; the scalar code's operations, with selects for its branches.
#[inline(always)]
fn ggx_g1_over_cos_lane(alpha: f32, v: Vec3, m: Vec3) -> f32 {
    let sin2 = v.x * v.x + v.y * v.y;
    let g = 2.0 / (v.z + (v.z * v.z + alpha * alpha * sin2).sqrt());
    if !(v.z > 0.0) || !(v.dot(m) > 0.0) {
        0.0
    } else {
        g
    }
}

/// GGX D(m) = α²/(π (α² cos²θm + sin²θm)²) (Walter et al. 2007, eq. 33), 0 for m.z ≤ 0.
#[inline(always)]
fn ggx_d_lane(alpha: f32, m: Vec3) -> f32 {
    let a2 = alpha * alpha;
    let t = a2 * m.z * m.z + (m.x * m.x + m.y * m.y);
    if !(m.z > 0.0) {
        0.0
    } else {
        a2 * FRAC_1_PI / (t * t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::{Fresnel, MicrofacetDistribution, RoughConductor};

    /// Numbers uniform in [−1, 1) from Xoshiro256++ (test data only).
    fn numbers(seed: u64) -> impl FnMut() -> f32 {
        use rand_core::{Rng, SeedableRng};
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
        move || (rng.next_u64() >> 40) as f32 / (1u64 << 23) as f32 - 1.0
    }

    fn bits(f: Vec3, pdf: f32) -> [u32; 4] {
        [f.x.to_bits(), f.y.to_bits(), f.z.to_bits(), pdf.to_bits()]
    }

    #[test]
    fn the_lane_form_is_the_scalar_eval_and_pdf_bit_for_bit() {
        let mut r = numbers(0x0123_4567_89ab_cdef);
        let spec = Vec3::new(0.8, 0.5, 0.25);
        let mut unit = || Vec3::new(r(), r(), r()).normalize_or(Vec3::Z);
        let mut cases = vec![
            (Vec3::Z, Vec3::Z),
            (Vec3::Z, -Vec3::Z),
            (Vec3::X, -Vec3::X),
            (Vec3::new(0.6, 0.0, 0.8), Vec3::new(-0.6, 0.0, 0.8)),
            (
                Vec3::new(1.0, 0.0, 1e-7).normalize(),
                Vec3::new(-1.0, 0.0, 1e-7).normalize(),
            ),
        ];
        for _ in 0..20_000 {
            cases.push((unit(), unit()));
        }
        let mut nonzero = 0;
        for alpha in [0.0, 1e-6, 1e-4, 0.005, 0.02, 0.1, 0.5, 1.0, 3.0, f32::NAN] {
            let bsdf = RoughConductor {
                distribution: MicrofacetDistribution::Ggx,
                alpha,
                fresnel: Fresnel::None,
                specular_reflectance: spec,
            };
            for &(wo, wi) in &cases {
                let (f, pdf) = ggx_eval_pdf_lane(alpha, spec, wo, wi);
                let want = (bsdf.eval(wo, wi), bsdf.pdf(wo, wi));
                assert_eq!(bits(f, pdf), bits(want.0, want.1), "α {alpha} {wo} {wi}");
                nonzero += usize::from(pdf > 0.0);
            }
        }
        assert!(
            nonzero > 10_000,
            "too few cases above the surface: {nonzero}"
        );
    }

    #[test]
    fn the_lane_sample_is_the_scalar_sample_bit_for_bit() {
        let mut r = numbers(0x0fed_cba9_8765_4321);
        let spec = Vec3::new(0.8, 0.5, 0.25);
        let mut sampled = 0;
        for alpha in [0.0, 1e-4, 0.005, 0.02, 0.1, 0.5, 1.0, f32::NAN] {
            let bsdf = RoughConductor {
                distribution: MicrofacetDistribution::Ggx,
                alpha,
                fresnel: Fresnel::None,
                specular_reflectance: spec,
            };
            for k in 0..20_000 {
                let wo = match k {
                    0 => Vec3::Z,
                    1 => Vec3::new(1.0, 0.0, 1e-7).normalize(),
                    2 => -Vec3::Z,
                    _ => Vec3::new(r(), r(), r()).normalize_or(Vec3::Z),
                };
                let u = glam::Vec2::new(0.5 * (r() + 1.0), 0.5 * (r() + 1.0));
                let (sin, cos) = (core::f32::consts::TAU * u.y).sin_cos();
                let (ok, wi, weight, pdf) = ggx_sample_lane(alpha, spec, wo, u.x.sqrt(), sin, cos);
                let want = bsdf.sample(wo, u);
                assert_eq!(ok, want.is_some(), "α {alpha} {wo} {u}");
                if let Some(bs) = want {
                    let got =
                        [wi.x, wi.y, wi.z, weight.x, weight.y, weight.z, pdf].map(f32::to_bits);
                    let w = bs.weight;
                    let want = [bs.wi.x, bs.wi.y, bs.wi.z, w.x, w.y, w.z, bs.pdf].map(f32::to_bits);
                    assert_eq!(got, want, "α {alpha} {wo} {u}");
                    sampled += 1;
                }
            }
        }
        assert!(sampled > 50_000, "too few samples: {sampled}");
    }

    #[test]
    fn the_lane_albedo_is_the_scalar_albedo_bit_for_bit() {
        let mut r = numbers(0x1357_9bdf_2468_ace0);
        for _ in 0..2_000 {
            let spec = Vec3::new(2.0 * r(), 2.0 * r(), 2.0 * r());
            let wo = Vec3::new(r(), r(), r()).normalize_or(Vec3::Z);
            let bsdf = RoughConductor::new(MicrofacetDistribution::Ggx, 0.1, Fresnel::None, spec);
            let (a, b) = (no_fresnel_albedo_lane(spec, wo), bsdf.albedo(wo));
            assert_eq!(
                a.to_array().map(f32::to_bits),
                b.to_array().map(f32::to_bits)
            );
        }
    }

    #[test]
    fn the_comparison_can_fail() {
        // Negative control: the Beckmann conductor's values differ from the GGX lane form's.
        let (wo, wi) = (
            Vec3::new(0.6, 0.0, 0.8),
            Vec3::new(-0.5, 0.1, 0.86).normalize(),
        );
        let spec = Vec3::ONE;
        let beckmann =
            RoughConductor::new(MicrofacetDistribution::Beckmann, 0.3, Fresnel::None, spec);
        let (f, pdf) = ggx_eval_pdf_lane(0.3, spec, wo, wi);
        assert_ne!(
            bits(f, pdf),
            bits(beckmann.eval(wo, wi), beckmann.pdf(wo, wi))
        );
    }
}
