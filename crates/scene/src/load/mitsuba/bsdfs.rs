//! BSDF plugins mapped onto Radiant's materials: `twosided`, `diffuse`, `conductor`,
//! `roughconductor`, `dielectric`, `thindielectric`, `roughdielectric`, `plastic`,
//! `roughplastic` and `normalmap` (around a reflecting BSDF); every other BSDF is refused, or
//! replaced by grey diffuse when lenient.

use super::bitmap::{TextureSink, bitmap_of, texture_parameter};
use super::errors::{Diagnostics, nearest, supported};
use super::iors::{ior, ior_names};
use super::metals::{metal, metal_names};
use super::props::Plugin;
use super::refs::Objects;
use super::xml::Element;
use crate::bsdf::validate_alpha;
use crate::bsdf::{
    Conductor, Diffuse, Fresnel, MicrofacetDistribution, RoughConductor, RoughDielectric,
};
use crate::bsdf::{Plastic, PlasticParams, RoughPlastic, validate_plastic_eta};
use crate::error::SceneError;
use crate::load::validate::check_reflectance;
use crate::material::{MaterialDesc, Opacity};
use crate::texture::TexturedDiffuse;
use glam::Vec3;

/// A BSDF as Radiant files it: the material and whether its back is black.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// The material.
    pub desc: MaterialDesc,
    /// Black from the back face: true for every Mitsuba BSDF not wrapped in `twosided`.
    pub one_sided: bool,
    /// The tangent-space normal map (an index into the material table's textures) of a
    /// `normalmap` around this material, if any.
    pub normal_map: Option<u32>,
    /// The opacity of a `mask` around this material ([`Opacity::Opaque`] without one).
    pub opacity: Opacity,
}

/// What a shape without a BSDF gets, as in Mitsuba: one-sided diffuse of reflectance 0.5.
pub const DEFAULT_MATERIAL: Material = Material {
    desc: MaterialDesc::Diffuse(Diffuse {
        albedo: Vec3::splat(0.5),
    }),
    one_sided: true,
    normal_map: None,
    opacity: Opacity::Opaque,
};

/// What an emitting shape without a BSDF gets, as in Mitsuba: black diffuse (it only emits).
pub const DEFAULT_EMITTER_MATERIAL: Material = Material {
    desc: MaterialDesc::Diffuse(Diffuse { albedo: Vec3::ZERO }),
    one_sided: true,
    normal_map: None,
    opacity: Opacity::Opaque,
};

/// What a lenient load substitutes for an unsupported BSDF: two-sided grey diffuse (0.5).
const GREY: Material = Material {
    desc: MaterialDesc::Diffuse(Diffuse {
        albedo: Vec3::splat(0.5),
    }),
    one_sided: false,
    normal_map: None,
    opacity: Opacity::Opaque,
};

/// The material of the `<bsdf>` element `el` (already resolved from any `<ref>`).
pub fn material_of(
    el: &Element,
    objects: &Objects,
    textures: &mut TextureSink,
    notes: &mut Diagnostics,
) -> Result<Material, SceneError> {
    let plugin = Plugin::new(el)?;
    match plugin.kind {
        "twosided" => twosided(plugin, objects, textures, notes),
        "normalmap" => normalmap(plugin, objects, textures, notes),
        "mask" => mask(plugin, objects, textures, notes),
        "diffuse" => diffuse(plugin, objects, textures, notes),
        "conductor" => conductor(plugin, notes),
        "roughconductor" => rough_conductor(plugin, notes),
        "dielectric" | "thindielectric" => dielectric(plugin, notes),
        "roughdielectric" => rough_dielectric(plugin, notes),
        "plastic" => plastic(plugin, notes),
        "roughplastic" => rough_plastic(plugin, notes),
        kind => {
            notes.unsupported(
                el,
                &format!(
                    "bsdf `{kind}` is not supported yet (supported: {}; nearest: {})",
                    supported("bsdf"),
                    nearest("bsdf", kind)
                ),
                "grey diffuse (reflectance 0.5) instead",
            )?;
            Ok(GREY)
        }
    }
}

