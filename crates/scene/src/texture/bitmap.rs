//! The linear RGB bitmap a textured material reads: Mitsuba 3's `bitmap` texture with
//! `raw = false` (sRGB decoded), its `wrap_mode`, `filter_type` and `to_uv`.

use super::decode::{DecodedImage, decode_image};
use super::filter::{FilterMode, bilinear_taps, nearest_tap};
use super::srgb::srgb_to_linear;
use super::wrap::WrapMode;
use glam::{Affine2, Vec2, Vec3};

/// How a bitmap is read, as Mitsuba's `bitmap` parameters give it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BitmapOptions {
    /// Outside [0, 1]: repeat (default), mirror or clamp.
    pub wrap: WrapMode,
    /// Bilinear (default) or nearest.
    pub filter: FilterMode,
    /// Keep the stored values as they are (no sRGB decoding), Mitsuba's `raw = true`.
    pub raw: bool,
    /// The affine map applied to a hit's uv before the lookup (Mitsuba's `to_uv`).
    pub to_uv: Affine2,
}

impl Default for BitmapOptions {
    fn default() -> Self {
        Self {
            wrap: WrapMode::Repeat,
            filter: FilterMode::Bilinear,
            raw: false,
            to_uv: Affine2::IDENTITY,
        }
    }
}

/// A texture of linear RGB values (a grey file has three equal channels).
///
/// Invariants: `pixels.len() = width · height` ≥ 1, row-major from the file's top row; every
/// value is finite and in [0, 1] (decoded from 8- or 16-bit samples).
#[derive(Clone, Debug, PartialEq)]
pub struct Bitmap {
    /// Pixels per row.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// Linear RGB, row-major.
    pub pixels: Vec<Vec3>,
    /// How it is read.
    pub options: BitmapOptions,
}

impl Bitmap {
    /// Decode a PNG or JPEG file's bytes; the error says what is wrong with them.
    pub fn from_file_bytes(bytes: &[u8], options: BitmapOptions) -> Result<Self, String> {
        decode_image(bytes).map(|img| Self::from_decoded(&img, options))
    }

    /// The linear texture of `img`: each sample divided by the encoding's maximum and, unless
    /// `raw`, put through the inverse sRGB curve (Mitsuba's `Bitmap::convert` to float).
    pub fn from_decoded(img: &DecodedImage, options: BitmapOptions) -> Self {
        let scale = 1.0 / f32::from(img.max);
        let lut: Vec<f32> = (0..=img.max)
            .map(|s| {
                let c = f32::from(s) * scale;
                if options.raw { c } else { srgb_to_linear(c) }
            })
            .collect();
        let channels = img.channels as usize;
        let pixels = img
            .samples
            .chunks_exact(channels)
            .map(|px| match px {
                [y] => Vec3::splat(lut[*y as usize]),
                [r, g, b] => Vec3::new(lut[*r as usize], lut[*g as usize], lut[*b as usize]),
                _ => unreachable!("DecodedImage has 1 or 3 channels"),
            })
            .collect();
        Self {
            width: img.width,
            height: img.height,
            pixels,
            options,
        }
    }

    /// The pixel at column `x`, row `y` (both in range).
    #[inline]
    pub fn pixel(&self, x: u32, y: u32) -> Vec3 {
        self.pixels[y as usize * self.width as usize + x as usize]
    }

    /// The filtered texture value at surface coordinates `uv` (after `to_uv`).
    #[inline]
    pub fn eval(&self, uv: Vec2) -> Vec3 {
        let Vec2 { x: u, y: v } = self.options.to_uv.transform_point2(uv);
        let (w, h, wrap) = (self.width, self.height, self.options.wrap);
        match self.options.filter {
            FilterMode::Nearest => {
                let (x, y) = nearest_tap(u, v, w, h, wrap);
                self.pixel(x, y)
            }
            FilterMode::Bilinear => bilinear_taps(u, v, w, h, wrap)
                .iter()
                .fold(Vec3::ZERO, |acc, &(x, y, wt)| acc + wt * self.pixel(x, y)),
        }
    }

