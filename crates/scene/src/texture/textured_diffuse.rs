//! A Lambertian material whose reflectance is a bitmap (Mitsuba's `diffuse` with a `bitmap`
//! `reflectance`).

use super::bitmap::Bitmap;
use crate::bsdf::Diffuse;
use glam::Vec2;

/// Lambertian reflection with albedo read from a texture at the hit's uv.
///
/// Invariant: `texture` indexes the scene's `MaterialTable::textures`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TexturedDiffuse {
    /// The reflectance texture.
    pub texture: u32,
}

impl TexturedDiffuse {
    /// The Lambertian BSDF at texture coordinates `uv`: albedo = the texel, in [0, 1] (a
    /// [`Bitmap`]'s values are), so it conserves energy like any [`Diffuse`].
    #[inline]
    pub fn at(&self, textures: &[Bitmap], uv: Vec2) -> Diffuse {
        Diffuse {
            albedo: textures[self.texture as usize].eval(uv),
        }
    }
}
