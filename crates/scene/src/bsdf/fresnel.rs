//! Fresnel reflectance of conductors and dielectrics.

use glam::Vec3;

/// The Fresnel term of a reflecting interface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fresnel {
    /// No Fresnel effect: F = 1 at every angle (Mitsuba's `roughconductor` with
    /// `material = "none"`).
    None,
    /// A conductor with complex index of refraction η + i·k per RGB channel, relative to the
    /// outside medium. Invariant: `eta` > 0 and `k` ≥ 0, finite (loaders validate).
    Conductor {
        /// Real part η of the complex IOR, per channel.
        eta: Vec3,
        /// Imaginary part k (the extinction coefficient), per channel.
        k: Vec3,
    },
}

impl Fresnel {
    /// Unpolarised reflectance per channel at the cosine `cos_theta_i` between the direction and
    /// the (micro)surface normal; the cosine is clamped to [0, 1]. Each channel lies in [0, 1].
    #[inline(always)]
    pub fn eval(&self, cos_theta_i: f32) -> Vec3 {
        match *self {
            Self::None => Vec3::ONE,
            Self::Conductor { eta, k } => {
                let c = cos_theta_i.clamp(0.0, 1.0);
                Vec3::new(
                    fresnel_conductor(c, eta.x, k.x),
                    fresnel_conductor(c, eta.y, k.y),
                    fresnel_conductor(c, eta.z, k.z),
                )
            }
        }
    }
}

/// Exact unpolarised Fresnel reflectance of a conductor with complex IOR η + i·k at the
/// incidence cosine `cos_theta_i` ∈ [0, 1]: (R_s + R_p)/2 with
/// a² + b² = √((η² − k² − sin²θ)² + 4η²k²), a = √((a² + b² + η² − k² − sin²θ)/2),
/// R_s = (a² + b² + cos²θ − 2a·cosθ)/(a² + b² + cos²θ + 2a·cosθ),
/// R_p = R_s·((a²+b²)·cos²θ + sin⁴θ − 2a·cosθ·sin²θ) / ((a²+b²)·cos²θ + sin⁴θ + 2a·cosθ·sin²θ).
///
/// This is Mitsuba 3's `fresnel_conductor` (include/mitsuba/render/fresnel.h), the real-valued
/// form of pbrt-v4's `FrComplex` (§9.5.1), after Born & Wolf / Ward's derivation. The
/// denominators are guarded and a² + b² is formed with `hypot`, so η = k = 0, cosθ = 0 or
/// η, k up to ~1e18 give a finite value (1 at grazing).
#[inline]
pub fn fresnel_conductor(cos_theta_i: f32, eta: f32, k: f32) -> f32 {
    let cos2 = cos_theta_i * cos_theta_i;
    let sin2 = (1.0 - cos2).max(0.0);
    let sin4 = sin2 * sin2;
    let temp1 = eta * eta - k * k - sin2;
    let a2pb2 = temp1.hypot(2.0 * k * eta);
    let a = (0.5 * (a2pb2 + temp1)).max(0.0).sqrt();
    let term1 = a2pb2 + cos2;
    let term2 = 2.0 * cos_theta_i * a;
    let r_s = (term1 - term2) / (term1 + term2).max(f32::MIN_POSITIVE);
    let term3 = a2pb2 * cos2 + sin4;
    let term4 = term2 * sin2;
    let r_p = r_s * (term3 - term4) / (term3 + term4).max(f32::MIN_POSITIVE);
    (0.5 * (r_s + r_p)).clamp(0.0, 1.0)
}