/// The nested `<bsdf>` children (or references to BSDFs) of the wrapper `plugin`.
fn nested_bsdfs<'a>(plugin: Plugin<'a>, objects: &Objects<'a>) -> Vec<&'a Element> {
    plugin
        .el
        .children
        .iter()
        .filter(|c| objects.class_of(c) == Some("bsdf") || c.tag == "bsdf")
        .collect()
}

/// Mitsuba's `normalmap`: the nested BSDF with its shading frame perturbed by a tangent-space
/// normal map (a `bitmap` in [0, 1]³, mapped to 2c − 1), with Mitsuba 3.9.1's defaults
/// `flip_invalid_normals` and `use_shadowing_function` (both true; false is refused). The
/// nested BSDF must reflect only: a transmitting one, or a second `normalmap`, is refused.
fn normalmap(
    plugin: Plugin,
    objects: &Objects,
    textures: &mut TextureSink,
    notes: &mut Diagnostics,
) -> Result<Material, SceneError> {
    plugin.check_names(&["flip_invalid_normals", "use_shadowing_function"], notes)?;
    for name in ["flip_invalid_normals", "use_shadowing_function"] {
        if plugin.boolean(name)? == Some(false) {
            let at = plugin.property(name).unwrap_or(plugin.el);
            return Err(plugin.error(
                at,
                format!("`{name}` false is not supported (Mitsuba's default, true, is)"),
            ));
        }
    }
    let nested = nested_bsdfs(plugin, objects);
    let [inner] = nested.as_slice() else {
        return Err(plugin.error(
            plugin.el,
            format!("needs exactly one nested <bsdf>, found {}", nested.len()),
        ));
    };
    let inner = objects.resolve(inner, "bsdf")?;
    let m = material_of(inner, objects, textures, notes)?;
    if m.normal_map.is_some() {
        return Err(plugin.error(inner, "a `normalmap` inside a `normalmap` is not supported"));
    }
    if m.desc.kind().transmits() {
        return Err(plugin.error(
            inner,
            format!(
                "a normal map on the transmitting `{}` is not supported (reflecting BSDFs are)",
                m.desc.kind().name()
            ),
        ));
    }
    let texture = texture_parameter(plugin, "normalmap")
        .ok_or_else(|| plugin.error(plugin.el, "needs a <texture name=\"normalmap\">"))?;
    let normal_map = bitmap_of(texture, objects, textures, notes)?;
    Ok(Material { normal_map, ..m })
}

/// Mitsuba's `mask`: the nested BSDF (exactly one, nested or referenced) with an `opacity`, a
/// `<float>` in [0, 1] or a `bitmap` texture (default 0.5, as Mitsuba 3.9.1's). A `mask` inside
/// a `mask` is refused (Mitsuba multiplies the two; one mask with the product is the same).
fn mask(
    plugin: Plugin,
    objects: &Objects,
    textures: &mut TextureSink,
    notes: &mut Diagnostics,
) -> Result<Material, SceneError> {
    plugin.check_names(&["opacity"], notes)?;
    let nested = nested_bsdfs(plugin, objects);
    let [inner] = nested.as_slice() else {
        return Err(plugin.error(
            plugin.el,
            format!("needs exactly one nested <bsdf>, found {}", nested.len()),
        ));
    };
    let inner = objects.resolve(inner, "bsdf")?;
    let m = material_of(inner, objects, textures, notes)?;
    if m.opacity != Opacity::Opaque {
        return Err(plugin.error(
            inner,
            "a `mask` inside a `mask` is not supported (nearest: one mask with the product of \
             the opacities)",
        ));
    }
    let opacity = match texture_parameter(plugin, "opacity") {
        Some(el) => match bitmap_of(el, objects, textures, notes)? {
            Some(texture) => Opacity::Texture(texture),
            None => Opacity::Constant(0.5),
        },
        None => {
            let v = plugin.float("opacity")?.unwrap_or(0.5);
            if !(0.0..=1.0).contains(&v) {
                let at = plugin.property("opacity").unwrap_or(plugin.el);
                return Err(plugin.error(at, format!("`opacity` is {v}; it must lie in [0, 1]")));
            }
            Opacity::Constant(v)
        }
    };
    Ok(Material { opacity, ..m })
}

