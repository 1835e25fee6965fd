//! BSDF calls dispatched on the material kind: each kind's table is a plain column, and only the
//! kinds a scene has are ever reached.

use super::hit_material::HitMaterial;
use glam::{Vec2, Vec3};
use radiant_sampling::sampler::Sampler;
use radiant_scene::bsdf::BsdfSample;
use radiant_scene::bsdf::Diffuse;
use radiant_scene::{MaterialKind, MaterialTable};

/// f(wo, wi) of material `m` (per sr, local frame): the non-delta lobes only (a delta lobe has
/// no value at any pair of directions). Always inlined: left to LLVM, whether `sample_light`
/// called it out of line changed with unrelated code elsewhere in the crate, and the speed of
/// the loop integrator with it.
#[inline(always)]
pub fn eval(table: &MaterialTable, m: HitMaterial, wo: Vec3, wi: Vec3) -> Vec3 {
    let i = m.index as usize;
    match m.kind {
        MaterialKind::Diffuse => table.diffuse[i].eval(wo, wi),
        MaterialKind::RoughConductor => table.rough_conductor[i].eval(wo, wi),
        MaterialKind::Conductor => table.conductor[i].eval(wo, wi),
        MaterialKind::TexturedDiffuse => textured(m).eval(wo, wi),
        MaterialKind::Dielectric => table.dielectric[i].eval(wo, wi),
        MaterialKind::ThinDielectric => table.thin_dielectric[i].eval(wo, wi),
        MaterialKind::Plastic => table.plastic[i].eval(wo, wi),
        MaterialKind::RoughPlastic => table.rough_plastic[i].eval(wo, wi),
        MaterialKind::RoughDielectric => table.rough_dielectric[i].eval(wo, wi),
    }
}

/// The BSDF's own importance sample, from the uniforms `u` and, for the kinds that
/// [`uses_lobe_uniform`], `u_lobe` (ignored by the others).
#[inline]
pub fn sample(
    table: &MaterialTable,
    m: HitMaterial,
    wo: Vec3,
    u: Vec2,
    u_lobe: f32,
) -> Option<BsdfSample> {
    let i = m.index as usize;
    match m.kind {
        MaterialKind::Diffuse => table.diffuse[i].sample(wo, u),
        MaterialKind::RoughConductor => table.rough_conductor[i].sample(wo, u),
        MaterialKind::Conductor => table.conductor[i].sample(wo, u),
        MaterialKind::TexturedDiffuse => textured(m).sample(wo, u),
        MaterialKind::Dielectric => table.dielectric[i].sample(wo, u),
        MaterialKind::ThinDielectric => table.thin_dielectric[i].sample(wo, u),
        MaterialKind::Plastic => table.plastic[i].sample(wo, u),
        MaterialKind::RoughPlastic => table.rough_plastic[i].sample(wo, u),
        MaterialKind::RoughDielectric => table.rough_dielectric[i].sample(wo, u, u_lobe),
    }
}

/// The solid-angle density of [`sample`] at wi: of its non-delta samples, so for a material
/// that mixes lobes it includes the probability of choosing the non-delta lobe.
#[inline]
pub fn pdf(table: &MaterialTable, m: HitMaterial, wo: Vec3, wi: Vec3) -> f32 {
    let i = m.index as usize;
    match m.kind {
        MaterialKind::Diffuse => table.diffuse[i].pdf(wo, wi),
        MaterialKind::RoughConductor => table.rough_conductor[i].pdf(wo, wi),
        MaterialKind::Conductor => table.conductor[i].pdf(wo, wi),
        MaterialKind::TexturedDiffuse => textured(m).pdf(wo, wi),
        MaterialKind::Dielectric => table.dielectric[i].pdf(wo, wi),
        MaterialKind::ThinDielectric => table.thin_dielectric[i].pdf(wo, wi),
        MaterialKind::Plastic => table.plastic[i].pdf(wo, wi),
        MaterialKind::RoughPlastic => table.rough_plastic[i].pdf(wo, wi),
        MaterialKind::RoughDielectric => table.rough_dielectric[i].pdf(wo, wi),
    }
}

/// The albedo estimate for reflectance roulette.
#[inline]
pub fn albedo(table: &MaterialTable, m: HitMaterial, wo: Vec3) -> Vec3 {
    let i = m.index as usize;
    match m.kind {
        MaterialKind::Diffuse => table.diffuse[i].albedo(wo),
        MaterialKind::RoughConductor => table.rough_conductor[i].albedo(wo),
        MaterialKind::Conductor => table.conductor[i].albedo(wo),
        MaterialKind::TexturedDiffuse => textured(m).albedo(wo),
        MaterialKind::Dielectric => table.dielectric[i].albedo(wo),
        MaterialKind::ThinDielectric => table.thin_dielectric[i].albedo(wo),
        MaterialKind::Plastic => table.plastic[i].albedo(wo),
        MaterialKind::RoughPlastic => table.rough_plastic[i].albedo(wo),
        MaterialKind::RoughDielectric => table.rough_dielectric[i].albedo(wo),
    }
}

/// Whether the material is a pure Dirac delta (no direction but the sampled one carries value,
/// so light sampling and MIS do not apply to it).
#[inline]
pub fn is_delta(m: HitMaterial) -> bool {
    matches!(
        m.kind,
        MaterialKind::Conductor | MaterialKind::Dielectric | MaterialKind::ThinDielectric
    )
}

/// Whether the material transmits: its samples may leave below the surface (wi.z < 0), on the
/// far side of the geometric normal ([`MaterialKind::transmits`]).
#[inline]
pub fn transmits(m: HitMaterial) -> bool {
    m.kind.transmits()
}

/// The Lambertian BSDF of a textured-diffuse hit: its albedo is the texel the hit resolved.
#[inline]
fn textured(m: HitMaterial) -> Diffuse {
    Diffuse { albedo: m.texel() }
}

/// Whether the material has a delta lobe, alone ([`is_delta`]) or beside non-delta ones (the
/// smooth plastic). No direction strategy but the BSDF's own sampling finds a delta lobe, so the
/// continuation of such a material is always [`sample`]; next-event estimation still runs for
/// its non-delta lobes unless it [`is_delta`].
#[inline]
pub fn has_delta_lobe(m: HitMaterial) -> bool {
    is_delta(m) || m.kind == MaterialKind::Plastic
}

/// Whether [`sample`] of material `m` takes the third uniform `u_lobe`: the rough dielectric,
/// whose choice of lobe has the probability F(wo·m) of the microfacet normal drawn from `u`.
#[inline(always)]
pub fn uses_lobe_uniform(m: HitMaterial) -> bool {
    m.kind == MaterialKind::RoughDielectric
}

/// The `u_lobe` of [`sample`] at a vertex of material `m`: one more uniform from `sampler`
/// for the kinds that [`uses_lobe_uniform`], nothing drawn (and 0) for the others, so their
/// streams are those they always were.
#[inline(always)]
pub fn lobe_uniform(m: HitMaterial, sampler: &mut impl Sampler) -> f32 {
    if uses_lobe_uniform(m) {
        sampler.next_1d()
    } else {
        0.0
    }
}

/// Whether the continuation of material `m` is always its BSDF's own sample, whatever the
/// direction strategy, and never guided: kinds with a delta lobe ([`has_delta_lobe`]: no other
/// technique finds it) and kinds that transmit ([`transmits`]: the hemispherical strategies and
/// the guide's mixture cover only the reflected side).
#[inline(always)]
pub fn bsdf_sampled_only(m: HitMaterial) -> bool {
    has_delta_lobe(m) || transmits(m)
}
