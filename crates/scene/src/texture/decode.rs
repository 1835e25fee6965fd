//! PNG and JPEG files to samples: 8- or 16-bit grey or RGB, alpha dropped (Mitsuba's bitmap
//! converts Y[A] to Y and RGB[A] to RGB without premultiplying), with size limits checked
//! before any pixel is allocated.

use std::io::Cursor;

/// The largest image a texture may have, in pixels (2²⁶ = 67 Mpixel, 0.8 GB as linear RGB).
pub const MAX_PIXELS: u64 = 1 << 26;

/// A decoded image, still in its file's encoding.
///
/// Invariants: `channels` is 1 (grey) or 3 (RGB); `samples.len() = width · height · channels`,
/// row-major from the file's first (top) row; each sample is in [0, `max`], `max` being 255
/// (8-bit) or 65535 (16-bit).
#[derive(Clone, Debug, PartialEq)]
pub struct DecodedImage {
    /// Pixels per row.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// 1 (grey) or 3 (RGB).
    pub channels: u32,
    /// The largest sample value of the encoding.
    pub max: u16,
    /// The samples.
    pub samples: Vec<u16>,
}

/// Decode a PNG or JPEG (chosen by its signature, not its name); the error says what is
/// wrong, for the caller to prefix with the file and line.
pub fn decode_image(bytes: &[u8]) -> Result<DecodedImage, String> {
    if bytes.starts_with(b"\x89PNG\r\n\x1a\n") {
        decode_png(bytes)
    } else if bytes.starts_with(&[0xFF, 0xD8]) {
        decode_jpeg(bytes)
    } else if bytes.is_empty() {
        Err("the file is empty".to_owned())
    } else {
        Err("not a PNG or JPEG file (its first bytes are neither signature)".to_owned())
    }
}

fn check_size(width: u32, height: u32) -> Result<(), String> {
    let pixels = u64::from(width) * u64::from(height);
    if pixels == 0 {
        Err(format!("the image is {width} × {height} pixels"))
    } else if pixels > MAX_PIXELS {
        Err(format!(
            "the image is {width} × {height} pixels, more than the {MAX_PIXELS} a texture may have"
        ))
    } else {
        Ok(())
    }
}

fn decode_png(bytes: &[u8]) -> Result<DecodedImage, String> {
    let mut decoder = png::Decoder::new(Cursor::new(bytes));
    // Palettes, transparency chunks and 1/2/4-bit greys become 8-bit samples.
    decoder.set_transformations(png::Transformations::EXPAND);
    let mut reader = decoder
        .read_info()
        .map_err(|e| format!("corrupt PNG: {e}"))?;
    let (width, height) = (reader.info().width, reader.info().height);
    check_size(width, height)?;
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| format!("corrupt PNG: {width} × {height} pixels overflow"))?;
    let mut buf = vec![0; size];
    let frame = reader
        .next_frame(&mut buf)
        .map_err(|e| format!("corrupt PNG: {e}"))?;
    let (in_channels, keep) = match frame.color_type {
        png::ColorType::Grayscale => (1, 1),
        png::ColorType::GrayscaleAlpha => (2, 1),
        png::ColorType::Rgb => (3, 3),
        png::ColorType::Rgba => (4, 3),
        png::ColorType::Indexed => return Err("a palette PNG that did not expand".to_owned()),
    };
    let (max, values): (u16, Vec<u16>) = match frame.bit_depth {
        png::BitDepth::Sixteen => (
            u16::MAX,
            buf[..frame.buffer_size()]
                .chunks_exact(2)
                .map(|b| u16::from_be_bytes([b[0], b[1]]))
                .collect(),
        ),
        png::BitDepth::Eight => (
            255,
            buf[..frame.buffer_size()]
                .iter()
                .map(|&b| u16::from(b))
                .collect(),
        ),
        depth => return Err(format!("PNG bit depth {depth:?} did not expand to 8 bits")),
    };
    let samples = drop_alpha(&values, in_channels, keep, frame.width, frame.height)?;
    Ok(DecodedImage {
        width: frame.width,
        height: frame.height,
        channels: keep as u32,
        max,
        samples,
    })
}

/// The first `keep` of every `channels` samples, checking the row-major count.
fn drop_alpha(
    values: &[u16],
    channels: usize,
    keep: usize,
    width: u32,
    height: u32,
) -> Result<Vec<u16>, String> {
    let pixels = width as usize * height as usize;
    if values.len() < pixels * channels {
        return Err(format!(
            "the decoder gave {} samples for {width} × {height} pixels of {channels} channels",
            values.len()
        ));
    }
    Ok(values[..pixels * channels]
        .chunks_exact(channels)
        .flat_map(|px| px[..keep].iter().copied())
        .collect())
}

fn decode_jpeg(bytes: &[u8]) -> Result<DecodedImage, String> {
    use zune_jpeg::zune_core::bytestream::ZCursor;
    use zune_jpeg::zune_core::colorspace::ColorSpace;
    use zune_jpeg::zune_core::options::DecoderOptions;
    let options = DecoderOptions::default()
        .jpeg_set_out_colorspace(ColorSpace::RGB)
        .set_max_width(1 << 16)
        .set_max_height(1 << 16);
    let mut decoder = zune_jpeg::JpegDecoder::new_with_options(ZCursor::new(bytes), options);
    decoder
        .decode_headers()
        .map_err(|e| format!("corrupt JPEG: {e:?}"))?;
    let info = decoder
        .info()
        .ok_or_else(|| "corrupt JPEG: no frame header".to_owned())?;
    let (width, height) = (u32::from(info.width), u32::from(info.height));
    check_size(width, height)?;
    let grey = decoder.input_colorspace() == Some(ColorSpace::Luma);
    let rgb = decoder
        .decode()
        .map_err(|e| format!("corrupt JPEG: {e:?}"))?;
    let values: Vec<u16> = rgb.iter().map(|&b| u16::from(b)).collect();
    // A grey JPEG decoded to RGB has three equal channels: keep one, as Mitsuba reads Y.
    let (channels, keep) = if grey { (3, 1) } else { (3, 3) };
    let samples = drop_alpha(&values, channels, keep, width, height)?;
    Ok(DecodedImage {
        width,
        height,
        channels: keep as u32,
        max: 255,
        samples,
    })
}

#[cfg(test)]
mod tests;
