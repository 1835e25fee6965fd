//! Sampling domains parameterised by the unit square, for binning and quadrature.

use core::f64::consts::{PI, TAU};
use glam::{DVec2, DVec3, Vec2, Vec3};

/// A sampling domain with a parameterisation s ∈ [0,1)² → point.
///
/// χ² cells are a regular grid in s; the parameterisation is chosen so that equal cells have
/// equal measure where that is natural (it need not be: expected counts come from quadrature of
/// `pdf · jacobian`).
pub trait Domain {
    /// A point of the domain, as the sampler under test returns it.
    type Point: Copy;
    /// The parameter of `p`, or `None` when `p` lies outside the domain.
    fn param_of(&self, p: Self::Point) -> Option<DVec2>;
    /// The point at parameter `s`.
    fn point_at(&self, s: DVec2) -> Self::Point;
    /// The domain's measure per unit parameter area at `s` (steradians or area units).
    fn jacobian(&self, s: DVec2) -> f64;
}

/// `w` in f64, renormalised, if it is a unit vector to within 1e-3 (else not a direction).
pub(crate) fn unit_direction(w: Vec3) -> Option<DVec3> {
    let w = w.as_dvec3();
    let len = w.length();
    if !(len > 0.0) || (len - 1.0).abs() > 1e-3 {
        return None;
    }
    Some(w / len)
}

/// The unit sphere of directions: s.x ↦ φ = 2π·s.x, s.y ↦ cosθ = 2·s.y − 1. Cells of equal
/// parameter area have equal solid angle (Archimedes); the jacobian is 4π sr.
#[derive(Clone, Copy, Debug, Default)]
pub struct SphereDomain;

impl Domain for SphereDomain {
    type Point = Vec3;

    fn param_of(&self, w: Vec3) -> Option<DVec2> {
        let w = unit_direction(w)?;
        let phi = w.y.atan2(w.x);
        let phi = if phi < 0.0 { phi + TAU } else { phi };
        Some(DVec2::new(phi / TAU, 0.5 * (w.z + 1.0)).clamp(DVec2::ZERO, DVec2::ONE))
    }

    fn point_at(&self, s: DVec2) -> Vec3 {
        let cos_theta = 2.0 * s.y - 1.0;
        let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
        let (sin_phi, cos_phi) = (TAU * s.x).sin_cos();
        Vec3::new(
            (sin_theta * cos_phi) as f32,
            (sin_theta * sin_phi) as f32,
            cos_theta as f32,
        )
    }

    fn jacobian(&self, _s: DVec2) -> f64 {
        4.0 * PI
    }
}

/// The unit disk: s.x ↦ φ = 2π·s.x, s.y ↦ r² (equal-area cells); the jacobian is π.
#[derive(Clone, Copy, Debug, Default)]
pub struct DiskDomain;

impl Domain for DiskDomain {
    type Point = Vec2;

    fn param_of(&self, p: Vec2) -> Option<DVec2> {
        let p = p.as_dvec2();
        let r2 = p.length_squared();
        if !(r2 <= 1.0 + 1e-6) {
            return None;
        }
        let phi = p.y.atan2(p.x);
        let phi = if phi < 0.0 { phi + TAU } else { phi };
        Some(DVec2::new(phi / TAU, r2).clamp(DVec2::ZERO, DVec2::ONE))
    }

    fn point_at(&self, s: DVec2) -> Vec2 {
        let r = s.y.max(0.0).sqrt();
        let (sin_phi, cos_phi) = (TAU * s.x).sin_cos();
        Vec2::new((r * cos_phi) as f32, (r * sin_phi) as f32)
    }

    fn jacobian(&self, _s: DVec2) -> f64 {
        PI
    }
}

/// A triangle of the given area, with points given as barycentrics (b0, b1, b2).
///
/// s ↦ b0 = 1 − √s.y, b1 = s.x·√s.y: an equal-area parameterisation unrelated to the low
/// distortion map of [`crate::warp::sample_uniform_triangle`], so binning does not simply undo the
/// warp. The jacobian is the triangle's area.
#[derive(Clone, Copy, Debug)]
pub struct TriangleDomain {
    /// Area of the triangle, in the units of the pdf under test.
    pub area: f64,
}

impl Domain for TriangleDomain {
    type Point = Vec3;

    fn param_of(&self, b: Vec3) -> Option<DVec2> {
        let b = b.as_dvec3();
        let tol = 1e-6;
        if b.min_element() < -tol || (b.element_sum() - 1.0).abs() > 1e-4 {
            return None;
        }
        let one_minus_b0 = (1.0 - b.x).clamp(0.0, 1.0);
        let sx = if one_minus_b0 > 0.0 {
            b.y / one_minus_b0
        } else {
            0.0
        };
        Some(DVec2::new(sx, one_minus_b0 * one_minus_b0).clamp(DVec2::ZERO, DVec2::ONE))
    }

    fn point_at(&self, s: DVec2) -> Vec3 {
        let root = s.y.max(0.0).sqrt();
        let (b0, b1) = (1.0 - root, s.x * root);
        Vec3::new(b0 as f32, b1 as f32, (1.0 - b0 - b1) as f32)
    }

    fn jacobian(&self, _s: DVec2) -> f64 {
        self.area
    }
}
