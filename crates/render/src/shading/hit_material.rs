//! The material a shading kernel sees at a hit: the shape's [`MaterialRef`] plus what the hit
//! resolved of it (the texel of a textured material), so that BSDF dispatch needs no mesh.

use glam::Vec3;
use radiant_scene::{MaterialKind, MaterialRef, Scene};

/// A material's kind and row, and the texel the hit read for kinds that have one.
///
/// Invariant: for [`MaterialKind::TexturedDiffuse`], `texel` is the linear albedo (in [0, 1])
/// at the hit's uv; for every other kind it is zero and never read.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HitMaterial {
    /// Which table.
    pub kind: MaterialKind,
    /// Row in that table.
    pub index: u32,
    /// The texel at the hit (textured kinds only).
    pub texel: Vec3,
}

impl From<MaterialRef> for HitMaterial {
    /// A material with no texel (every kind that reads no texture).
    #[inline]
    fn from(m: MaterialRef) -> Self {
        Self {
            kind: m.kind,
            index: m.index,
            texel: Vec3::ZERO,
        }
    }
}

impl HitMaterial {
    /// Material `m` at barycentrics (u, v) of triangle `t`: only a textured kind does a
    /// lookup (a uv interpolation and a bilinear fetch); every other kind pays one compare.
    #[inline]
    pub fn at(scene: &Scene, m: MaterialRef, t: usize, u: f32, v: f32) -> Self {
        let mut hm = Self::from(m);
        if m.kind == MaterialKind::TexturedDiffuse {
            let uv = scene.mesh.uv(t, u, v);
            let table = &scene.materials;
            hm.texel = table.textured_diffuse[m.index as usize]
                .at(&table.textures, uv)
                .albedo;
        }
        hm
    }
}
