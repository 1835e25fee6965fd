//! `[materials.NAME]` entries to material descriptions.

use super::scene_file::MaterialEntry;
use super::validate::check_reflectance;
use crate::bsdf::{
    Conductor, Diffuse, Fresnel, MicrofacetDistribution, Plastic, PlasticParams, RoughConductor,
    RoughDielectric, RoughPlastic, validate_plastic_eta,
};
use crate::material::MaterialDesc;
use glam::Vec3;

/// Smallest accepted roughness: smaller α is clamped to it (the BSDFs are tested down to it).
pub const MIN_ALPHA: f32 = 1e-4;

/// An error at a sub-key of the entry: (key relative to `materials.NAME`, reason).
pub type EntryError = (String, String);

fn err<T>(key: &str, message: impl Into<String>) -> Result<T, EntryError> {
    Err((key.to_owned(), message.into()))
}

/// The material `entry` describes. With a `type`, it stands alone; without one, it patches
/// `base` (the MTL material of the same name).
pub fn desc_from_entry(
    entry: &MaterialEntry,
    base: Option<MaterialDesc>,
) -> Result<MaterialDesc, EntryError> {
    let kind = match (&entry.kind, base) {
        (Some(kind), _) => kind.as_str(),
        (None, Some(base)) => base.kind().name(),
        (None, None) => {
            return err(
                "type",
                "missing: no MTL material has this name, so give a `type`",
            );
        }
    };
    let base = base.filter(|b| b.kind().name() == kind && entry.kind.is_none());
    match kind {
        "diffuse" => diffuse(entry, base),
        "rough_conductor" => rough_conductor(entry, base),
        "conductor" => conductor(entry, base),
        "dielectric" | "thin_dielectric" => dielectric(entry, kind),
        "plastic" => plastic(entry, base),
        "rough_plastic" => rough_plastic(entry, base),
        "rough_dielectric" => rough_dielectric(entry),
        other => err(
            "type",
            format!(
                "unknown material type `{other}`; expected one of diffuse, rough_conductor, \
                 conductor, dielectric, thin_dielectric, plastic, rough_plastic, \
                 rough_dielectric"
            ),
        ),
    }
}

fn reject(kind: &str, keys: &[(&str, bool)]) -> Result<(), EntryError> {
    match keys.iter().find(|(_, present)| *present) {
        Some((key, _)) => err(key, format!("does not apply to a `{kind}` material")),
        None => Ok(()),
    }
}

fn diffuse(e: &MaterialEntry, base: Option<MaterialDesc>) -> Result<MaterialDesc, EntryError> {
    reject(
        "diffuse",
        &[
            ("distribution", e.distribution.is_some()),
            ("alpha", e.alpha.is_some()),
            ("eta", e.eta.is_some()),
            ("k", e.k.is_some()),
            ("fresnel", e.fresnel.is_some()),
            ("specular_reflectance", e.specular_reflectance.is_some()),
            ("int_ior", e.int_ior.is_some()),
            ("ext_ior", e.ext_ior.is_some()),
            ("specular_transmittance", e.specular_transmittance.is_some()),
        ],
    )?;
    reject_plastic_keys("diffuse", e)?;
    let base_albedo = match base {
        Some(MaterialDesc::Diffuse(d)) => d.albedo,
        _ => Vec3::splat(0.5),
    };
    if e.albedo.is_some() && e.reflectance_texture.is_some() {
        return err(
            "reflectance_texture",
            "give either `albedo` or `reflectance_texture`, not both",
        );
    }
    // A `reflectance_texture` is filed by the loader when a shape first uses the material.
    let albedo = e.albedo.map(Vec3::from).unwrap_or(base_albedo);
    check_reflectance(albedo).or_else(|m| err("albedo", m))?;
    Ok(MaterialDesc::Diffuse(Diffuse { albedo }))
}

