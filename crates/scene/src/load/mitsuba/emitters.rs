//! Emitter plugins: `area` inside a shape (its radiance Le) and `constant` at the top level
//! (the background radiance); every other emitter is refused with the nearest alternative.

use super::errors::{Diagnostics, nearest, supported};
use super::props::Plugin;
use super::xml::Element;
use crate::error::SceneError;
use crate::load::validate::check_radiance;
use glam::Vec3;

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
             (top-level emitters supported: constant)",
            plugin.kind
        )));
    }
    plugin.check_names(&["radiance"], notes)?;
    radiance(plugin, notes)
}

/// The background radiance of the top-level emitter `el`: only `constant` is supported.
pub fn background_radiance(el: &Element, notes: &mut Diagnostics) -> Result<Vec3, SceneError> {
    let plugin = Plugin::new(el)?;
    match plugin.kind {
        "constant" => {
            plugin.check_names(&["radiance"], notes)?;
            radiance(plugin, notes)
        }
        "area" => Err(el.error(
            "emitter `area` belongs inside the <shape> that emits (a top-level emitter must be \
             `constant`)",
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
    if plugin.texture("radiance", notes, "radiance 1 instead")? {
        return Ok(Vec3::ONE);
    }
    let le = plugin
        .color("radiance")?
        .ok_or_else(|| plugin.error(plugin.el, "needs a `radiance` (<rgb name=\"radiance\">)"))?;
    // Mitsuba reads a constant <spectrum> radiance as an emission spectrum and converts it to
    // RGB: not white, but this tint.
    let is_spectrum = plugin
        .property("radiance")
        .is_some_and(|e| e.tag == "spectrum");
    let le = if is_spectrum {
        le * UNIFORM_EMISSION_RGB
    } else {
        le
    };
    check_radiance(le)
        .map_err(|m| plugin.error(plugin.property("radiance").unwrap_or(plugin.el), m))?;
    Ok(le)
}
