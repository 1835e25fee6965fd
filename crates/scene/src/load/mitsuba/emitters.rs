//! Emitter plugins: `area` inside a shape (its radiance Le), and at the top level `constant`
//! (the background radiance), `envmap` (an environment map, [`super::envmap`]) and the delta
//! lights `point`, `spot` and `directional`; every other emitter is refused with the nearest
//! alternative.

use super::errors::{Diagnostics, nearest, supported};
use super::props::Plugin;
use super::xml::Element;
use crate::delta_light::DeltaLight;
use crate::environment::EnvironmentMap;
use crate::error::SceneError;
use crate::load::files::FileSource;
use crate::load::validate::check_radiance;
use glam::{Mat3, Mat4, Vec3};

/// The linear RGB of a uniform emission spectrum of value 1 in Mitsuba's RGB variants: what
/// Mitsuba 3.9.1 (`scalar_rgb`) reports for an area emitter with `<spectrum name="radiance"
/// value="3"/>`, (3.61438, 2.84487, 2.72675), divided by 3.
pub const UNIFORM_EMISSION_RGB: Vec3 = Vec3::new(1.204_793, 0.948_29, 0.908_917);

/// The radiance Le (W·sr⁻¹·m⁻², RGB) of the `area` emitter `el` nested in a shape.
pub fn area_radiance(el: &Element, notes: &mut Diagnostics) -> Result<Vec3, SceneError> {
    let plugin = Plugin::new(el)?;
    if plugin.kind != "area" {
        return Err(el.error(format!(
            "emitter `{}` cannot be attached to a shape; a shape takes an `area` emitter \
             (top-level emitters supported: constant, envmap, point, spot, directional)",
            plugin.kind
        )));
    }
    plugin.check_names(&["radiance"], notes)?;
    radiance(plugin, notes)
}

/// What a top-level emitter makes.
#[derive(Clone, Debug)]
pub enum TopLevelEmitter {
    /// Background radiance (W·sr⁻¹·m⁻², RGB), from `constant`.
    Background(Vec3),
    /// A delta light, from `point`, `spot` or `directional`.
    Delta(DeltaLight),
    /// An environment map, from `envmap`.
    Environment(Box<EnvironmentMap>),
}

/// The top-level emitter `el`: `constant` (background radiance), `envmap` (its image read
/// through `files`), `point`, `spot` or `directional` (delta lights).
pub fn top_level_emitter(
    el: &Element,
    files: &dyn FileSource,
    notes: &mut Diagnostics,
) -> Result<TopLevelEmitter, SceneError> {
    let plugin = Plugin::new(el)?;
    match plugin.kind {
        "constant" => {
            plugin.check_names(&["radiance"], notes)?;
            Ok(TopLevelEmitter::Background(radiance(plugin, notes)?))
        }
        "envmap" => super::envmap::envmap(plugin, files, notes)
            .map(|map| TopLevelEmitter::Environment(Box::new(map))),
        "point" => point(plugin, notes).map(TopLevelEmitter::Delta),
        "spot" => spot(plugin, notes).map(TopLevelEmitter::Delta),
        "directional" => directional(plugin, notes).map(TopLevelEmitter::Delta),
        "area" => Err(el.error(
            "emitter `area` belongs inside the <shape> that emits (a top-level emitter must be \
             `constant`, `envmap` or a delta light)",
        )),
        kind => Err(el.error(format!(
            "emitter `{kind}` is not supported yet (supported: {}; nearest: {})",
            supported("emitter"),
            nearest("emitter", kind)
        ))),
    }
}

/// The `radiance` parameter: a colour ≥ 0 per channel (required, as in Mitsuba).
fn radiance(plugin: Plugin, notes: &mut Diagnostics) -> Result<Vec3, SceneError> {
    emission(plugin, "radiance", None, notes)
}

/// The emission colour `name` of `plugin` (radiance, intensity or irradiance): a colour ≥ 0 per
/// channel, `default` when absent (required when `None`). A constant `<spectrum>` is an
/// emission spectrum, tinted as Mitsuba's RGB variants convert it; Mitsuba's default of 1 (a
/// D65 spectrum of 1) is white, which Mitsuba 3.9.1 renders exactly as `<rgb value="1">`.
fn emission(
    plugin: Plugin,
    name: &str,
    default: Option<Vec3>,
    notes: &mut Diagnostics,
) -> Result<Vec3, SceneError> {
    if plugin.texture(name, notes, &format!("{name} 1 instead"))? {
        return Ok(Vec3::ONE);
    }
    let value = match (plugin.color(name)?, default) {
        (Some(v), _) => v,
        (None, Some(d)) => return Ok(d),
        (None, None) => {
            return Err(plugin.error(
                plugin.el,
                format!("needs a `{name}` (<rgb name=\"{name}\">)"),
            ));
        }
    };
    // Mitsuba reads a constant <spectrum> emission as an emission spectrum and converts it to
    // RGB: not white, but this tint.
    let is_spectrum = plugin.property(name).is_some_and(|e| e.tag == "spectrum");
    let value = if is_spectrum {
        value * UNIFORM_EMISSION_RGB
    } else {
        value
    };
    check_radiance(value).map_err(|m| {
        plugin.error(
            plugin.property(name).unwrap_or(plugin.el),
            format!("`{name}`: {}", m.replacen("radiance", name, 1)),
        )
    })?;
    Ok(value)
}