fn rough_conductor(
    e: &MaterialEntry,
    base: Option<MaterialDesc>,
) -> Result<MaterialDesc, EntryError> {
    reject(
        "rough_conductor",
        &[
            ("albedo", e.albedo.is_some()),
            ("reflectance_texture", e.reflectance_texture.is_some()),
            ("specular_transmittance", e.specular_transmittance.is_some()),
        ],
    )?;
    reject_plastic_keys("rough_conductor", e)?;
    let base = match base {
        Some(MaterialDesc::RoughConductor(r)) => Some(r),
        _ => None,
    };
    let distribution = distribution_of(e, base.map(|b| b.distribution))?;
    let alpha = alpha_of(e, base.map(|b| b.alpha), "rough_conductor")?;
    let (fresnel, specular_reflectance) =
        fresnel_and_reflectance(e, base.map(|b| (b.fresnel, b.specular_reflectance)))?;
    Ok(MaterialDesc::RoughConductor(RoughConductor {
        distribution,
        alpha: alpha.max(MIN_ALPHA),
        fresnel,
        specular_reflectance,
    }))
}

fn conductor(e: &MaterialEntry, base: Option<MaterialDesc>) -> Result<MaterialDesc, EntryError> {
    reject(
        "conductor",
        &[
            ("albedo", e.albedo.is_some()),
            ("reflectance_texture", e.reflectance_texture.is_some()),
            ("distribution", e.distribution.is_some()),
            ("alpha", e.alpha.is_some()),
            ("int_ior", e.int_ior.is_some()),
            ("ext_ior", e.ext_ior.is_some()),
            ("specular_transmittance", e.specular_transmittance.is_some()),
        ],
    )?;
    reject_plastic_keys("conductor", e)?;
    let base = match base {
        Some(MaterialDesc::Conductor(c)) => Some((c.fresnel, c.specular_reflectance)),
        _ => None,
    };
    let (fresnel, specular_reflectance) = fresnel_and_reflectance(e, base)?;
    Ok(MaterialDesc::Conductor(Conductor {
        fresnel,
        specular_reflectance,
    }))
}

/// BK7 glass, Mitsuba's default `int_ior`.
pub const DEFAULT_INT_IOR: f32 = 1.5046;
/// Air, Mitsuba's default `ext_ior`.
pub const DEFAULT_EXT_IOR: f32 = 1.000277;

/// A `dielectric` or `thin_dielectric` (`kind`): eta = int_ior/ext_ior, each finite and > 0.
/// No MTL material is a dielectric, so there is no base to patch.
fn dielectric(e: &MaterialEntry, kind: &str) -> Result<MaterialDesc, EntryError> {
    reject(
        kind,
        &[
            ("distribution", e.distribution.is_some()),
            ("alpha", e.alpha.is_some()),
        ],
    )?;
    let (eta, specular_reflectance, specular_transmittance) = glass_parameters(e, kind)?;
    Ok(MaterialDesc::glass(
        kind != "dielectric",
        eta,
        specular_reflectance,
        specular_transmittance,
    ))
}

/// A `rough_dielectric`: the parameters of a `dielectric` ([`glass_parameters`]), with
/// int_ior ≠ ext_ior (at η = 1 the transmission lobe would be a delta; Mitsuba refuses it
/// too), and the `distribution` (default `ggx`) and required `alpha` of a `rough_conductor`.
fn rough_dielectric(e: &MaterialEntry) -> Result<MaterialDesc, EntryError> {
    let kind = "rough_dielectric";
    let (eta, specular_reflectance, specular_transmittance) = glass_parameters(e, kind)?;
    if eta == 1.0 {
        return err(
            "int_ior",
            "int_ior and ext_ior must differ for a rough_dielectric (η = 1)",
        );
    }
    let distribution = distribution_of(e, None)?;
    let alpha = alpha_of(e, None, kind)?;
    Ok(MaterialDesc::RoughDielectric(RoughDielectric::new(
        distribution,
        alpha,
        eta,
        specular_reflectance,
        specular_transmittance,
    )))
}

