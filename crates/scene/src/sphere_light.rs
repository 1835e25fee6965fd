//! Sampling a sphere light from a shading point: uniformly over the cone of directions the
//! sphere subtends when the point is outside it, by area when it is inside or on it (pbrt-v4
//! §6.2.4 "Sampling", `Sphere::Sample(ctx, u)` and `Sphere::PDF(ctx, wi)`).
//!
//! The cone is the warp of `radiant_sampling::warp::uniform_cone` (cosθ uniform in
//! [cosθmax, 1], φ uniform), written here in terms of the cone's width 1 − cosθmax, formed as
//! sin²θmax / (1 + cosθmax) (the same number without cancellation): that crate's form takes
//! cosθmax, which in f32 rounds to 1 for spheres below about 3·10⁻⁴ of their distance in radius
//! and loses the aperture long before (10⁻² of it at r/d = 3·10⁻³, veach-mis's smallest light
//! seen from across the room). The sampled direction's point on the sphere is found from the
//! angle α at the centre, not by tracing the direction (pbrt-v4's formula: no cancellation at
//! the silhouette).

use core::f32::consts::{PI, TAU};
use glam::{Vec2, Vec3};
use radiant_geometry::Sphere;
use radiant_sampling::frame::Frame;
use radiant_sampling::measure::area_to_solid_angle;
use radiant_sampling::warp::sample_uniform_sphere;

/// A point sampled on a sphere light as seen from a shading point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpherePointSample {
    /// The point (world).
    pub p: Vec3,
    /// The unit outward normal there.
    pub n: Vec3,
    /// Density of the direction towards `p` per steradian at the shading point (the cone's
    /// uniform density outside, the area density converted to solid angle inside); positive
    /// and finite, or the sample is not returned.
    pub pdf: f32,
}

/// Whether `from` is outside `sphere` by more than the rounding of points on it, so the cone
/// technique applies. A shading point on the sphere itself (its own emitter, or the inside of
/// a shell) lies within a few ulps of |centre| + r of the surface on either side; seen from
/// just outside, the cone would pick points on the near side, where the point itself is, not
/// the far side it sees. So points within 16 ulps of (|c|∞ + r) of the surface count as inside
/// (pbrt-v4 offsets the point towards the centre before the same test): area sampling is
/// unbiased from anywhere, only noisier than the cone outside.
#[inline]
fn outside(sphere: &Sphere, from: Vec3) -> bool {
    let margin = 16.0 * f32::EPSILON * (sphere.center.abs().max_element() + sphere.radius);
    let r = sphere.radius + margin;
    from.distance_squared(sphere.center) > r * r
}

/// sin²θmax of the cone `sphere` subtends from `from` (outside), and its width
/// 1 − cosθmax = sin²θmax / (1 + cosθmax).
#[inline]
fn cone(sphere: &Sphere, from: Vec3) -> (f32, f32) {
    let sin2_max = (sphere.radius * sphere.radius / from.distance_squared(sphere.center)).min(1.0);
    let cos_max = (1.0 - sin2_max).max(0.0).sqrt();
    (sin2_max, sin2_max / (1.0 + cos_max))
}

/// A point on `sphere` seen from `from`, from the uniform pair `u`: uniform over the visible
/// cone when `from` is outside, uniform by area when inside or on it. `None` when the density
/// is not positive and finite (a shading point on the sphere sampling its own tangent plane).
#[inline]
pub fn sample_sphere_light(sphere: &Sphere, from: Vec3, u: Vec2) -> Option<SpherePointSample> {
    let (c, r) = (sphere.center, sphere.radius);
    if !outside(sphere, from) {
        let n = sample_uniform_sphere(u);
        let p = c + r * n;
        let pdf = area_pdf_as_solid_angle(sphere, from, n);
        return (pdf > 0.0 && pdf.is_finite()).then_some(SpherePointSample { p, n, pdf });
    }
    let (sin2_max, width) = cone(sphere, from);
    // cosθ uniform in [cosθmax, 1] (pbrt-v4 §A.5.4), through 1 − cosθ = u.x · width.
    let one_minus_cos = u.x * width;
    let cos_theta = 1.0 - one_minus_cos;
    let sin2_theta = one_minus_cos * (2.0 - one_minus_cos);
    // The angle α at the centre between the axis (towards `from`) and the point (pbrt-v4,
    // `Sphere::Sample`): cosα = sin²θ / sinθmax + cosθ · √(1 − sin²θ / sin²θmax).
    let sin_max = sin2_max.sqrt();
    let cos_alpha =
        sin2_theta / sin_max + cos_theta * (1.0 - sin2_theta / sin2_max).max(0.0).sqrt();
    let sin_alpha = (1.0 - cos_alpha * cos_alpha).max(0.0).sqrt();
    let (sin_phi, cos_phi) = (TAU * u.y).sin_cos();
    // The point's direction from the centre, in a frame whose z points from the shading point to
    // the centre: −(sinα cosφ, sinα sinφ, cosα).
    let frame = Frame::from_normal((c - from).normalize());
    let n = frame.to_world(-Vec3::new(
        sin_alpha * cos_phi,
        sin_alpha * sin_phi,
        cos_alpha,
    ));
    let n = n.normalize();
    let pdf = 1.0 / (TAU * width);
    (pdf.is_finite() && pdf > 0.0).then_some(SpherePointSample {
        p: c + r * n,
        n,
        pdf,
    })
}