fn twosided(
    plugin: Plugin,
    objects: &Objects,
    textures: &mut TextureSink,
    notes: &mut Diagnostics,
) -> Result<Material, SceneError> {
    plugin.check_names(&[], notes)?;
    let nested: Vec<&Element> = plugin
        .el
        .children
        .iter()
        .filter(|c| objects.class_of(c) == Some("bsdf") || c.tag == "bsdf")
        .collect();
    let inner = match nested.as_slice() {
        [one] => *one,
        [front, _back] => {
            notes.unsupported(
                plugin.el,
                "bsdf `twosided` with different front and back BSDFs is not supported \
                 (nearest: one nested BSDF for both sides)",
                "the front BSDF on both sides",
            )?;
            *front
        }
        _ => {
            return Err(plugin.error(
                plugin.el,
                format!("needs one nested <bsdf>, found {}", nested.len()),
            ));
        }
    };
    let inner = objects.resolve(inner, "bsdf")?;
    let m = material_of(inner, objects, textures, notes)?;
    let kind = m.desc.kind();
    if matches!(
        kind,
        crate::material::MaterialKind::Dielectric | crate::material::MaterialKind::RoughDielectric
    ) {
        let name = if kind == crate::material::MaterialKind::Dielectric {
            "dielectric"
        } else {
            "roughdielectric"
        };
        notes.approximated(
            plugin.el,
            format!(
                "bsdf `twosided` around `{name}`: Mitsuba shades both faces as the outside; \
                 Radiant refracts into the inside from the back face, as a bare `{name}` does"
            ),
        );
    }
    Ok(Material {
        desc: m.desc,
        one_sided: false,
        normal_map: m.normal_map,
        opacity: m.opacity,
    })
}

fn diffuse(
    plugin: Plugin,
    objects: &Objects,
    textures: &mut TextureSink,
    notes: &mut Diagnostics,
) -> Result<Material, SceneError> {
    plugin.check_names(&["reflectance"], notes)?;
    let albedo = match texture_parameter(plugin, "reflectance") {
        Some(el) => match bitmap_of(el, objects, textures, notes)? {
            Some(texture) => {
                return Ok(Material {
                    desc: MaterialDesc::TexturedDiffuse(TexturedDiffuse { texture }),
                    one_sided: true,
                    normal_map: None,
                    opacity: Opacity::Opaque,
                });
            }
            None => Vec3::splat(0.5),
        },
        None => reflectance(plugin, "reflectance", Vec3::splat(0.5))?,
    };
    Ok(Material {
        desc: MaterialDesc::Diffuse(Diffuse { albedo }),
        one_sided: true,
        normal_map: None,
        opacity: Opacity::Opaque,
    })
}

/// A colour parameter in [0, 1] per channel, `default` when absent.
fn reflectance(plugin: Plugin, name: &str, default: Vec3) -> Result<Vec3, SceneError> {
    let v = plugin.color(name)?.unwrap_or(default);
    check_reflectance(v).map_err(|m| {
        let el = plugin.property(name).unwrap_or(plugin.el);
        plugin.error(el, format!("`{name}`: {m}"))
    })?;
    Ok(v)
}

/// The conductor parameters shared by `conductor` and `roughconductor`.
const CONDUCTOR_PARAMETERS: [&str; 4] = ["material", "eta", "k", "specular_reflectance"];

fn conductor(plugin: Plugin, notes: &mut Diagnostics) -> Result<Material, SceneError> {
    plugin.check_names(&CONDUCTOR_PARAMETERS, notes)?;
    let (fresnel, specular_reflectance) = fresnel_of(plugin, notes)?;
    Ok(Material {
        desc: MaterialDesc::Conductor(Conductor {
            fresnel,
            specular_reflectance,
        }),
        one_sided: true,
        normal_map: None,
        opacity: Opacity::Opaque,
    })
}

fn rough_conductor(plugin: Plugin, notes: &mut Diagnostics) -> Result<Material, SceneError> {
    let (distribution, alpha) = microfacet_of(plugin, &CONDUCTOR_PARAMETERS, notes)?;
    let (fresnel, specular_reflectance) = fresnel_of(plugin, notes)?;
    Ok(Material {
        desc: MaterialDesc::RoughConductor(RoughConductor {
            distribution,
            alpha,
            fresnel,
            specular_reflectance,
        }),
        one_sided: true,
        normal_map: None,
        opacity: Opacity::Opaque,
    })
}