/// The parameters every glass (`kind`) reads: eta = int_ior/ext_ior, each finite and > 0, and
/// the reflectance and transmittance scales in [0, 1] (default 1); refuses the keys of other
/// kinds and `one_sided = true`.
fn glass_parameters(e: &MaterialEntry, kind: &str) -> Result<(f32, Vec3, Vec3), EntryError> {
    reject(
        kind,
        &[
            ("albedo", e.albedo.is_some()),
            ("reflectance_texture", e.reflectance_texture.is_some()),
            ("eta", e.eta.is_some()),
            ("k", e.k.is_some()),
            ("fresnel", e.fresnel.is_some()),
            ("nonlinear", e.nonlinear.is_some()),
        ],
    )?;
    if e.one_sided == Some(true) {
        return err(
            "one_sided",
            format!("a `{kind}` passes light through both faces, so it cannot be one-sided"),
        );
    }
    let ior = |key: &str, value: Option<f32>, default: f32| match value.unwrap_or(default) {
        v if v.is_finite() && v > 0.0 => Ok(v),
        v => err(
            key,
            format!("an index of refraction must be finite and > 0, got {v}"),
        ),
    };
    let int_ior = ior("int_ior", e.int_ior, DEFAULT_INT_IOR)?;
    let ext_ior = ior("ext_ior", e.ext_ior, DEFAULT_EXT_IOR)?;
    let eta = int_ior / ext_ior;
    if !(eta.is_finite() && eta > 0.0) {
        return err(
            "int_ior",
            format!("int_ior / ext_ior = {int_ior} / {ext_ior} is not a finite ratio > 0"),
        );
    }
    let scale = |key: &str, value: Option<[f32; 3]>| {
        let v = value.map(Vec3::from).unwrap_or(Vec3::ONE);
        check_reflectance(v).map(|()| v).or_else(|m| err(key, m))
    };
    let specular_reflectance = scale("specular_reflectance", e.specular_reflectance)?;
    let specular_transmittance = scale("specular_transmittance", e.specular_transmittance)?;
    Ok((eta, specular_reflectance, specular_transmittance))
}

fn fresnel_and_reflectance(
    e: &MaterialEntry,
    base: Option<(Fresnel, Vec3)>,
) -> Result<(Fresnel, Vec3), EntryError> {
    let (base_fresnel, base_reflectance) = base.unwrap_or((Fresnel::None, Vec3::ONE));
    let fresnel = match (e.fresnel.as_deref(), e.eta, e.k) {
        (Some("none"), None, None) => Fresnel::None,
        (Some("none"), _, _) => return err("fresnel", "is `none`, so eta and k must not be given"),
        (Some("conductor") | None, Some(eta), Some(k)) => {
            let (eta, k) = (Vec3::from(eta), Vec3::from(k));
            if !(eta.is_finite() && eta.min_element() > 0.0) {
                return err(
                    "eta",
                    format!("must be finite and > 0 in every channel, got {eta}"),
                );
            }
            if !(k.is_finite() && k.min_element() >= 0.0) {
                return err(
                    "k",
                    format!("must be finite and ≥ 0 in every channel, got {k}"),
                );
            }
            Fresnel::Conductor { eta, k }
        }
        (Some("conductor"), _, _) => return err("fresnel", "`conductor` needs both eta and k"),
        (None, None, None) => base_fresnel,
        (None, _, _) => {
            return err(
                if e.eta.is_some() { "k" } else { "eta" },
                "eta and k come together",
            );
        }
        (Some(other), _, _) => {
            return err(
                "fresnel",
                format!("unknown Fresnel `{other}`; expected conductor or none"),
            );
        }
    };
    let specular_reflectance = e
        .specular_reflectance
        .map(Vec3::from)
        .unwrap_or(base_reflectance);
    check_reflectance(specular_reflectance).or_else(|m| err("specular_reflectance", m))?;
    Ok((fresnel, specular_reflectance))
}

/// `distribution`: `ggx` (the default) or `beckmann`; `base` when absent.
fn distribution_of(
    e: &MaterialEntry,
    base: Option<MicrofacetDistribution>,
) -> Result<MicrofacetDistribution, EntryError> {
    match e.distribution.as_deref() {
        None => Ok(base.unwrap_or(MicrofacetDistribution::Ggx)),
        Some("ggx") => Ok(MicrofacetDistribution::Ggx),
        Some("beckmann") => Ok(MicrofacetDistribution::Beckmann),
        Some(other) => err(
            "distribution",
            format!("unknown distribution `{other}`; expected ggx or beckmann"),
        ),
    }
}

/// `alpha` in (0, 1] (raised to 1e-4), or `base`'s; required for a `kind` without a base.
fn alpha_of(e: &MaterialEntry, base: Option<f32>, kind: &str) -> Result<f32, EntryError> {
    let alpha = match (e.alpha, base) {
        (Some(a), _) => a,
        (None, Some(b)) => b,
        (None, None) => {
            return err(
                "alpha",
                format!("missing: a {kind} needs its roughness alpha in (0, 1]"),
            );
        }
    };
    if !(alpha > 0.0 && alpha <= 1.0) {
        return err("alpha", format!("must lie in (0, 1], got {alpha}"));
    }
    Ok(alpha.max(MIN_ALPHA))
}

