//! OpenEXR images read into memory: the environment map's file (`envmap`). Headers first, so a
//! hostile file cannot make the reader allocate more than [`MAX_TEXELS`] pixels; decoder errors
//! and panics become messages.

use exr::prelude::{MetaData, ReadChannels, ReadLayers, read};
use glam::Vec3;
use std::io::Cursor;
use std::panic::{AssertUnwindSafe, catch_unwind};

/// The largest image (width · height) read: 2²⁶ texels (e.g. 8192 × 8192), so a hostile
/// header cannot make the reader allocate gigabytes.
pub const MAX_TEXELS: u64 = 1 << 26;

/// The width, height and RGB pixels (row-major from the top) of the OpenEXR image in `bytes`:
/// its first layer with R, G and B channels (f16, f32 or u32 samples, as f32). Headers are read
/// first and images over [`MAX_TEXELS`] refused; decoder errors and panics become messages.
pub fn decode_exr(bytes: &[u8]) -> Result<(usize, usize, Vec<Vec3>), String> {
    const MAGIC: [u8; 4] = [0x76, 0x2f, 0x31, 0x01];
    let extension_hint = match bytes.get(..10) {
        Some(b) if b.starts_with(b"#?RADIANCE") || b.starts_with(b"#?RGBE") => {
            "an RGBE (.hdr) image, which Radiant does not read: convert it to OpenEXR \
             (e.g. `oiiotool in.hdr -o out.exr`)"
        }
        _ => {
            "not an OpenEXR image (no OpenEXR magic number): environment maps must be OpenEXR \
             (8-bit PNG/JPEG maps are not supported)"
        }
    };
    if bytes.len() < 4 || bytes[..4] != MAGIC {
        return Err(if bytes.is_empty() {
            "the file is empty (0 bytes)".to_owned()
        } else {
            extension_hint.to_owned()
        });
    }
    let guarded = |step: &mut dyn FnMut() -> Result<(), String>| -> Result<(), String> {
        match catch_unwind(AssertUnwindSafe(step)) {
            Ok(r) => r,
            Err(_) => Err("the OpenEXR decoder failed on a corrupt file".to_owned()),
        }
    };
    let mut texels = 0u64;
    guarded(&mut || {
        let meta = MetaData::read_from_buffered(Cursor::new(bytes), false)
            .map_err(|e| format!("not a readable OpenEXR file ({e})"))?;
        for header in meta.headers.iter() {
            let (w, h) = (header.layer_size.0 as u64, header.layer_size.1 as u64);
            texels = texels.max(w.saturating_mul(h));
        }
        Ok(())
    })?;
    if texels > MAX_TEXELS {
        return Err(format!(
            "{texels} pixels, more than the {MAX_TEXELS} an environment map may have"
        ));
    }
    let mut out = None;
    guarded(&mut || {
        let image = read()
            .no_deep_data()
            .largest_resolution_level()
            .rgb_channels(
                |size, _| (size.0, vec![Vec3::ZERO; size.0 * size.1]),
                |(w, pixels): &mut (usize, Vec<Vec3>), p, (r, g, b): (f32, f32, f32)| {
                    pixels[p.1 * *w + p.0] = Vec3::new(r, g, b);
                },
            )
            .first_valid_layer()
            .all_attributes()
            .from_buffered(Cursor::new(bytes))
            .map_err(|e| format!("cannot decode the OpenEXR image ({e}); it needs R, G and B"))?;
        let layer = image.layer_data;
        out = Some((layer.size.0, layer.size.1, layer.channel_data.pixels.1));
        Ok(())
    })?;
    out.ok_or_else(|| "the OpenEXR decoder returned nothing".to_owned())
}
