//! A sphere domain whose cells concentrate about an axis, for narrow lobes (glossy BSDFs, small
//! cone lights).

use super::domain::Domain;
use core::f64::consts::{FRAC_PI_2, PI, TAU};
use glam::{DVec2, DVec3, Vec3};

/// The unit sphere in spherical coordinates (θ′, φ′) about `axis`, with the polar angle spaced
/// so that half of the cells in s.y lie within tan(θ′/2) ≤ `width` of the axis:
///
/// - s.x ↦ φ′ = 2π·s.x, measured in a frame (t1, t2, axis);
/// - s.y ↦ θ′ = 2·atan(width · tan(π·s.y/2)), a stereographic scaling: s.y = 0 is the axis,
///   s.y = 1 its antipode.
///
/// The jacobian (steradians per unit parameter area) is exact:
/// dω/ds = 2π · sinθ′ · dθ′/ds.y, with dθ′/ds.y = π·width·(1 + T²)/(1 + width²·T²),
/// T = tan(π·s.y/2). It stays finite on the whole square (→ 0 at s.y = 1).
///
/// A lobe of angular radius ~2·`width` about `axis` (a microfacet lobe of roughness α about
/// the mirror direction has width ≈ α) then spreads over about half of the s.y cells, where the
/// stock [`SphereDomain`](super::SphereDomain) would put it in one cell.
#[derive(Clone, Copy, Debug)]
pub struct LobeDomain {
    /// The lobe's axis (unit length).
    pub axis: DVec3,
    /// tan(θ′/2) at the middle of the s.y range; > 0.
    pub width: f64,
    t1: DVec3,
    t2: DVec3,
}

impl LobeDomain {
    /// The domain about `axis` (normalised here) with half-width `width` (clamped to ≥ 1e-12).
    pub fn new(axis: Vec3, width: f64) -> Self {
        let axis = axis.as_dvec3().normalize();
        let (t1, t2) = tangents(axis);
        Self {
            axis,
            width: width.max(1e-12),
            t1,
            t2,
        }
    }
}

/// Two unit tangents completing a right-handed basis about the unit `n` (Duff et al. 2017,
/// "Building an Orthonormal Basis, Revisited"), in f64.
fn tangents(n: DVec3) -> (DVec3, DVec3) {
    let sign = 1.0f64.copysign(n.z);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    let t1 = DVec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
    let t2 = DVec3::new(b, sign + n.y * n.y * a, -n.y);
    (t1, t2)
}

impl LobeDomain {
    /// The same domain with φ′ = 0 towards `reference` projected onto the plane normal to the
    /// axis (unchanged if `reference` is parallel to the axis). Aligning φ′ with a feature of
    /// the pdf (e.g. the plane of incidence) puts steps of the pdf along that plane onto cell
    /// boundaries, where the quadrature sees them.
    pub fn with_azimuth_reference(mut self, reference: Vec3) -> Self {
        let r = reference.as_dvec3();
        let t1 = r - self.axis * r.dot(self.axis);
        let len = t1.length();
        if len > 1e-9 * r.length() && len.is_finite() {
            self.t1 = t1 / len;
            self.t2 = self.axis.cross(self.t1);
        }
        self
    }

    /// The direction at parameter `s`, in f64 (the [`Domain::point_at`] before rounding).
    pub fn direction_at(&self, s: DVec2) -> DVec3 {
        let t = self.width * (FRAC_PI_2 * s.y).tan();
        let t2 = t * t;
        let (cos_theta, sin_theta) = ((1.0 - t2) / (1.0 + t2), 2.0 * t / (1.0 + t2));
        let (sin_phi, cos_phi) = (TAU * s.x).sin_cos();
        self.t1 * (sin_theta * cos_phi) + self.t2 * (sin_theta * sin_phi) + self.axis * cos_theta
    }

    /// The parameter of the unit direction `w`, in f64 (the [`Domain::param_of`] without the
    /// length check).
    pub fn param_of_direction(&self, w: DVec3) -> DVec2 {
        let (x, y, z) = (w.dot(self.t1), w.dot(self.t2), w.dot(self.axis));
        let sin_theta = (x * x + y * y).sqrt();
        // tan(θ′/2) = sinθ′ / (1 + cosθ′); atan2 keeps the antipode (1 + cosθ′ = 0) finite.
        let half = sin_theta.atan2(self.width * (1.0 + z));
        let phi = y.atan2(x);
        let phi = if phi < 0.0 { phi + TAU } else { phi };
        DVec2::new(phi / TAU, half / FRAC_PI_2).clamp(DVec2::ZERO, DVec2::ONE)
    }
}