/// The keys only plastics take, refused on other kinds.
fn reject_plastic_keys(kind: &str, e: &MaterialEntry) -> Result<(), EntryError> {
    reject(
        kind,
        &[
            ("int_ior", e.int_ior.is_some()),
            ("ext_ior", e.ext_ior.is_some()),
            ("nonlinear", e.nonlinear.is_some()),
        ],
    )
}

fn plastic(e: &MaterialEntry, base: Option<MaterialDesc>) -> Result<MaterialDesc, EntryError> {
    reject(
        "plastic",
        &[
            ("distribution", e.distribution.is_some()),
            ("alpha", e.alpha.is_some()),
        ],
    )?;
    let base = match base {
        Some(MaterialDesc::Plastic(p)) => Some(*p.params()),
        _ => None,
    };
    Ok(MaterialDesc::Plastic(Plastic::new(plastic_params(
        e, base,
    )?)))
}

fn rough_plastic(
    e: &MaterialEntry,
    base: Option<MaterialDesc>,
) -> Result<MaterialDesc, EntryError> {
    let base = match base {
        Some(MaterialDesc::RoughPlastic(p)) => Some(p),
        _ => None,
    };
    let distribution = distribution_of(e, base.map(|b| b.distribution()))?;
    let alpha = alpha_of(e, base.map(|b| b.alpha()), "rough_plastic")?;
    let params = plastic_params(e, base.map(|b| *b.params()))?;
    Ok(MaterialDesc::RoughPlastic(RoughPlastic::new(
        params,
        distribution,
        alpha,
    )))
}

/// A plastic's `albedo` (its base's diffuse reflectance, default 0.5), `specular_reflectance`
/// (1), `int_ior` (1.49) and `ext_ior` (1.000277), whose ratio must lie in (1, 10], and
/// `nonlinear` (false); `base`'s where absent. A Fresnel term of its own is refused: the
/// coating's is the dielectric one of its IORs.
fn plastic_params(
    e: &MaterialEntry,
    base: Option<PlasticParams>,
) -> Result<PlasticParams, EntryError> {
    reject(
        "plastic",
        &[
            ("eta", e.eta.is_some()),
            ("k", e.k.is_some()),
            ("fresnel", e.fresnel.is_some()),
            ("reflectance_texture", e.reflectance_texture.is_some()),
            ("specular_transmittance", e.specular_transmittance.is_some()),
        ],
    )?;
    let defaults = base.unwrap_or(PlasticParams {
        diffuse_reflectance: Vec3::splat(0.5),
        specular_reflectance: Vec3::ONE,
        eta: 1.49 / 1.000277,
        nonlinear: false,
    });
    let diffuse_reflectance = e.albedo.map_or(defaults.diffuse_reflectance, Vec3::from);
    check_reflectance(diffuse_reflectance).or_else(|m| err("albedo", m))?;
    let specular_reflectance = e
        .specular_reflectance
        .map_or(defaults.specular_reflectance, Vec3::from);
    check_reflectance(specular_reflectance).or_else(|m| err("specular_reflectance", m))?;
    for (key, v) in [("int_ior", e.int_ior), ("ext_ior", e.ext_ior)] {
        if let Some(v) = v.filter(|v| !(v.is_finite() && *v > 0.0)) {
            return err(
                key,
                format!("must be a finite index of refraction > 0, got {v}"),
            );
        }
    }
    let eta = match (e.int_ior, e.ext_ior) {
        (None, None) => defaults.eta,
        (int, ext) => int.unwrap_or(1.49) / ext.unwrap_or(1.000277),
    };
    let key = if e.int_ior.is_some() {
        "int_ior"
    } else {
        "ext_ior"
    };
    let eta = validate_plastic_eta(eta).or_else(|m| err(key, m))?;
    Ok(PlasticParams {
        diffuse_reflectance,
        specular_reflectance,
        eta,
        nonlinear: e.nonlinear.unwrap_or(defaults.nonlinear),
    })
}
