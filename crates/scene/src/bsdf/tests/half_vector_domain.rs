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