/// The parameters every Mitsuba glass reads besides its own.
const GLASS_PARAMETERS: [&str; 4] = [
    "int_ior",
    "ext_ior",
    "specular_reflectance",
    "specular_transmittance",
];

/// `dielectric` or `thindielectric`: eta = int_ior/ext_ior (each a number or one of Mitsuba's
/// named media; defaults `bk7` and `air`), `specular_reflectance` and
/// `specular_transmittance` (default 1). Two-sided: light passes through both faces.
fn dielectric(plugin: Plugin, notes: &mut Diagnostics) -> Result<Material, SceneError> {
    plugin.check_names(&GLASS_PARAMETERS, notes)?;
    let (eta, specular_reflectance, specular_transmittance) = glass_of(plugin, notes)?;
    let desc = MaterialDesc::glass(
        plugin.kind != "dielectric",
        eta,
        specular_reflectance,
        specular_transmittance,
    );
    Ok(Material {
        desc,
        one_sided: false,
        normal_map: None,
        opacity: Opacity::Opaque,
    })
}

/// `roughdielectric`: the parameters of `dielectric` ([`glass_of`]; int_ior ≠ ext_ior, as
/// Mitsuba requires) and the microfacet lobe of `roughconductor` (`distribution` default
/// `beckmann`, `alpha` default 0.1, `sample_visible` without effect). Two-sided.
fn rough_dielectric(plugin: Plugin, notes: &mut Diagnostics) -> Result<Material, SceneError> {
    let (distribution, alpha) = microfacet_of(plugin, &GLASS_PARAMETERS, notes)?;
    let (eta, specular_reflectance, specular_transmittance) = glass_of(plugin, notes)?;
    if eta == 1.0 {
        let el = plugin
            .property("int_ior")
            .or(plugin.property("ext_ior"))
            .unwrap_or(plugin.el);
        return Err(plugin.error(
            el,
            "int_ior and ext_ior must differ (η = 1 has no rough transmission; Mitsuba \
             refuses it too)",
        ));
    }
    Ok(Material {
        desc: MaterialDesc::RoughDielectric(RoughDielectric::new(
            distribution,
            alpha,
            eta,
            specular_reflectance,
            specular_transmittance,
        )),
        one_sided: false,
        normal_map: None,
        opacity: Opacity::Opaque,
    })
}

/// The relative index η = int_ior/ext_ior and the reflectance and transmittance scales of a
/// glass plugin.
fn glass_of(plugin: Plugin, notes: &mut Diagnostics) -> Result<(f32, Vec3, Vec3), SceneError> {
    const SCALES: [&str; 2] = ["specular_reflectance", "specular_transmittance"];
    let eta = index_of(plugin, "int_ior", "bk7")? / index_of(plugin, "ext_ior", "air")?;
    if !(eta.is_finite() && eta > 0.0) {
        return Err(plugin.error(
            plugin.el,
            format!("int_ior / ext_ior = {eta} is not a finite ratio > 0"),
        ));
    }
    let [specular_reflectance, specular_transmittance] = SCALES.map(|name| {
        if plugin.texture(name, notes, "1 instead")? {
            Ok(Vec3::ONE)
        } else {
            reflectance(plugin, name, Vec3::ONE)
        }
    });
    Ok((eta, specular_reflectance?, specular_transmittance?))
}

/// An index of refraction: a `<float>`, or a `<string>` naming one of Mitsuba's media
/// ([`super::iors::IORS`]); `default` names the medium when absent. Finite and > 0.
fn index_of(plugin: Plugin, name: &str, default: &str) -> Result<f32, SceneError> {
    let el = plugin.property(name);
    let value = match el {
        Some(e) if e.tag == "string" => {
            let medium = plugin.string(name)?.unwrap_or(default);
            ior(medium).ok_or_else(|| {
                plugin.error(
                    e,
                    format!(
                        "`{name}`: no medium is called `{medium}` (known: {}; or give a <float>)",
                        ior_names()
                    ),
                )
            })?
        }
        Some(_) => plugin.float(name)?.unwrap_or(0.0),
        None => ior(default).unwrap_or(1.0),
    };
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(plugin.error(
            el.unwrap_or(plugin.el),
            format!("`{name}` must be finite and > 0, got {value}"),
        ))
    }
}

