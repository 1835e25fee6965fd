//! Mapping MTL materials to Radiant's material kinds.
//!
//! - `illum 3` with `Ns` ≥ 10000 is a smooth mirror with reflectance `Ks` (default 1);
//! - `Ks` with `Ns`, where `Ks` dominates `Kd` (max component), is a GGX rough conductor with
//!   α = sqrt(2 / (Ns + 2)) (the Phong-exponent to Beckmann-width match of Walter et al. 2007,
//!   §5.2), Fresnel none and specular reflectance `Ks`;
//! - otherwise a diffuse surface with albedo `Kd` (0.5 grey when absent);
//! - `Ke`, when any component is positive, makes the material an emitter with radiance `Ke`.

use super::validate::{check_radiance, check_reflectance};
use crate::bsdf::{Conductor, Diffuse, Fresnel, MicrofacetDistribution, RoughConductor};
use crate::error::SceneError;
use crate::material::MaterialDesc;
use glam::Vec3;
use std::path::Path;

/// `Ns` at or above which `illum 3` means a perfect mirror.
pub const MIRROR_SHININESS: f32 = 10_000.0;

/// A material read from an MTL file: its BSDF and, if it emits, its radiance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MtlMaterial {
    /// The BSDF.
    pub desc: MaterialDesc,
    /// `Ke`, if positive.
    pub emission: Option<Vec3>,
}

/// Map one tobj material read from `file`.
pub fn map_mtl(file: &Path, m: &tobj::Material) -> Result<MtlMaterial, SceneError> {
    let key = |k: &str| format!("newmtl {} / {k}", m.name);
    let kd = m.diffuse.map(Vec3::from).unwrap_or(Vec3::splat(0.5));
    let ks = m.specular.map(Vec3::from).unwrap_or(Vec3::ZERO);
    check_reflectance(kd).map_err(|e| SceneError::key(file, key("Kd"), e))?;
    check_reflectance(ks).map_err(|e| SceneError::key(file, key("Ks"), e))?;
    let desc = match m.shininess {
        Some(ns) if !ns.is_finite() || ns < 0.0 => {
            return Err(SceneError::key(
                file,
                key("Ns"),
                format!("must be finite and ≥ 0, got {ns}"),
            ));
        }
        Some(ns) if m.illumination_model == Some(3) && ns >= MIRROR_SHININESS => {
            let reflectance = m.specular.map(Vec3::from).unwrap_or(Vec3::ONE);
            MaterialDesc::Conductor(Conductor {
                fresnel: Fresnel::None,
                specular_reflectance: reflectance,
            })
        }
        Some(ns) if ks.max_element() > 0.0 && ks.max_element() >= kd.max_element() => {
            MaterialDesc::RoughConductor(RoughConductor {
                distribution: MicrofacetDistribution::Ggx,
                alpha: (2.0 / (ns + 2.0)).sqrt().clamp(1e-4, 1.0),
                fresnel: Fresnel::None,
                specular_reflectance: ks,
            })
        }
        _ => MaterialDesc::Diffuse(Diffuse { albedo: kd }),
    };
    let emission = match m.emissive.map(Vec3::from) {
        Some(ke) => {
            check_radiance(ke).map_err(|e| SceneError::key(file, key("Ke"), e))?;
            (ke.max_element() > 0.0).then_some(ke)
        }
        None => None,
    };
    Ok(MtlMaterial { desc, emission })
}