impl Domain for LobeDomain {
    type Point = Vec3;

    fn param_of(&self, w: Vec3) -> Option<DVec2> {
        Some(self.param_of_direction(super::domain::unit_direction(w)?))
    }

    fn point_at(&self, s: DVec2) -> Vec3 {
        self.direction_at(s).as_vec3()
    }

    fn jacobian(&self, s: DVec2) -> f64 {
        let big_t = (FRAC_PI_2 * s.y).tan();
        let t = self.width * big_t;
        let sin_theta = 2.0 * t / (1.0 + t * t);
        let w2 = self.width * self.width;
        let dtheta = PI * self.width * (1.0 + big_t * big_t) / (1.0 + w2 * big_t * big_t);
        TAU * sin_theta * dtheta
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{ChiSquareTest, adaptive_simpson};
    use crate::warp::{sample_uniform_cone, uniform_cone_pdf};

    #[test]
    fn jacobian_integrates_to_the_sphere() {
        for width in [1e-3, 0.1, 1.0, 3.0] {
            let d = LobeDomain::new(Vec3::new(0.3, -0.2, 0.9), width);
            // J does not depend on s.x. For small widths, half the sphere lies in the last
            // ~width of s.y: integrate on intervals that halve towards s.y = 1.
            let mut j = |y: f64| d.jacobian(DVec2::new(0.37, y));
            let edges: Vec<f64> = (0..=60).map(|i| 1.0 - 0.5f64.powi(i)).collect();
            let area: f64 = edges
                .windows(2)
                .map(|e| adaptive_simpson(&mut j, e[0], e[1], 1e-12, 30))
                .sum();
            assert!((area - 4.0 * PI).abs() < 1e-8, "width {width}: {area}");
        }
    }

    #[test]
    fn azimuth_reference_sets_phi_zero() {
        let d = LobeDomain::new(Vec3::Z, 0.5).with_azimuth_reference(Vec3::new(0.0, 2.0, 1.0));
        let s = d.param_of(Vec3::new(0.0, 0.6, 0.8)).unwrap();
        assert!(s.x.abs() < 1e-9, "{s}");
        let s = d.param_of(Vec3::new(-0.6, 0.0, 0.8)).unwrap();
        assert!(
            (s.x - 0.25).abs() < 1e-7,
            "right-handed about the axis: {s}"
        );
    }

    #[test]
    fn param_of_inverts_point_at() {
        let d = LobeDomain::new(Vec3::new(-0.5, 0.1, -0.3), 0.01)
            .with_azimuth_reference(Vec3::new(0.2, 1.0, 0.0));
        for i in 1..40 {
            for j in 1..40 {
                let s = DVec2::new(i as f64 / 40.0, j as f64 / 40.0);
                let back = d.param_of(d.point_at(s)).unwrap();
                // f32 points: near the axis the inverse is accurate to the f32 rounding of w.
                assert!((back - s).length() < 1e-4, "{s} -> {back}");
            }
        }
    }

    #[test]
    fn a_narrow_cone_passes_and_a_scaled_one_fails() {
        // A cone of half-angle 0.02 about +z: 1 − cosθ_max = 2e-4, inside one cell of the stock
        // sphere grid (cells 0.0625 high in cosθ).
        let cos_max = (0.02f32).cos();
        let d = LobeDomain::new(Vec3::Z, 1e-2);
        let test = ChiSquareTest::new(d)
            .with_samples(200_000)
            .with_resolution([16, 32]);
        let good = test.run(
            |u| Some(sample_uniform_cone(u, cos_max)),
            |w| uniform_cone_pdf(w, cos_max) as f64,
        );
        assert!(good.passes(0.01, 2), "{good}");
        let bad = test.run(
            |u| Some(sample_uniform_cone(u, cos_max)),
            |w| uniform_cone_pdf(w, (0.019f32).cos()) as f64,
        );
        assert!(!bad.passes(0.01, 2), "{bad}");
    }
}