/// `alpha` (default 0.1), or `alpha_u` = `alpha_v` (anisotropy is not supported).
fn roughness(plugin: Plugin, notes: &mut Diagnostics) -> Result<f32, SceneError> {
    for name in ["alpha", "alpha_u", "alpha_v"] {
        plugin.texture(name, notes, "alpha 0.1 instead")?;
    }
    let alpha = match (
        plugin.float("alpha")?,
        plugin.float("alpha_u")?,
        plugin.float("alpha_v")?,
    ) {
        (Some(a), None, None) => a,
        (None, None, None) => 0.1,
        (None, Some(u), Some(v)) if u == v => u,
        (None, Some(u), Some(v)) => {
            notes.unsupported(
                plugin.el,
                &format!(
                    "{}: anisotropic roughness (alpha_u {u} ≠ alpha_v {v}) is not supported \
                     (nearest: one `alpha`)",
                    plugin.label()
                ),
                "alpha = sqrt(alpha_u · alpha_v)",
            )?;
            (u * v).sqrt()
        }
        _ => {
            return Err(plugin.error(
                plugin.el,
                "give either `alpha`, or both `alpha_u` and `alpha_v`",
            ));
        }
    };
    validate_alpha(alpha).map_err(|m| {
        let el = plugin.property("alpha").unwrap_or(plugin.el);
        plugin.error(el, m)
    })
}

/// The Fresnel term and `specular_reflectance` of a conductor: `eta` and `k` together, or
/// `material`: `none` (the default: F = 1) or one of Mitsuba's named conductors.
fn fresnel_of(plugin: Plugin, notes: &mut Diagnostics) -> Result<(Fresnel, Vec3), SceneError> {
    for name in ["eta", "k", "specular_reflectance"] {
        if plugin.texture(name, notes, "no Fresnel term (material `none`) instead")? {
            return Ok((Fresnel::None, Vec3::ONE));
        }
    }
    let material = plugin.string("material")?;
    let fresnel = match (plugin.color("eta")?, plugin.color("k")?) {
        (Some(eta), Some(k)) => {
            if material.is_some() {
                return Err(plugin.error(
                    plugin.property("material").unwrap_or(plugin.el),
                    "give either `material` or `eta` and `k`, not both",
                ));
            }
            if eta.min_element() <= 0.0 {
                return Err(plugin.error(
                    plugin.property("eta").unwrap_or(plugin.el),
                    format!("`eta` must be > 0 in every channel, got {eta}"),
                ));
            }
            if k.min_element() < 0.0 {
                return Err(plugin.error(
                    plugin.property("k").unwrap_or(plugin.el),
                    format!("`k` must be ≥ 0 in every channel, got {k}"),
                ));
            }
            Fresnel::Conductor { eta, k }
        }
        (None, None) => match material.unwrap_or("none") {
            "none" => Fresnel::None,
            name => match metal(name) {
                Some((eta, k)) => Fresnel::Conductor {
                    eta: Vec3::from(eta),
                    k: Vec3::from(k),
                },
                None => {
                    let el = plugin.property("material").unwrap_or(plugin.el);
                    notes.unsupported(
                        el,
                        &format!(
                            "{}: no conductor is called `{name}` (known: none, {}; or give \
                             eta and k as <rgb>)",
                            plugin.label(),
                            metal_names()
                        ),
                        "material `none` (a perfect reflector) instead",
                    )?;
                    Fresnel::None
                }
            },
        },
        _ => {
            return Err(plugin.error(plugin.el, "`eta` and `k` must be given together"));
        }
    };
    let specular_reflectance = reflectance(plugin, "specular_reflectance", Vec3::ONE)?;
    Ok((fresnel, specular_reflectance))
}

/// `distribution`: `beckmann` (Mitsuba's default) or `ggx`.
fn distribution_of(plugin: Plugin) -> Result<MicrofacetDistribution, SceneError> {
    Ok(match plugin.string("distribution")?.unwrap_or("beckmann") {
        "beckmann" => MicrofacetDistribution::Beckmann,
        "ggx" => MicrofacetDistribution::Ggx,
        other => {
            let el = plugin.property("distribution").unwrap_or(plugin.el);
            return Err(plugin.error(
                el,
                format!("`distribution` is `{other}`; expected beckmann or ggx"),
            ));
        }
    })
}