/// The density per steradian at `from` with which [`sample_sphere_light`] picks the point
/// c + r·n (unit outward normal `n`) of `sphere`: the cone's 1/(2π(1 − cosθmax)) from outside,
/// the area density 1/(4πr²) converted to solid angle from inside or on it. This is the light
/// pdf a direction-sampled hit on the sphere needs for its MIS weight.
#[inline]
pub fn sphere_light_pdf(sphere: &Sphere, from: Vec3, n: Vec3) -> f32 {
    if !outside(sphere, from) {
        return area_pdf_as_solid_angle(sphere, from, n);
    }
    let (_, width) = cone(sphere, from);
    1.0 / (TAU * width)
}

/// The uniform area density 1/(4πr²) of `sphere` at c + r·n (unit outward normal `n`) as a
/// density per steradian at `from`: 0 or +inf at the limits, never NaN
/// (`radiant_sampling::measure`). The segment is formed as (c − from) + r·n, not from the
/// rounded point: far from the origin a point on the sphere is rounded by ulps of |c| that can
/// be a large part of a short segment's length.
#[inline]
fn area_pdf_as_solid_angle(sphere: &Sphere, from: Vec3, n: Vec3) -> f32 {
    let d = (sphere.center - from) + sphere.radius * n;
    let dist_sq = d.length_squared();
    let cos_light = if dist_sq > 0.0 {
        n.dot(-d / dist_sq.sqrt())
    } else {
        0.0
    };
    let area = 4.0 * PI * sphere.radius * sphere.radius;
    area_to_solid_angle(1.0 / area, dist_sq, cos_light)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use radiant_sampling::testing::{ChiSquareTest, SphereDomain, sidak_cases};

    const CASES: u32 = 6;

    /// The directions from `from` of the points the sampler picks, and their density: what the
    /// χ² harness compares (over the unit sphere of directions at `from`).
    fn chi2(sphere: Sphere, from: Vec3, scale: f64) -> radiant_sampling::testing::ChiSquareOutcome {
        ChiSquareTest::new(SphereDomain).run(
            |u| sample_sphere_light(&sphere, from, u).map(|s| (s.p - from).normalize()),
            |w| {
                // The point the direction w meets first (the visible one), if any.
                let ray = radiant_geometry::Ray::new(from, w);
                match sphere.intersect(&ray, f32::INFINITY) {
                    Some(t) => {
                        let p = sphere.hit_point(from, w, t);
                        scale * sphere_light_pdf(&sphere, from, p.n) as f64
                    }
                    None => 0.0,
                }
            },
        )
    }

    proptest! {
        #![proptest_config(sidak_cases(CASES))]
        /// From outside, near (a wide cone) to far (a narrow one).
        #[test]
        fn the_cone_sampler_matches_its_pdf(distance in 1.05f32..20.0, radius in 0.2f32..2.0) {
            let sphere = Sphere { center: Vec3::new(0.3, -0.2, 0.5), radius };
            let from = sphere.center + distance * radius * Vec3::new(0.6, 0.0, 0.8);
            let outcome = chi2(sphere, from, 1.0);
            prop_assert!(outcome.passes(0.01, CASES as usize), "{}", outcome);
            prop_assert!((outcome.pdf_integral - 1.0).abs() < 2e-3, "{}", outcome);
        }
    }

    /// Negative controls: the same test rejects the pdf scaled by 1.05, and a sampler whose cone
    /// is 10% too narrow in 1 − cosθ (cosθmax wrong) against the right pdf.
    #[test]
    fn the_chi2_test_rejects_a_wrong_pdf() {
        let sphere = Sphere {
            center: Vec3::ZERO,
            radius: 1.0,
        };
        let from = Vec3::new(0.0, 0.0, 1.5);
        let scaled = chi2(sphere, from, 1.05);
        assert!(!scaled.passes(0.01, 1), "pdf × 1.05 passed: {scaled}");
        let narrow = ChiSquareTest::new(SphereDomain).run(
            |u| {
                sample_sphere_light(&sphere, from, Vec2::new(0.9 * u.x, u.y))
                    .map(|s| (s.p - from).normalize())
            },
            |w| {
                let ray = radiant_geometry::Ray::new(from, w);
                sphere.intersect(&ray, f32::INFINITY).map_or(0.0, |t| {
                    let p = sphere.hit_point(from, w, t);
                    sphere_light_pdf(&sphere, from, p.n) as f64
                })
            },
        );
        assert!(!narrow.passes(0.01, 1), "a narrowed cone passed: {narrow}");
        eprintln!("controls rejected: pdf × 1.05: {scaled}; cone 10% narrow: {narrow}");
    }

    #[test]
    fn from_inside_the_area_sampler_matches_its_pdf() {
        let sphere = Sphere {
            center: Vec3::ZERO,
            radius: 1.0,
        };
        let from = Vec3::new(0.2, 0.3, -0.4);
        let outcome = ChiSquareTest::new(SphereDomain).run(
            |u| sample_sphere_light(&sphere, from, u).map(|s| (s.p - from).normalize()),
            |w| {
                let ray = radiant_geometry::Ray::new(from, w);
                sphere.intersect(&ray, f32::INFINITY).map_or(0.0, |t| {
                    let p = sphere.hit_point(from, w, t);
                    sphere_light_pdf(&sphere, from, p.n) as f64
                })
            },
        );
        assert!(outcome.passes(0.01, 1), "{outcome}");
        assert!((outcome.pdf_integral - 1.0).abs() < 2e-3, "{outcome}");
    }

    #[test]
    fn points_are_on_the_visible_side_and_extremes_stay_finite() {
        let sphere = Sphere {
            center: Vec3::new(1e3, 0.0, 0.0),
            radius: 0.01,
        };
        let mut k = 0u32;
        let mut u = || {
            k += 1;
            Vec2::new(
                (k as f32 * 0.618_034).fract(),
                (k as f32 * 0.414_214).fract(),
            )
        };
        // Far (a cone of 1e-5 rad), near, grazing-close, touching and inside; huge and tiny.
        for (sphere, from) in [
            (sphere, Vec3::ZERO),
            (sphere, sphere.center + Vec3::new(0.0, 0.0, 0.011)),
            (
                sphere,
                sphere.center + Vec3::new(0.0, 0.01 * (1.0 + 1e-6), 0.0),
            ),
            (sphere, sphere.center + Vec3::new(0.0, 0.01, 0.0)),
            (sphere, sphere.center),
            (
                Sphere {
                    center: Vec3::ZERO,
                    radius: 1e6,
                },
                Vec3::new(0.0, 0.0, 2e6),
            ),
            (
                Sphere {
                    center: Vec3::ZERO,
                    radius: 1e-6,
                },
                Vec3::new(0.0, 0.0, 1.0),
            ),
        ] {
            for _ in 0..1000 {
                let Some(s) = sample_sphere_light(&sphere, from, u()) else {
                    continue;
                };
                assert!(s.p.is_finite() && s.n.is_finite() && s.pdf.is_finite() && s.pdf > 0.0);
                // On the sphere, up to f32 rounding of p (about 1e-7 of |centre|).
                let slack = 1e-3 * sphere.radius + 1e-6 * sphere.center.abs().max_element();
                assert!((s.p.distance(sphere.center) - sphere.radius).abs() < slack);
                let pdf = sphere_light_pdf(&sphere, from, s.n);
                assert_eq!(
                    pdf.to_bits(),
                    s.pdf.to_bits(),
                    "the MIS pdf is the sampler's"
                );
                if outside(&sphere, from) {
                    // The point faces the shading point (within rounding at the silhouette).
                    let to = (from - s.p).normalize();
                    assert!(s.n.dot(to) > -1e-3, "{sphere:?} {from} {s:?}");
                }
            }
        }
    }
}
