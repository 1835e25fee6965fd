//! The `envmap` emitter: a latitude-longitude OpenEXR image (`filename`), times `scale`,
//! turned by `to_world` (a rotation), as Mitsuba 3.9.1 reads it; the map itself is
//! [`EnvironmentMap`]. RGBE (`.hdr`) and 8-bit images are refused with the conversion to make.

use super::errors::Diagnostics;
use super::props::Plugin;
use crate::environment::EnvironmentMap;
use crate::error::SceneError;
use crate::load::exr_image::decode_exr;
use crate::load::files::FileSource;
use glam::{Mat3, Mat4};
use std::path::Path;

/// The parameters of `envmap` this importer reads.
const PARAMETERS: [&str; 4] = ["filename", "scale", "to_world", "mis_compensation"];

/// The `envmap` emitter of `plugin`, its file read through `files`.
pub fn envmap(
    plugin: Plugin,
    files: &dyn FileSource,
    notes: &mut Diagnostics,
) -> Result<EnvironmentMap, SceneError> {
    let el = plugin.el;
    plugin.check_names(&PARAMETERS, notes)?;
    // `mis_compensation` changes only how Mitsuba samples the map, not the image it converges
    // to: read (so that a wrong type is reported) and otherwise ignored.
    plugin.boolean("mis_compensation")?;
    let at = |name: &str| plugin.property(name).unwrap_or(el);
    let filename = plugin
        .string("filename")?
        .ok_or_else(|| plugin.error(el, "needs a <string name=\"filename\"> (an OpenEXR image)"))?;
    let path = el.file.parent().unwrap_or(Path::new("")).join(filename);
    let bytes = files.read(&path).map_err(|e| {
        plugin.error(
            at("filename"),
            format!("cannot read `{}`: {e}", path.display()),
        )
    })?;
    let (width, height, pixels) = decode_exr(&bytes)
        .map_err(|m| plugin.error(at("filename"), format!("`{}`: {m}", path.display())))?;
    let scale = plugin.float("scale")?.unwrap_or(1.0);
    let to_world = plugin.transform("to_world")?.unwrap_or(Mat4::IDENTITY);
    let rotation = Mat3::from_mat4(to_world);
    let off = (rotation.transpose() * rotation - Mat3::IDENTITY).abs();
    let worst = off.x_axis.max(off.y_axis).max(off.z_axis).max_element();
    if !(worst <= 1e-3) {
        return Err(plugin.error(
            at("to_world"),
            "`to_world` of an envmap must be a rotation (no scale or shear)",
        ));
    }
    EnvironmentMap::new(width, height, &pixels, scale, rotation).map_err(|e| {
        let at = match e {
            crate::environment::EnvironmentError::BadScale(_) => at("scale"),
            _ => at("filename"),
        };
        plugin.error(at, format!("`{}`: {e}", path.display()))
    })
}