    /// The mean pixel value (Mitsuba's `mean()` per channel).
    pub fn mean(&self) -> Vec3 {
        self.pixels.iter().copied().sum::<Vec3>() / self.pixels.len() as f32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 2 × 2 image Mitsuba 3.9.1 was probed with: red, green / blue, grey 128.
    fn probe(options: BitmapOptions) -> Bitmap {
        let img = DecodedImage {
            width: 2,
            height: 2,
            channels: 3,
            max: 255,
            samples: vec![255, 0, 0, 0, 255, 0, 0, 0, 255, 128, 128, 128],
        };
        Bitmap::from_decoded(&img, options)
    }

    fn close(a: Vec3, b: [f32; 3]) -> bool {
        (a - Vec3::from(b)).abs().max_element() < 1e-4
    }

    #[test]
    fn v_runs_down_from_the_top_row() {
        let t = probe(BitmapOptions::default());
        assert!(close(t.eval(Vec2::new(0.25, 0.25)), [1.0, 0.0, 0.0]));
        assert!(close(t.eval(Vec2::new(0.75, 0.25)), [0.0, 1.0, 0.0]));
        assert!(close(t.eval(Vec2::new(0.25, 0.75)), [0.0, 0.0, 1.0]));
    }

    /// Values Mitsuba 3.9.1 (scalar_rgb) returned for this image at these uvs.
    #[test]
    fn lookups_match_mitsubas_own() {
        let cases: [(WrapMode, FilterMode, [f32; 2], [f32; 3]); 9] = [
            (
                WrapMode::Repeat,
                FilterMode::Bilinear,
                [0.5, 0.5],
                [0.30397; 3],
            ),
            (
                WrapMode::Repeat,
                FilterMode::Bilinear,
                [0.1, 0.25],
                [0.7, 0.3, 0.0],
            ),
            (
                WrapMode::Repeat,
                FilterMode::Bilinear,
                [2.3, 0.25],
                [0.9, 0.1, 0.0],
            ),
            (
                WrapMode::Mirror,
                FilterMode::Bilinear,
                [1.6, 0.25],
                [0.7, 0.3, 0.0],
            ),
            (
                WrapMode::Mirror,
                FilterMode::Bilinear,
                [-0.6, 0.25],
                [0.3, 0.7, 0.0],
            ),
            (
                WrapMode::Mirror,
                FilterMode::Bilinear,
                [3.3, 0.25],
                [0.1, 0.9, 0.0],
            ),
            (
                WrapMode::Clamp,
                FilterMode::Bilinear,
                [1.6, 0.25],
                [0.0, 1.0, 0.0],
            ),
            (
                WrapMode::Repeat,
                FilterMode::Nearest,
                [0.5, 0.5],
                [0.21586; 3],
            ),
            (
                WrapMode::Mirror,
                FilterMode::Nearest,
                [3.3, 0.25],
                [0.0, 1.0, 0.0],
            ),
        ];
        for (wrap, filter, uv, want) in cases {
            let t = probe(BitmapOptions {
                wrap,
                filter,
                ..BitmapOptions::default()
            });
            let got = t.eval(Vec2::from(uv));
            assert!(
                close(got, want),
                "{wrap:?} {filter:?} at {uv:?}: {got} vs {want:?}"
            );
        }
    }

    #[test]
    fn raw_keeps_the_stored_values_and_to_uv_moves_the_lookup() {
        let raw = probe(BitmapOptions {
            raw: true,
            filter: FilterMode::Nearest,
            ..BitmapOptions::default()
        });
        assert!(close(raw.pixel(1, 1), [128.0 / 255.0; 3]));
        let shifted = probe(BitmapOptions {
            filter: FilterMode::Nearest,
            to_uv: Affine2::from_translation(Vec2::new(0.5, 0.0)),
            ..BitmapOptions::default()
        });
        assert!(close(shifted.eval(Vec2::new(0.25, 0.25)), [0.0, 1.0, 0.0]));
    }

    /// Mitsuba 3.9.1 sRGB-decodes 16-bit PNGs too: grey 32768 reads 0.21399 there (its half
    /// float of 0.2140482).
    #[test]
    fn sixteen_bit_samples_are_srgb_decoded() {
        let img = DecodedImage {
            width: 1,
            height: 1,
            channels: 1,
            max: u16::MAX,
            samples: vec![32768],
        };
        let t = Bitmap::from_decoded(&img, BitmapOptions::default());
        assert!(
            (t.pixel(0, 0).x - 0.214_048_2).abs() < 1e-6,
            "{}",
            t.pixel(0, 0)
        );
        assert!((t.pixel(0, 0).x - 0.213_989_26).abs() < 1e-4);
    }

    #[test]
    fn grey_images_have_equal_channels() {
        let img = DecodedImage {
            width: 1,
            height: 1,
            channels: 1,
            max: 255,
            samples: vec![128],
        };
        let t = Bitmap::from_decoded(&img, BitmapOptions::default());
        assert!(close(t.eval(Vec2::new(0.3, 0.9)), [0.215_860_5; 3]));
        assert!(close(t.mean(), [0.215_860_5; 3]));
    }
}
