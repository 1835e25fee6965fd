//! A χ² domain over reflected directions wi, with cells laid out in half-vector space.

use glam::{DVec2, DVec3, Vec3};
use radiant_sampling::testing::{Domain, LobeDomain};

/// Directions wi, parameterised by their half vector m = (wo + wi)/|wo + wi| on a
/// [`LobeDomain`] about the normal with width α (the microfacet lobe's own scale).
///
/// wi = reflect(wo, m) maps the hemisphere {wo·m > 0} one-to-one onto the sphere minus −wo,
/// with dωi/dωm = 4 (wo·m) (Walter et al. 2007, eq. 14); the other half of the m-sphere gets
/// jacobian 0. A partition of m-space is a partition of wi-space, so a χ² test on these cells
/// is a test of the wi distribution; in m-space a lobe is round with scale α at every wo,
/// where about the mirror direction it is a sliver ~2α·cosθo wide at grazing angles.
/// Use a number of azimuth cells divisible by 4.
#[derive(Clone, Copy, Debug)]
pub(crate) struct HalfVectorDomain {
    wo: DVec3,
    lobe: LobeDomain,
}

impl HalfVectorDomain {
    /// Cells for the reflections of `wo` (wo.z > 0) off a microfacet lobe of roughness `alpha`.
    ///
    /// The cells' axis is the normal, or, for grazing wo (cosθo < α/4), the normal's projection
    /// onto the plane wo·m = 0 (at most α/4 from it). φ′ = 0 points along wo. Then the great
    /// circle wo·m = 0, where the sampled density of m steps to 0 (Beckmann's D(m)·cosθm does
    /// not vanish there) and near which grazing reflections cross the horizon, is the pair of
    /// meridians φ′ = ±90°: cell boundaries, so no cell holds a sliver the quadrature could miss.
    pub(crate) fn new(wo: Vec3, alpha: f32) -> Self {
        let wo64 = wo.as_dvec3();
        let axis = if wo.z < 0.25 * alpha {
            (DVec3::Z - wo64 * wo64.z).normalize()
        } else {
            DVec3::Z
        };
        Self {
            wo: wo64,
            lobe: LobeDomain::new(axis.as_vec3(), alpha as f64).with_azimuth_reference(wo),
        }
    }
}

impl Domain for HalfVectorDomain {
    type Point = Vec3;

    fn param_of(&self, wi: Vec3) -> Option<DVec2> {
        let wi = wi.as_dvec3();
        let len = wi.length();
        if !(len > 0.0) || (len - 1.0).abs() > 1e-3 {
            return None;
        }
        let h = self.wo + wi / len;
        let h_len = h.length();
        (h_len > 0.0).then(|| self.lobe.param_of_direction(h / h_len))
    }

    fn point_at(&self, s: DVec2) -> Vec3 {
        let m = self.lobe.direction_at(s);
        (2.0 * self.wo.dot(m) * m - self.wo).as_vec3()
    }

    fn jacobian(&self, s: DVec2) -> f64 {
        let m = self.lobe.direction_at(s);
        self.lobe.jacobian(s) * 4.0 * self.wo.dot(m).max(0.0)
    }
}

/// The whole sphere of wi for a rough dielectric seen from `wo` (wo.z > 0) with relative index
/// η: cells in microfacet-normal space for both lobes, side by side in the parameter square.
///
/// s.x < ½ is a [`HalfVectorDomain`] over the reflections wi.z > 0 (its s.x stretched by 2);
/// s.x ≥ ½ the refractions wi.z < 0 through m, wi = (wo·m/η − cosθt)·m − wo/η, which maps the
/// normals m with wo·m > 0 that do not totally reflect one-to-one onto its image, with
/// dωi/dωm = (wo·m + η wi·m)²/(η² |wi·m|) (the inverse of Walter et al. 2007, eq. 17); the
/// inverse is m ∝ ±(wo + η wi), oriented to m.z > 0. Parameters whose direction lands on the
/// other lobe's side, or that totally reflect, get jacobian 0, so the two halves partition the
/// sphere (up to the horizon, measure 0).
#[derive(Clone, Copy, Debug)]
pub(crate) struct GlassDomain {
    reflection: HalfVectorDomain,
    eta: f64,
}

impl GlassDomain {
    /// Cells for `wo` through an interface of relative index `eta` with roughness `alpha`.
    pub(crate) fn new(wo: Vec3, alpha: f32, eta: f32) -> Self {
        Self {
            reflection: HalfVectorDomain::new(wo, alpha),
            eta: eta as f64,
        }
    }

    /// The refraction of wo through m: `(wi, dωi/dωm)`, or `None` for wo·m ≤ 0 and total
    /// internal reflection.
    fn refract(&self, m: DVec3) -> Option<(DVec3, f64)> {
        let (wo, eta) = (self.reflection.wo, self.eta);
        let c = wo.dot(m);
        let sin2_t = (1.0 - c * c).max(0.0) / (eta * eta);
        if !(c > 0.0 && sin2_t < 1.0) {
            return None;
        }
        let cos_t = (1.0 - sin2_t).sqrt();
        let wi = (c / eta - cos_t) * m - wo / eta;
        let d = c - eta * cos_t;
        Some((wi, d * d / (eta * eta * cos_t)))
    }
}

impl Domain for GlassDomain {
    type Point = Vec3;

    fn param_of(&self, wi: Vec3) -> Option<DVec2> {
        if wi.z > 0.0 {
            let s = self.reflection.param_of(wi)?;
            return Some(DVec2::new(0.5 * s.x, s.y));
        }
        let w = wi.as_dvec3();
        let len = w.length();
        if !(wi.z < 0.0) || (len - 1.0).abs() > 1e-3 {
            return None;
        }
        let h = self.reflection.wo + self.eta * (w / len);
        let h_len = h.length();
        if !(h_len > 0.0) {
            return None;
        }
        let m = h / h_len;
        let m = if m.z < 0.0 { -m } else { m };
        let s = self.reflection.lobe.param_of_direction(m);
        Some(DVec2::new(0.5 + 0.5 * s.x, s.y))
    }

    fn point_at(&self, s: DVec2) -> Vec3 {
        if s.x < 0.5 {
            return self.reflection.point_at(DVec2::new(2.0 * s.x, s.y));
        }
        let m = self
            .reflection
            .lobe
            .direction_at(DVec2::new(2.0 * s.x - 1.0, s.y));
        match self.refract(m) {
            Some((wi, _)) => wi.as_vec3(),
            None => -Vec3::Z,
        }
    }

    fn jacobian(&self, s: DVec2) -> f64 {
        if s.x < 0.5 {
            let r = DVec2::new(2.0 * s.x, s.y);
            let above = self.reflection.point_at(r).z > 0.0;
            return if above {
                2.0 * self.reflection.jacobian(r)
            } else {
                0.0
            };
        }
        let r = DVec2::new(2.0 * s.x - 1.0, s.y);
        let m = self.reflection.lobe.direction_at(r);
        match self.refract(m) {
            Some((wi, d_wi_d_m)) if (wi.z as f32) < 0.0 => {
                2.0 * self.reflection.lobe.jacobian(r) * d_wi_d_m
            }
            _ => 0.0,
        }
    }
}
