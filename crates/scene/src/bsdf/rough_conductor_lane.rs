//! The GGX rough conductor without a Fresnel term, f and pdf in one branch-free function, for
//! SIMD lane kernels (the wavefront integrator's light lanes).

use super::microfacet::{MAX_ALPHA, MIN_ALPHA};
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
    // clamp_alpha, as a select.
    let alpha = if alpha >= MIN_ALPHA {
        alpha.min(MAX_ALPHA)
    } else {
        MIN_ALPHA
    };
    let above = wo.z > 0.0 && wi.z > 0.0;
    // half_vector: m = h/|h|, wo·m = |h|/2.
    let h = wo + wi;
    let len = h.length();
    let m = h * len.recip();
    let cos_om = 0.5 * len;
    let defined = above && len > 0.0;
    // G1/cosθ for GGX, 0 when v is below the surface or sees the back of m.
    let g1_over_cos = |v: Vec3| {
        let sin2 = v.x * v.x + v.y * v.y;
        let g = 2.0 / (v.z + (v.z * v.z + alpha * alpha * sin2).sqrt());
        if !(v.z > 0.0) || !(v.dot(m) > 0.0) {
            0.0
        } else {
            g
        }
    };
    // GGX D(m), 0 for m.z ≤ 0.
    let a2 = alpha * alpha;
    let t = a2 * m.z * m.z + (m.x * m.x + m.y * m.y);
    let d = if !(m.z > 0.0) {
        0.0
    } else {
        a2 * FRAC_1_PI / (t * t)
    };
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::{Fresnel, MicrofacetDistribution, RoughConductor};

    /// xorshift64 numbers in [−1, 1) (test data only).
    fn numbers(mut x: u64) -> impl FnMut() -> f32 {
        move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 40) as f32 / (1u64 << 23) as f32 - 1.0
        }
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