/// Exact unpolarised Fresnel reflectance of a smooth dielectric interface, and the cosine of the
/// refracted direction: `(F, cosθt)`.
///
/// `cos_theta_i` ∈ [0, 1] is the cosine between the incident direction and the normal on the
/// incident side (clamped into [0, 1], NaN as 0); `eta` = η_t/η_i > 0 is the index on the far side over
/// the index on the incident side. Snell's law gives sin²θt = sin²θi/η²; when that reaches 1 the
/// light is totally internally reflected: F = 1, cosθt = 0. Otherwise
/// r_∥ = (η cosθi − cosθt)/(η cosθi + cosθt), r_⊥ = (cosθi − η cosθt)/(cosθi + η cosθt) and
/// F = (r_∥² + r_⊥²)/2 (pbrt-v4 §9.3, `FrDielectric`; Mitsuba 3's `fresnel()` in
/// include/mitsuba/render/fresnel.h, whose special cases it keeps: η = 1 gives F = 0 with
/// cosθt = cosθi, and grazing incidence gives F = 1).
#[inline]
pub fn fresnel_dielectric(cos_theta_i: f32, eta: f32) -> (f32, f32) {
    let cos_i = if cos_theta_i > 0.0 {
        cos_theta_i.min(1.0)
    } else {
        0.0
    };
    if eta == 1.0 {
        return (0.0, cos_i);
    }
    let sin2_t = (1.0 - cos_i * cos_i).max(0.0) / (eta * eta);
    if !(sin2_t < 1.0) {
        return (1.0, 0.0);
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    let r_parl = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    let r_perp = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    (
        (0.5 * (r_parl * r_parl + r_perp * r_perp)).clamp(0.0, 1.0),
        cos_t,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// pbrt-v4's `FrComplex` in complex f64 arithmetic: an independent oracle for the real form.
    fn fr_complex(cos_theta_i: f64, eta: f64, k: f64) -> f64 {
        type C = (f64, f64);
        let mul = |a: C, b: C| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
        let div = |a: C, b: C| {
            let d = b.0 * b.0 + b.1 * b.1;
            ((a.0 * b.0 + a.1 * b.1) / d, (a.1 * b.0 - a.0 * b.1) / d)
        };
        let sqrt = |a: C| {
            let r = (a.0 * a.0 + a.1 * a.1).sqrt();
            let re = (0.5 * (r + a.0)).max(0.0).sqrt();
            let im = (0.5 * (r - a.0)).max(0.0).sqrt().copysign(a.1);
            (re, im)
        };
        let norm = |a: C| a.0 * a.0 + a.1 * a.1;
        let n: C = (eta, k);
        let sin2_i = 1.0 - cos_theta_i * cos_theta_i;
        let sin2_t = div((sin2_i, 0.0), mul(n, n));
        let cos_t = sqrt((1.0 - sin2_t.0, -sin2_t.1));
        let ci: C = (cos_theta_i, 0.0);
        let sub = |a: C, b: C| (a.0 - b.0, a.1 - b.1);
        let add = |a: C, b: C| (a.0 + b.0, a.1 + b.1);
        let r_parl = div(sub(mul(n, ci), cos_t), add(mul(n, ci), cos_t));
        let r_perp = div(sub(ci, mul(n, cos_t)), add(ci, mul(n, cos_t)));
        0.5 * (norm(r_parl) + norm(r_perp))
    }

    #[test]
    fn matches_the_complex_formula() {
        for (eta, k) in [
            (0.143, 3.983),
            (1.442, 1.603),
            (0.2, 0.0),
            (1.5, 0.0),
            (2.0, 4.0),
        ] {
            for i in 0..=100 {
                let c = i as f32 / 100.0;
                let got = fresnel_conductor(c, eta, k) as f64;
                let want = fr_complex(c as f64, eta as f64, k as f64);
                assert!(
                    (got - want).abs() < 2e-5,
                    "η={eta} k={k} cos={c}: {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn normal_incidence_and_grazing() {
        let (eta, k) = (0.143f32, 3.983f32);
        let want = ((eta - 1.0).powi(2) + k * k) / ((eta + 1.0).powi(2) + k * k);
        assert!((fresnel_conductor(1.0, eta, k) - want).abs() < 1e-6);
        assert!((fresnel_conductor(0.0, eta, k) - 1.0).abs() < 1e-6);
        assert_eq!(Fresnel::None.eval(0.3), Vec3::ONE);
    }

    #[test]
    fn degenerate_inputs_stay_finite() {
        for c in [0.0, 1e-30, 0.5, 1.0] {
            for (eta, k) in [(0.0, 0.0), (1.0, 0.0), (1e-20, 0.0), (1e10, 1e10)] {
                let f = fresnel_conductor(c, eta, k);
                assert!(
                    f.is_finite() && (0.0..=1.0).contains(&f),
                    "{c} {eta} {k}: {f}"
                );
            }
        }
    }
    /// The dielectric Fresnel term against an independent f64 evaluation from the angles
    /// themselves (Born & Wolf's sine/tangent form: r_⊥ = −sin(θi−θt)/sin(θi+θt),
    /// r_∥ = tan(θi−θt)/tan(θi+θt)), from both sides of a glass interface.
    #[test]
    fn dielectric_matches_the_angle_form() {
        for eta in [1.5f64, 1.0 / 1.5, 1.333, 2.419, 1.0 / 2.419, 1.01] {
            for i in 1..100 {
                let theta_i = (i as f64 / 100.0) * core::f64::consts::FRAC_PI_2;
                let sin_t = theta_i.sin() / eta;
                let (got, cos_t) = fresnel_dielectric(theta_i.cos() as f32, eta as f32);
                if sin_t >= 1.0 {
                    assert_eq!((got, cos_t), (1.0, 0.0), "η={eta} θi={theta_i}: TIR");
                    continue;
                }
                let theta_t = sin_t.asin();
                let r_perp = -(theta_i - theta_t).sin() / (theta_i + theta_t).sin();
                let r_parl = (theta_i - theta_t).tan() / (theta_i + theta_t).tan();
                let want = 0.5 * (r_perp * r_perp + r_parl * r_parl);
                let tol = if 1.0 - sin_t < 1e-3 { 1e-3 } else { 2e-5 };
                assert!(
                    (got as f64 - want).abs() < tol,
                    "η={eta} θi={theta_i}: {got} vs {want}"
                );
                assert!((cos_t as f64 - theta_t.cos()).abs() < 1e-4);
            }
        }
    }

    /// Normal incidence ((η − 1)/(η + 1))², the same value from either side; grazing and the
    /// index-matched interface; a dielectric is a conductor with k = 0.
    #[test]
    fn dielectric_special_cases() {
        let eta = 1.5f32;
        let r0 = ((eta - 1.0) / (eta + 1.0)).powi(2);
        assert!((fresnel_dielectric(1.0, eta).0 - r0).abs() < 1e-7);
        assert!((fresnel_dielectric(1.0, 1.0 / eta).0 - r0).abs() < 1e-7);
        assert_eq!(fresnel_dielectric(0.0, eta).0, 1.0);
        assert_eq!(fresnel_dielectric(0.0, 1.0 / eta), (1.0, 0.0));
        assert_eq!(fresnel_dielectric(0.3, 1.0), (0.0, 0.3));
        for i in 0..=20 {
            let c = i as f32 / 20.0;
            let (f, _) = fresnel_dielectric(c, eta);
            assert!((f - fresnel_conductor(c, eta, 0.0)).abs() < 1e-5, "cos {c}");
        }
    }

    /// The critical angle of glass seen from inside: just below it light refracts, just above
    /// it all of it reflects.
    #[test]
    fn dielectric_total_internal_reflection_starts_at_the_critical_angle() {
        let eta = 1.0f32 / 1.5;
        let cos_critical = (1.0f32 - eta * eta).sqrt();
        let (f, cos_t) = fresnel_dielectric(cos_critical + 1e-3, eta);
        assert!(f < 1.0 && cos_t > 0.0, "{f} {cos_t}");
        assert_eq!(fresnel_dielectric(cos_critical - 1e-3, eta), (1.0, 0.0));
    }

    #[test]
    fn dielectric_degenerate_inputs_stay_finite() {
        for c in [0.0, 1e-30, 0.5, 1.0, -0.5, 2.0, f32::NAN] {
            for eta in [1e-20, 1e-3, 0.5, 1.0, 1.5, 1e3, 1e20] {
                let (f, cos_t) = fresnel_dielectric(c, eta);
                assert!((0.0..=1.0).contains(&f), "{c} {eta}: {f}");
                assert!((0.0..=1.0).contains(&cos_t), "{c} {eta}: {cos_t}");
            }
        }
    }
}
