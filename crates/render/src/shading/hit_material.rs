//! The material a shading kernel sees at a hit: the shape's [`MaterialRef`] plus what the hit
//! resolved of it (the texel of a textured material), so that BSDF dispatch needs no mesh.

use glam::{Vec2, Vec3};
use radiant_scene::{MaterialKind, MaterialRef, Scene};

/// A material's kind and row, and the texel the hit read for kinds that have one.
///
/// 12 bytes, so that it is passed in two registers like the 8-byte [`MaterialRef`] it extends
/// (a 20-byte form with an f32 texel is copied through memory at every dispatch call, even on
/// scenes without textures).
///
/// Invariant: for [`MaterialKind::TexturedDiffuse`], `texel` is the linear albedo at the hit's
/// uv, each channel c in [0, 1] stored as round(√c · 65535) (relative error below
/// 1.6·10⁻⁵/√c: 5·10⁻⁴ at c = 10⁻³, the precision of the half floats Mitsuba stores 8-bit
/// textures in); for every other kind it is zero and never read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct HitMaterial {
    /// Which table.
    pub kind: MaterialKind,
    /// Row in that table.
    pub index: u32,
    /// The texel at the hit (textured kinds only), square-root encoded (see the invariant).
    pub texel: [u16; 3],
}

impl From<MaterialRef> for HitMaterial {
    /// A material with no texel (every kind that reads no texture).
    #[inline]
    fn from(m: MaterialRef) -> Self {
        Self {
            kind: m.kind,
            index: m.index,
            texel: [0; 3],
        }
    }
}

impl HitMaterial {
    /// Material `m` at barycentrics (u, v) of triangle `t`: only a textured kind does a
    /// lookup (a uv interpolation and a bilinear fetch); every other kind pays one compare.
    /// The compare is inlined into the caller and the lookup is not (out of line, the whole
    /// function cost every hit a call).
    #[inline(always)]
    pub fn at(scene: &Scene, m: MaterialRef, t: usize, u: f32, v: f32) -> Self {
        if m.kind == MaterialKind::TexturedDiffuse {
            Self::textured_at(scene, m, t, u, v)
        } else {
            Self::from(m)
        }
    }

    /// [`Self::at`] for a textured kind: the texel at the hit's uv.
    #[inline(never)]
    fn textured_at(scene: &Scene, m: MaterialRef, t: usize, u: f32, v: f32) -> Self {
        Self::textured_at_uv(scene, m, scene.mesh.uv(t, u, v))
    }

    /// Material `m` at texture coordinates `uv` (a sphere hit's, which has no mesh uvs).
    #[inline]
    pub fn at_uv(scene: &Scene, m: MaterialRef, uv: Vec2) -> Self {
        if m.kind == MaterialKind::TexturedDiffuse {
            Self::textured_at_uv(scene, m, uv)
        } else {
            Self::from(m)
        }
    }

    /// The texel of textured `m` at `uv`.
    #[inline(never)]
    fn textured_at_uv(scene: &Scene, m: MaterialRef, uv: Vec2) -> Self {
        let table = &scene.materials;
        let albedo = table.textured_diffuse[m.index as usize]
            .at(&table.textures, uv)
            .albedo;
        Self {
            texel: encode(albedo),
            ..Self::from(m)
        }
    }

    /// The texel as linear values in [0, 1].
    #[inline]
    pub fn texel(&self) -> Vec3 {
        let c = Vec3::new(
            f32::from(self.texel[0]),
            f32::from(self.texel[1]),
            f32::from(self.texel[2]),
        ) * (1.0 / 65535.0);
        c * c
    }
}

/// √c · 65535, rounded, per channel of a colour in [0, 1] (clamped; NaN becomes 0).
#[inline]
fn encode(c: Vec3) -> [u16; 3] {
    c.to_array()
        .map(|x| (x.clamp(0.0, 1.0).sqrt() * 65535.0).round() as u16)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_texel_encoding_keeps_half_float_precision() {
        for i in 0..=1000 {
            let c = i as f32 / 1000.0;
            let m = HitMaterial {
                texel: encode(Vec3::splat(c)),
                ..HitMaterial::from(MaterialRef {
                    kind: MaterialKind::TexturedDiffuse,
                    index: 0,
                })
            };
            let got = m.texel().x;
            let tol = 1.6e-5 * c.sqrt() + 1e-9;
            assert!((got - c).abs() <= tol, "{c}: {got}");
        }
        assert_eq!(encode(Vec3::new(1.0, 0.0, f32::NAN)), [65535, 0, 0]);
        assert_eq!(std::mem::size_of::<HitMaterial>(), 12);
    }
}
