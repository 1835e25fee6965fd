//! The `bitmap` texture plugin: a PNG or JPEG file, decoded as Mitsuba decodes it, filed into
//! the material table for a textured `reflectance`.

use super::errors::Diagnostics;
use super::props::{PROPERTY_TAGS, Plugin};
use super::refs::Objects;
use super::xml::Element;
use crate::error::SceneError;
use crate::load::files::FileSource;
use crate::texture::{Bitmap, BitmapOptions, FilterMode, WrapMode};
use glam::{Affine2, Mat4, Vec2};
use std::collections::HashMap;
use std::path::Path;

/// Where bitmaps are read from and filed.
///
/// Invariant: `textures` becomes the material table's `textures` whole, so a textured
/// material's index into it holds there too; `read[uid]` is the index of the texture element
/// `uid`, so a texture referenced by several BSDFs is read once.
pub struct TextureSink<'a> {
    /// The scene's files.
    pub files: &'a dyn FileSource,
    /// The bitmaps read so far.
    pub textures: Vec<Bitmap>,
    /// Index in `textures` by texture element.
    pub read: HashMap<usize, u32>,
}

/// The parameters of `bitmap` this importer reads.
const BITMAP_PARAMETERS: [&str; 7] = [
    "filename",
    "filter_type",
    "wrap_mode",
    "raw",
    "to_uv",
    "format",
    "accel",
];

/// The `<texture>` (or `<ref>` to one) that plugin `owner` gives as parameter `name`.
pub fn texture_parameter<'a>(owner: Plugin<'a>, name: &str) -> Option<&'a Element> {
    owner
        .el
        .children
        .iter()
        .filter(|c| !PROPERTY_TAGS.contains(&c.tag.as_str()))
        .find(|c| (c.tag == "texture" || c.tag == "ref") && c.attr("name") == Some(name))
}

/// File the texture `el` (a `<texture>` or a `<ref>` to one) and return its index; `None` when
/// it is not a bitmap and a lenient load substitutes.
pub fn bitmap_of(
    el: &Element,
    objects: &Objects,
    sink: &mut TextureSink,
    notes: &mut Diagnostics,
) -> Result<Option<u32>, SceneError> {
    let el = objects.resolve(el, "texture")?;
    if let Some(&index) = sink.read.get(&el.uid) {
        return Ok(Some(index));
    }
    let plugin = Plugin::new(el)?;
    if plugin.kind != "bitmap" {
        notes.unsupported(
            el,
            &format!(
                "texture `{}` is not supported (supported: bitmap; nearest: a bitmap of it)",
                plugin.kind
            ),
            "reflectance 0.5 instead",
        )?;
        return Ok(None);
    }
    plugin.check_names(&BITMAP_PARAMETERS, notes)?;
    let options = options_of(plugin)?;
    plugin.string("format")?;
    plugin.boolean("accel")?;
    let filename = plugin
        .string("filename")?
        .ok_or_else(|| plugin.error(el, "needs a <string name=\"filename\">"))?;
    let at = plugin.property("filename").unwrap_or(el);
    let path = el.file.parent().unwrap_or(Path::new("")).join(filename);
    let bytes = sink
        .files
        .read(&path)
        .map_err(|e| plugin.error(at, format!("cannot read `{}`: {e}", path.display())))?;
    let bitmap = Bitmap::from_file_bytes(&bytes, options)
        .map_err(|e| plugin.error(at, format!("`{}`: {e}", path.display())))?;
    sink.textures.push(bitmap);
    let index = sink.textures.len() as u32 - 1;
    sink.read.insert(el.uid, index);
    Ok(Some(index))
}

fn options_of(plugin: Plugin) -> Result<BitmapOptions, SceneError> {
    let choice = |name: &str, default: &str| -> Result<(String, &Element), SceneError> {
        let value = plugin.string(name)?.unwrap_or(default).to_owned();
        Ok((value, plugin.property(name).unwrap_or(plugin.el)))
    };
    let (filter, at) = choice("filter_type", "bilinear")?;
    let filter = FilterMode::from_name(&filter).ok_or_else(|| {
        plugin.error(
            at,
            format!("`filter_type` is `{filter}`; expected bilinear or nearest"),
        )
    })?;
    let (wrap, at) = choice("wrap_mode", "repeat")?;
    let wrap = WrapMode::from_name(&wrap).ok_or_else(|| {
        plugin.error(
            at,
            format!("`wrap_mode` is `{wrap}`; expected repeat, mirror or clamp"),
        )
    })?;
    let to_uv = plugin
        .transform("to_uv")?
        .map_or(Affine2::IDENTITY, uv_affine);
    Ok(BitmapOptions {
        wrap,
        filter,
        raw: plugin.boolean("raw")?.unwrap_or(false),
        to_uv,
    })
}

/// Mitsuba's `to_uv` from a 4 × 4 transform: rows and columns 0, 1 and 3 (the z row and
/// column are dropped), as an affine map of the plane.
fn uv_affine(m: Mat4) -> Affine2 {
    Affine2::from_cols(
        Vec2::new(m.x_axis.x, m.x_axis.y),
        Vec2::new(m.y_axis.x, m.y_axis.y),
        Vec2::new(m.w_axis.x, m.w_axis.y),
    )
}
