//! 8-bit sRGB PNG from linear RGB, for looking at renders (not for measuring them: use EXR).
//!
//! Per channel: scale by 2^exposure_stops, clamp to [0, 1] (NaN → 0), encode with the sRGB
//! OETF of IEC 61966-2-1:1999 (the piecewise curve, not a pure 2.2 gamma), quantise to
//! round(255 · v). The linear values are taken to be in sRGB/Rec. 709 primaries; no gamut
//! mapping is done. The file carries an `sRGB` chunk (perceptual intent) and is written
//! atomically.

use super::atomic::write_atomically;
use super::{OutputError, RgbImage};
use std::path::Path;

/// The sRGB opto-electronic transfer function (IEC 61966-2-1): linear light in [0, 1] to the
/// encoded value in [0, 1]: 12.92·x for x ≤ 0.0031308, else 1.055·x^(1/2.4) − 0.055.
pub fn srgb_oetf(linear: f32) -> f32 {
    if linear <= 0.003_130_8 {
        12.92 * linear
    } else {
        1.055 * linear.powf(1.0 / 2.4) - 0.055
    }
}

/// One linear channel value to its 8-bit sRGB code: clamp to [0, 1] (NaN → 0), apply
/// [`srgb_oetf`], round to the nearest of 0..=255.
pub fn linear_to_srgb8(linear: f32) -> u8 {
    let clamped = if linear.is_nan() {
        0.0
    } else {
        linear.clamp(0.0, 1.0)
    };
    (srgb_oetf(clamped) * 255.0 + 0.5).floor().clamp(0.0, 255.0) as u8
}

/// The 8-bit sRGB RGB bytes of `image` after scaling by 2^`exposure_stops` (0 = as is),
/// row-major, 3 bytes per pixel.
pub fn srgb8_bytes(image: &RgbImage, exposure_stops: f32) -> Vec<u8> {
    let scale = exposure_stops.exp2();
    image
        .pixels
        .iter()
        .flat_map(|p| (*p * scale).to_array().map(linear_to_srgb8))
        .collect()
}

/// Writes `image` as an 8-bit sRGB PNG after an exposure of `exposure_stops` (0 = none),
/// atomically. Fails (leaving nothing at `path`) for an empty or inconsistent image.
pub fn write_srgb_png(
    path: &Path,
    image: &RgbImage,
    exposure_stops: f32,
) -> Result<(), OutputError> {
    if !image.is_consistent() {
        return Err(OutputError::Invalid {
            path: path.to_path_buf(),
            reason: format!(
                "{} pixels given for a {}×{} image",
                image.pixels.len(),
                image.width,
                image.height
            ),
        });
    }
    let bytes = srgb8_bytes(image, exposure_stops);
    write_atomically(path, |writer| -> Result<(), ::png::EncodingError> {
        let mut encoder = ::png::Encoder::new(writer, image.width, image.height);
        encoder.set_color(::png::ColorType::Rgb);
        encoder.set_depth(::png::BitDepth::Eight);
        encoder.set_source_srgb(::png::SrgbRenderingIntent::Perceptual);
        let mut png = encoder.write_header()?;
        png.write_image_data(&bytes)?;
        png.finish()
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;
    use std::io::BufReader;

    #[test]
    fn known_values_encode_as_specified() {
        assert_eq!(linear_to_srgb8(0.0), 0);
        assert_eq!(linear_to_srgb8(1.0), 255);
        // 1.055 · 0.5^(1/2.4) − 0.055 = 0.73536 → 187.52 → 188.
        assert_eq!(linear_to_srgb8(0.5), 188);
        // The linear segment: 12.92 · 0.001 · 255 = 3.29 → 3.
        assert_eq!(linear_to_srgb8(0.001), 3);
        assert_eq!(linear_to_srgb8(-3.0), 0);
        assert_eq!(linear_to_srgb8(7.0), 255);
        assert_eq!(linear_to_srgb8(f32::NAN), 0);
        assert_eq!(linear_to_srgb8(f32::INFINITY), 255);
        // The two pieces meet at the breakpoint (continuity of IEC 61966-2-1).
        let x = 0.003_130_8f32;
        assert!((12.92 * x - (1.055 * x.powf(1.0 / 2.4) - 0.055)).abs() < 1e-6);
        // Monotone over all codes.
        let codes: Vec<u8> = (0..=4096)
            .map(|i| linear_to_srgb8(i as f32 / 4096.0))
            .collect();
        assert!(codes.windows(2).all(|w| w[0] <= w[1]));
    }

    #[test]
    fn png_is_written_and_reads_back_as_srgb() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.png");
        let image = RgbImage {
            width: 3,
            height: 2,
            pixels: vec![
                Vec3::new(0.0, 1.0, 0.5),
                Vec3::new(2.0, -1.0, f32::NAN),
                Vec3::splat(0.25),
                Vec3::ZERO,
                Vec3::ONE,
                Vec3::new(0.5, 0.5, 0.0),
            ],
        };
        write_srgb_png(&path, &image, 0.0).unwrap();
        let decoder = ::png::Decoder::new(BufReader::new(std::fs::File::open(&path).unwrap()));
        let mut reader = decoder.read_info().unwrap();
        let mut buffer = vec![0; reader.output_buffer_size().unwrap()];
        let frame = reader.next_frame(&mut buffer).unwrap();
        assert_eq!((frame.width, frame.height), (3, 2));
        assert_eq!(frame.color_type, ::png::ColorType::Rgb);
        assert_eq!(frame.bit_depth, ::png::BitDepth::Eight);
        assert!(reader.info().srgb.is_some());
        let q = linear_to_srgb8(0.25);
        assert_eq!(
            &buffer[..frame.buffer_size()],
            &[
                0, 255, 188, 255, 0, 0, q, q, q, 0, 0, 0, 255, 255, 255, 188, 188, 0
            ]
        );
        // One stop of exposure doubles: 0.25 → 0.5 → 188.
        write_srgb_png(&path, &image, 1.0).unwrap();
        let decoder = ::png::Decoder::new(BufReader::new(std::fs::File::open(&path).unwrap()));
        let mut reader = decoder.read_info().unwrap();
        let mut buffer = vec![0; reader.output_buffer_size().unwrap()];
        reader.next_frame(&mut buffer).unwrap();
        assert_eq!(&buffer[6..9], &[188, 188, 188]);
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(names.len(), 1);
    }

    #[test]
    fn encoder_failure_leaves_nothing_behind() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("empty.png");
        // PNG forbids zero width: the encoder fails inside the atomic write.
        let err = write_srgb_png(&path, &RgbImage::new(0, 5), 0.0).unwrap_err();
        assert!(matches!(err, OutputError::Encode { .. }), "{err}");
        assert!(err.to_string().contains("empty.png"));
        assert!(std::fs::read_dir(dir.path()).unwrap().next().is_none());

        let bad = RgbImage {
            width: 2,
            height: 2,
            pixels: vec![Vec3::ZERO],
        };
        assert!(matches!(
            write_srgb_png(&path, &bad, 0.0),
            Err(OutputError::Invalid { .. })
        ));
        assert!(std::fs::read_dir(dir.path()).unwrap().next().is_none());
    }
}
