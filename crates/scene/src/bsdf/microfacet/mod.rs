//! Microfacet normal distributions: D, Smith G1, and normal sampling.
//!
//! Conventions (Walter et al. 2007, "Microfacet Models for Refraction through Rough Surfaces"):
//! m is a unit microfacet normal, v a unit direction, both in the local frame (n = +z); α is
//! the isotropic roughness, in [`MIN_ALPHA`], [`MAX_ALPHA`]. D(m) is a density of microfacet
//! area per unit projected area per steradian of m, normalised so that ∫ D(m) cosθm dωm = 1.

mod beckmann;
mod ggx;

pub use ggx::{sample_visible_at, visible_disk_angle};

#[cfg(test)]
mod tests;

use glam::{Vec2, Vec3};

/// The smallest roughness the models evaluate (Mitsuba 3 clamps α to 1e-4 as well). The
/// finiteness bounds documented here assume it: D ≤ 1/(πα²) ≈ 3.2e7, f ≤ ~1/(πα⁴) ≈ 3e15.
pub const MIN_ALPHA: f32 = 1e-4;
/// The largest roughness the models support (the MTL mapping α = √(2/(Ns + 2)) reaches it at
/// Ns = 0).
pub const MAX_ALPHA: f32 = 1.0;

/// An isotropic microfacet normal distribution, as in Mitsuba 3's `roughconductor`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MicrofacetDistribution {
    /// GGX / Trowbridge–Reitz (Walter et al. 2007, eq. 33); sampled by visible normals
    /// (Heitz 2018).
    Ggx,
    /// Beckmann (Walter et al. 2007, eq. 25); sampled by the distribution of normals D(m)·cosθm
    /// (Walter et al. 2007, eq. 28).
    Beckmann,
}

impl MicrofacetDistribution {
    /// D(m): the distribution of normals, per steradian of m; 0 for m.z ≤ 0.
    #[inline(always)]
    pub fn d(self, alpha: f32, m: Vec3) -> f32 {
        match self {
            Self::Ggx => ggx::d(alpha, m),
            Self::Beckmann => beckmann::d(alpha, m),
        }
    }

    /// Smith's masking function G1(v, m) ∈ [0, 1], 0 when v sees the back of m, i.e.
    /// (v·m)·(v·n) ≤ 0 (the χ⁺ factor of Walter et al. 2007, eqs. 27 and 34).
    #[inline(always)]
    pub fn g1(self, alpha: f32, v: Vec3, m: Vec3) -> f32 {
        let g = self.g1_over_cos(alpha, v, m) * v.z;
        if v.z > 0.0 { g } else { 0.0 }
    }

    /// G1(v, m)/cosθv, for v.z > 0: finite down to v.z → 0, where G1 and cosθv vanish together
    /// (GGX: → 2/(α sinθv)), so that f = F·D·(G1/cos)(wo)·(G1/cos)(wi)/4 never forms 0/0.
    /// Returns 0 when v.z ≤ 0 or v sees the back of m (a select on the value computed
    /// regardless, so that lane kernels inline it without a branch).
    #[inline(always)]
    pub(crate) fn g1_over_cos(self, alpha: f32, v: Vec3, m: Vec3) -> f32 {
        let g = match self {
            Self::Ggx => ggx::g1_over_cos(alpha, v),
            Self::Beckmann => beckmann::g1_over_cos(alpha, v),
        };
        if !(v.z > 0.0) || !(v.dot(m) > 0.0) {
            0.0
        } else {
            g
        }
    }

    /// A microfacet normal m drawn for the outgoing direction `wo` (wo.z > 0) from `u` ∈ [0,1)²:
    /// GGX by the visible normals D_wo(m) (Heitz 2018), Beckmann by D(m)·cosθm. The result is
    /// unit length with m.z ≥ 0; it may face away from wo (Beckmann), in which case the caller
    /// discards it.
    #[inline]
    pub fn sample_m(self, alpha: f32, wo: Vec3, u: Vec2) -> Vec3 {
        match self {
            Self::Ggx => ggx::sample_visible(alpha, wo, u),
            Self::Beckmann => beckmann::sample(alpha, u),
        }
    }

    /// The density of [`Self::sample_m`] per steradian of m:
    /// GGX D_wo(m) = G1(wo, m)·max(0, wo·m)·D(m)/cosθo (Heitz 2018, §2, the density of
    /// visible normals),
    /// Beckmann D(m)·cosθm (Walter et al. 2007, eq. 28's pdf).
    #[inline]
    pub fn pdf_m(self, alpha: f32, wo: Vec3, m: Vec3) -> f32 {
        match self {
            Self::Ggx => self.g1_over_cos(alpha, wo, m) * wo.dot(m).max(0.0) * self.d(alpha, m),
            Self::Beckmann => self.d(alpha, m) * m.z.max(0.0),
        }
    }
}
