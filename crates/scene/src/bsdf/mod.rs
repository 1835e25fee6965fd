//! BSDFs, in the local shading frame (normal = +z).
//!
//! Conventions shared by every BSDF here:
//! - wo and wi are unit vectors in the local frame, both pointing away from the surface;
//! - the caller flips the frame to the side of wo for two-sided materials, so wo.z > 0 is the
//!   outgoing side, and a reflection-only BSDF is 0 (value, pdf) or `None` (sample) whenever
//!   wo.z ≤ 0 or wi.z ≤ 0;
//! - `eval` is f in sr⁻¹, not multiplied by cosθi; `pdf` is per steradian of wi; colours are
//!   linear RGB in a `Vec3`;
//! - no method returns NaN or ±inf for unit inputs, α ∈ [1e-4, 1], and directions down to
//!   grazing.
//!
//! The materials: [`Diffuse`] (Lambert), [`RoughConductor`] (microfacet GGX or Beckmann with
//! Smith G1·G1, as Mitsuba 3's `roughconductor`) and [`Conductor`] (a smooth mirror, a delta).
//! [`Dielectric`] (glass: Fresnel reflection or Snell refraction, deltas) and [`ThinDielectric`]
//! (a pane: reflection or straight through) also transmit: their samples may have wi.z < 0, on
//! the far side; the dielectric's `eta` is relative to wo's side, so a material has one row per
//! side (see [`Dielectric`]). [`RoughDielectric`] (Mitsuba 3's `roughdielectric`) is its
//! microfacet counterpart: both lobes have densities, reflection above and transmission below
//! the surface, and its `sample` takes a third uniform for the choice of lobe.
//! [`Plastic`] and [`RoughPlastic`] are Mitsuba 3's `plastic` and `roughplastic` (a diffuse
//! base under a dielectric coating); [`Plastic`] mixes a delta lobe with a diffuse one: its
//! `eval`/`pdf` are the non-delta lobe only (the pdf including that lobe's selection
//! probability), and `sample` returns either lobe, flagged by `is_delta` per sample.

mod coating;
mod conductor;
mod dielectric;
mod diffuse;
mod fresnel;
mod local;
mod microfacet;
mod plastic;
mod rough_conductor;
mod rough_dielectric;
mod rough_plastic;
mod sample;
mod thin_dielectric;

#[cfg(test)]
mod tests;

pub use coating::{
    MAX_PLASTIC_ETA, MIN_PLASTIC_ETA, ROUGH_TABLE_RES, RoughCoatingTable, validate_plastic_eta,
};
pub use conductor::Conductor;
pub use dielectric::{Dielectric, refract};
pub use diffuse::Diffuse;
pub use fresnel::{Fresnel, fresnel_conductor, fresnel_dielectric};
pub use local::{half_vector, reflect};
pub use microfacet::{
    MAX_ALPHA, MIN_ALPHA, MicrofacetDistribution, sample_visible_at, visible_disk_angle,
};
pub use plastic::{Plastic, PlasticParams};
pub use rough_conductor::{RoughConductor, validate_alpha};
pub use rough_dielectric::RoughDielectric;
pub use rough_plastic::RoughPlastic;
pub use sample::BsdfSample;
pub use thin_dielectric::{ThinDielectric, thin_sheet_reflectance};