/// The position of a `point` light: `position`, or `to_world` applied to the origin (one of
/// the two, as Mitsuba requires; with neither Mitsuba puts the light at the origin, which
/// this importer refuses so that a forgotten position does not pass silently).
fn point(plugin: Plugin, notes: &mut Diagnostics) -> Result<DeltaLight, SceneError> {
    plugin.check_names(&["intensity", "position", "to_world"], notes)?;
    let intensity = emission(plugin, "intensity", Some(Vec3::ONE), notes)?;
    let position = match (plugin.vector3("position")?, plugin.transform("to_world")?) {
        (Some(_), Some(_)) => {
            return Err(plugin.error(
                plugin.property("to_world").unwrap_or(plugin.el),
                "give only one of `position` and `to_world`",
            ));
        }
        (Some(p), None) => p,
        (None, Some(m)) => m.transform_point3(Vec3::ZERO),
        (None, None) => {
            return Err(plugin.error(
                plugin.el,
                "needs a `position` (<point name=\"position\">) or a `to_world`",
            ));
        }
    };
    Ok(DeltaLight::Point {
        position,
        intensity,
    })
}

/// A `spot` light: at `to_world`'s origin (identity by default, as in Mitsuba), its beam along
/// `to_world`'s +z; `cutoff_angle` in (0°, 90°] (default 20°) and `beam_width` in
/// [0°, cutoff_angle] (default 3/4 of the cutoff), Mitsuba 3's defaults. A projected `texture`
/// is refused.
fn spot(plugin: Plugin, notes: &mut Diagnostics) -> Result<DeltaLight, SceneError> {
    plugin.check_names(
        &["intensity", "cutoff_angle", "beam_width", "to_world"],
        notes,
    )?;
    if let Some(el) = plugin
        .children("texture")
        .chain(plugin.children("ref"))
        .find(|c| c.attr("name") == Some("texture"))
    {
        notes.unsupported(
            el,
            "emitter `spot`: a projected `texture` is not supported",
            "no texture (the intensity alone)",
        )?;
    }
    let intensity = emission(plugin, "intensity", Some(Vec3::ONE), notes)?;
    let at = |name: &str| plugin.property(name).unwrap_or(plugin.el);
    let cutoff = plugin.float("cutoff_angle")?.unwrap_or(20.0);
    if !(cutoff > 0.0 && cutoff <= 90.0) {
        return Err(plugin.error(
            at("cutoff_angle"),
            format!("`cutoff_angle` must be in (0, 90] degrees, got {cutoff}"),
        ));
    }
    let beam = plugin.float("beam_width")?.unwrap_or(cutoff * 0.75);
    if !(beam >= 0.0 && beam <= cutoff) {
        return Err(plugin.error(
            at("beam_width"),
            format!("`beam_width` must be in [0, cutoff_angle = {cutoff}] degrees, got {beam}"),
        ));
    }
    let to_world = plugin.transform("to_world")?.unwrap_or(Mat4::IDENTITY);
    let linear = Mat3::from_mat4(to_world);
    let det = linear.determinant();
    if !(det.is_finite() && det != 0.0) {
        return Err(plugin.error(at("to_world"), "`to_world` must be invertible"));
    }
    Ok(DeltaLight::spot(
        to_world.transform_point3(Vec3::ZERO),
        linear.inverse(),
        intensity,
        cutoff.to_radians(),
        beam.to_radians(),
    ))
}

/// A `directional` light: `irradiance` (default 1) travelling along `direction`, or along
/// `to_world`'s +z (default +z, as in Mitsuba; one of the two at most).
fn directional(plugin: Plugin, notes: &mut Diagnostics) -> Result<DeltaLight, SceneError> {
    plugin.check_names(&["irradiance", "direction", "to_world"], notes)?;
    let irradiance = emission(plugin, "irradiance", Some(Vec3::ONE), notes)?;
    let (direction, at) = match (plugin.vector3("direction")?, plugin.transform("to_world")?) {
        (Some(_), Some(_)) => {
            return Err(plugin.error(
                plugin.property("to_world").unwrap_or(plugin.el),
                "give only one of `direction` and `to_world`",
            ));
        }
        (Some(d), None) => (d, plugin.property("direction")),
        (None, Some(m)) => (m.transform_vector3(Vec3::Z), plugin.property("to_world")),
        (None, None) => (Vec3::Z, None),
    };
    let unit = direction.normalize_or_zero();
    if unit == Vec3::ZERO || !unit.is_finite() {
        return Err(plugin.error(
            at.unwrap_or(plugin.el),
            format!("the light's direction must be a non-zero vector, got {direction}"),
        ));
    }
    Ok(DeltaLight::Directional {
        direction: unit,
        irradiance,
    })
}