/// The parameters `plastic` and `roughplastic` share.
const PLASTIC_PARAMETERS: [&str; 5] = [
    "diffuse_reflectance",
    "specular_reflectance",
    "int_ior",
    "ext_ior",
    "nonlinear",
];

fn plastic(plugin: Plugin, notes: &mut Diagnostics) -> Result<Material, SceneError> {
    plugin.check_names(&PLASTIC_PARAMETERS, notes)?;
    let params = plastic_params(plugin, notes)?;
    Ok(Material {
        desc: MaterialDesc::Plastic(Plastic::new(params)),
        one_sided: true,
        normal_map: None,
        opacity: Opacity::Opaque,
    })
}

fn rough_plastic(plugin: Plugin, notes: &mut Diagnostics) -> Result<Material, SceneError> {
    let (distribution, alpha) = microfacet_of(plugin, &PLASTIC_PARAMETERS, notes)?;
    let params = plastic_params(plugin, notes)?;
    Ok(Material {
        desc: MaterialDesc::RoughPlastic(RoughPlastic::new(params, distribution, alpha)),
        one_sided: true,
        normal_map: None,
        opacity: Opacity::Opaque,
    })
}

/// The reflectances (diffuse 0.5, specular 1 by default), the relative IOR int_ior/ext_ior
/// (polypropylene 1.49 in air 1.000277 by default) and `nonlinear` of a plastic.
fn plastic_params(plugin: Plugin, notes: &mut Diagnostics) -> Result<PlasticParams, SceneError> {
    let mut colour = |name: &str, default: Vec3| -> Result<Vec3, SceneError> {
        if plugin.texture(name, notes, &format!("{name} {} instead", default.x))? {
            Ok(default)
        } else {
            reflectance(plugin, name, default)
        }
    };
    let diffuse_reflectance = colour("diffuse_reflectance", Vec3::splat(0.5))?;
    let specular_reflectance = colour("specular_reflectance", Vec3::ONE)?;
    let int_ior = ior_of(plugin, "int_ior", 1.49)?;
    let ext_ior = ior_of(plugin, "ext_ior", 1.000277)?;
    let eta = validate_plastic_eta(int_ior / ext_ior).map_err(|m| {
        let el = plugin
            .property("int_ior")
            .or(plugin.property("ext_ior"))
            .unwrap_or(plugin.el);
        plugin.error(el, format!("int_ior {int_ior} / ext_ior {ext_ior}: {m}"))
    })?;
    Ok(PlasticParams {
        diffuse_reflectance,
        specular_reflectance,
        eta,
        nonlinear: plugin.boolean("nonlinear")?.unwrap_or(false),
    })
}

/// An index of refraction: a `<float>`, or a `<string>` naming one of Mitsuba's dielectrics;
/// `default` when absent. Must be finite and > 0.
fn ior_of(plugin: Plugin, name: &str, default: f32) -> Result<f32, SceneError> {
    let Some(el) = plugin.property(name) else {
        return Ok(default);
    };
    let value = if el.tag == "string" {
        let label = plugin.string(name)?.unwrap_or_default();
        ior(label).ok_or_else(|| {
            plugin.error(
                el,
                format!(
                    "`{name}`: no dielectric is called `{label}` (known: {}; or give a <float>)",
                    ior_names()
                ),
            )
        })?
    } else {
        plugin.float(name)?.unwrap_or(default)
    };
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(plugin.error(
            el,
            format!("`{name}` must be a finite index of refraction > 0, got {value}"),
        ))
    }
}

/// The microfacet lobe of a rough plugin whose other parameters are `others`: its parameter
/// names checked, then its distribution and roughness (`sample_visible` is read and has no
/// effect: it changes how directions are sampled, not the image).
fn microfacet_of(
    plugin: Plugin,
    others: &[&str],
    notes: &mut Diagnostics,
) -> Result<(MicrofacetDistribution, f32), SceneError> {
    let mut known = others.to_vec();
    known.extend([
        "distribution",
        "alpha",
        "alpha_u",
        "alpha_v",
        "sample_visible",
    ]);
    plugin.check_names(&known, notes)?;
    let distribution = distribution_of(plugin)?;
    let alpha = roughness(plugin, notes)?;
    plugin.boolean("sample_visible")?;
    Ok((distribution, alpha))
}
