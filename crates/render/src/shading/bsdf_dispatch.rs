//! BSDF calls dispatched on the material kind: each kind's table is a plain column, and only the
//! kinds a scene has are ever reached.

use glam::{Vec2, Vec3};
use radiant_scene::bsdf::BsdfSample;
use radiant_scene::{MaterialKind, MaterialRef, MaterialTable};

/// f(wo, wi) of material `m` (per sr, local frame): the non-delta lobes only (a delta lobe has
/// no value at any pair of directions).
#[inline]
pub fn eval(table: &MaterialTable, m: MaterialRef, wo: Vec3, wi: Vec3) -> Vec3 {
    let i = m.index as usize;
    match m.kind {
        MaterialKind::Diffuse => table.diffuse[i].eval(wo, wi),
        MaterialKind::RoughConductor => table.rough_conductor[i].eval(wo, wi),
        MaterialKind::Conductor => table.conductor[i].eval(wo, wi),
        MaterialKind::Plastic => table.plastic[i].eval(wo, wi),
        MaterialKind::RoughPlastic => table.rough_plastic[i].eval(wo, wi),
    }
}

/// The BSDF's own importance sample.
#[inline]
pub fn sample(table: &MaterialTable, m: MaterialRef, wo: Vec3, u: Vec2) -> Option<BsdfSample> {
    let i = m.index as usize;
    match m.kind {
        MaterialKind::Diffuse => table.diffuse[i].sample(wo, u),
        MaterialKind::RoughConductor => table.rough_conductor[i].sample(wo, u),
        MaterialKind::Conductor => table.conductor[i].sample(wo, u),
        MaterialKind::Plastic => table.plastic[i].sample(wo, u),
        MaterialKind::RoughPlastic => table.rough_plastic[i].sample(wo, u),
    }
}

/// The solid-angle density of [`sample`] at wi: of its non-delta samples, so for a material
/// that mixes lobes it includes the probability of choosing the non-delta lobe.
#[inline]
pub fn pdf(table: &MaterialTable, m: MaterialRef, wo: Vec3, wi: Vec3) -> f32 {
    let i = m.index as usize;
    match m.kind {
        MaterialKind::Diffuse => table.diffuse[i].pdf(wo, wi),
        MaterialKind::RoughConductor => table.rough_conductor[i].pdf(wo, wi),
        MaterialKind::Conductor => table.conductor[i].pdf(wo, wi),
        MaterialKind::Plastic => table.plastic[i].pdf(wo, wi),
        MaterialKind::RoughPlastic => table.rough_plastic[i].pdf(wo, wi),
    }
}

/// The albedo estimate for reflectance roulette.
#[inline]
pub fn albedo(table: &MaterialTable, m: MaterialRef, wo: Vec3) -> Vec3 {
    let i = m.index as usize;
    match m.kind {
        MaterialKind::Diffuse => table.diffuse[i].albedo(wo),
        MaterialKind::RoughConductor => table.rough_conductor[i].albedo(wo),
        MaterialKind::Conductor => table.conductor[i].albedo(wo),
        MaterialKind::Plastic => table.plastic[i].albedo(wo),
        MaterialKind::RoughPlastic => table.rough_plastic[i].albedo(wo),
    }
}

/// Whether the material is a pure Dirac delta (no direction but the sampled one carries value,
/// so light sampling and MIS do not apply to it).
#[inline]
pub fn is_delta(m: MaterialRef) -> bool {
    m.kind == MaterialKind::Conductor
}

/// Whether the material has a delta lobe, alone ([`is_delta`]) or beside non-delta ones (the
/// smooth plastic). No direction strategy but the BSDF's own sampling finds a delta lobe, so the
/// continuation of such a material is always [`sample`]; next-event estimation still runs for
/// its non-delta lobes unless it [`is_delta`].
#[inline]
pub fn has_delta_lobe(m: MaterialRef) -> bool {
    is_delta(m) || m.kind == MaterialKind::Plastic
}
