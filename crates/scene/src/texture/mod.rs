//! Bitmap textures, as Mitsuba 3's `bitmap` plugin reads and filters them.
//!
//! - `decode`: PNG (8 or 16 bits) and JPEG files to samples, with size limits;
//! - `srgb`: the sRGB transfer curve undone (Mitsuba's `raw = false`);
//! - `wrap`: what happens outside [0, 1] (repeat, mirror, clamp);
//! - `filter`: nearest and bilinear lookups in pixel space;
//! - `bitmap`: the linear RGB texture a material reads at a hit's uv;
//! - `textured_diffuse`: the material that reads one as its reflectance.

mod bitmap;
mod decode;
mod filter;
mod srgb;
mod textured_diffuse;
mod wrap;

pub use bitmap::{Bitmap, BitmapOptions};
pub use decode::{DecodedImage, MAX_PIXELS, decode_image};
pub use filter::{FilterMode, bilinear_taps, nearest_tap};
pub use srgb::srgb_to_linear;
pub use textured_diffuse::TexturedDiffuse;
pub use wrap::WrapMode;
