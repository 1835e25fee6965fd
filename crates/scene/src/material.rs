//! Materials stored per kind, so that only kinds present in a scene get work.

use crate::bsdf::{
    Conductor, Dielectric, Diffuse, Plastic, RoughConductor, RoughDielectric, RoughPlastic,
    ThinDielectric,
};
use crate::texture::{Bitmap, TexturedDiffuse};
use glam::Vec3;

/// The kinds of material Radiant shades. Each kind has its own table and shading kernel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[repr(u8)]
pub enum MaterialKind {
    /// Lambertian reflection ([`Diffuse`]).
    Diffuse = 0,
    /// Microfacet conductor, GGX or Beckmann ([`RoughConductor`]).
    RoughConductor = 1,
    /// Smooth mirror, a Dirac delta ([`Conductor`]).
    Conductor = 2,
    /// Lambertian reflection with a bitmap albedo ([`TexturedDiffuse`]).
    TexturedDiffuse = 3,
    /// Smooth glass: Fresnel reflection or refraction, deltas ([`Dielectric`]).
    Dielectric = 4,
    /// A thin pane: reflection or straight through, deltas ([`ThinDielectric`]).
    ThinDielectric = 5,
    /// Smooth plastic: a delta mirror lobe and a diffuse lobe ([`Plastic`]).
    Plastic = 6,
    /// Rough plastic: a microfacet lobe and a diffuse lobe ([`RoughPlastic`]).
    RoughPlastic = 7,
    /// Rough glass: microfacet reflection and transmission ([`RoughDielectric`]).
    RoughDielectric = 8,
}

impl MaterialKind {
    /// Every kind, in table order.
    pub const ALL: [MaterialKind; 9] = [
        Self::Diffuse,
        Self::RoughConductor,
        Self::Conductor,
        Self::TexturedDiffuse,
        Self::Dielectric,
        Self::ThinDielectric,
        Self::Plastic,
        Self::RoughPlastic,
        Self::RoughDielectric,
    ];

    /// Whether light passes through surfaces of this kind: their BSDF samples may leave below
    /// the surface (wi.z < 0), and they are never one-sided.
    #[inline]
    pub fn transmits(self) -> bool {
        matches!(
            self,
            Self::Dielectric | Self::ThinDielectric | Self::RoughDielectric
        )
    }

    /// The kind's name as scene files spell it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Diffuse => "diffuse",
            Self::RoughConductor => "rough_conductor",
            Self::Conductor => "conductor",
            Self::TexturedDiffuse => "textured_diffuse",
            Self::Dielectric => "dielectric",
            Self::ThinDielectric => "thin_dielectric",
            Self::Plastic => "plastic",
            Self::RoughPlastic => "rough_plastic",
            Self::RoughDielectric => "rough_dielectric",
        }
    }
}

/// A material's kind and its row in that kind's table.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct MaterialRef {
    /// Which table.
    pub kind: MaterialKind,
    /// Row in that table.
    pub index: u32,
}

impl MaterialRef {
    /// The reference that shades a surface of this material seen from its front (`front`, the
    /// outside) or its back: a dielectric's (smooth or rough) back is the row after its front
    /// (its inside, [`Dielectric::seen_from_inside`], [`RoughDielectric::seen_from_inside`]);
    /// every other kind is the same from both sides.
    #[inline]
    pub fn seen_from(self, front: bool) -> Self {
        let two_rows = matches!(
            self.kind,
            MaterialKind::Dielectric | MaterialKind::RoughDielectric
        );
        if front || !two_rows {
            self
        } else {
            Self {
                index: self.index + 1,
                ..self
            }
        }
    }
}

/// One material as a loader describes it, before it is filed into its kind's table.
// A rough plastic carries its 64-entry coating table: this is a load-time value, filed into
// per-kind columns, so its size costs nothing per hit.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MaterialDesc {
    /// A Lambertian surface.
    Diffuse(Diffuse),
    /// A rough conductor.
    RoughConductor(RoughConductor),
    /// A smooth mirror.
    Conductor(Conductor),
    /// A Lambertian surface with a bitmap albedo.
    TexturedDiffuse(TexturedDiffuse),
    /// Smooth glass, as seen from its front (outside).
    Dielectric(Dielectric),
    /// A thin pane.
    ThinDielectric(ThinDielectric),
    /// A smooth plastic.
    Plastic(Plastic),
    /// A rough plastic.
    RoughPlastic(RoughPlastic),
    /// Rough glass, as seen from its front (outside).
    RoughDielectric(RoughDielectric),
}

impl MaterialDesc {
    /// A smooth dielectric interface, or a thin one (a pane) when `thin`: both loaders read
    /// the same three parameters for the two.
    pub fn glass(
        thin: bool,
        eta: f32,
        specular_reflectance: Vec3,
        specular_transmittance: Vec3,
    ) -> Self {
        if thin {
            Self::ThinDielectric(ThinDielectric {
                eta,
                specular_reflectance,
                specular_transmittance,
            })
        } else {
            Self::Dielectric(Dielectric {
                eta,
                specular_reflectance,
                specular_transmittance,
            })
        }
    }

    /// The kind of this material.
    pub fn kind(&self) -> MaterialKind {
        match self {
            Self::Diffuse(_) => MaterialKind::Diffuse,
            Self::RoughConductor(_) => MaterialKind::RoughConductor,
            Self::Conductor(_) => MaterialKind::Conductor,
            Self::TexturedDiffuse(_) => MaterialKind::TexturedDiffuse,
            Self::Dielectric(_) => MaterialKind::Dielectric,
            Self::ThinDielectric(_) => MaterialKind::ThinDielectric,
            Self::Plastic(_) => MaterialKind::Plastic,
            Self::RoughPlastic(_) => MaterialKind::RoughPlastic,
            Self::RoughDielectric(_) => MaterialKind::RoughDielectric,
        }
    }
}

/// [`MaterialTable::normal_map`] of a material without a normal map.
pub const NO_NORMAL_MAP: u32 = u32::MAX;

/// The opacity of Mitsuba's `mask` around a material: where a ray meets the surface it is
/// scattered by the material with probability equal to the opacity, and passes straight through
/// otherwise (Mitsuba 3.9.1 `src/bsdfs/mask.cpp`: the nested BSDF times the opacity plus a
/// null component of weight 1 − opacity).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Opacity {
    /// No mask: every hit scatters.
    Opaque,
    /// A constant in [0, 1].
    Constant(f32),
    /// A bitmap's value at the hit's uv (an index into [`MaterialTable::textures`]): its grey
    /// value, or the luminance of an RGB one (Mitsuba's `eval_1`), clamped to [0, 1].
    Texture(u32),
}

/// Every material of a scene: a name and reference per global material id, and one table per
/// kind.
///
/// Invariants: `names`, `refs`, `one_sided`, `normal_map` and `opacity` have one entry per
/// global id; every `normal_map` entry is [`NO_NORMAL_MAP`] or indexes `textures`, and so does
/// every [`Opacity::Texture`]; `refs[i]` indexes
/// the table of its kind; every `textured_diffuse[i].texture` indexes `textures`. A material
/// that is `one_sided` is black seen from its back face; otherwise shading flips to the side of
/// wo (the default). Transmissive kinds are never one-sided. The dielectric table has two rows
/// per material, its front (outside) at the even row `refs` points to and its back (inside)
/// after it ([`MaterialRef::seen_from`]); so has the rough-dielectric table.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MaterialTable {
    /// Material names, by global id.
    pub names: Vec<String>,
    /// Kind and row, by global id.
    pub refs: Vec<MaterialRef>,
    /// Whether the BSDF is one-sided, by global id.
    pub one_sided: Vec<bool>,
    /// The tangent-space normal map perturbing the shading frame (Mitsuba's `normalmap`), an
    /// index into `textures`, or [`NO_NORMAL_MAP`], by global id.
    pub normal_map: Vec<u32>,
    /// The opacity of a `mask` around the material ([`Opacity::Opaque`] without one), by
    /// global id.
    pub opacity: Vec<Opacity>,
    /// Whether some material was given a mask ([`MaterialTable::set_opacity`]).
    pub masked: bool,
    /// The diffuse table.
    pub diffuse: Vec<Diffuse>,
    /// The rough-conductor table.
    pub rough_conductor: Vec<RoughConductor>,
    /// The mirror table.
    pub conductor: Vec<Conductor>,
    /// The textured-diffuse table.
    pub textured_diffuse: Vec<TexturedDiffuse>,
    /// The bitmaps textured materials read (empty in scenes without textures).
    pub textures: Vec<Bitmap>,
    /// The dielectric table: two rows per material, front then back.
    pub dielectric: Vec<Dielectric>,
    /// The thin-dielectric table.
    pub thin_dielectric: Vec<ThinDielectric>,
    /// The smooth-plastic table.
    pub plastic: Vec<Plastic>,
    /// The rough-plastic table.
    pub rough_plastic: Vec<RoughPlastic>,
    /// The rough-dielectric table: two rows per material, front then back.
    pub rough_dielectric: Vec<RoughDielectric>,
}

impl MaterialTable {
    /// Files `desc` under `name` and returns its global id. `one_sided` is ignored for
    /// transmissive kinds: light passes through them from both sides.
    pub fn push(&mut self, name: &str, desc: MaterialDesc, one_sided: bool) -> u32 {
        let index = match desc {
            MaterialDesc::Diffuse(m) => push_row(&mut self.diffuse, m),
            MaterialDesc::RoughConductor(m) => push_row(&mut self.rough_conductor, m),
            MaterialDesc::Conductor(m) => push_row(&mut self.conductor, m),
            MaterialDesc::TexturedDiffuse(m) => push_row(&mut self.textured_diffuse, m),
            MaterialDesc::Dielectric(m) => {
                let front = push_row(&mut self.dielectric, m);
                push_row(&mut self.dielectric, m.seen_from_inside());
                front
            }
            MaterialDesc::ThinDielectric(m) => push_row(&mut self.thin_dielectric, m),
            MaterialDesc::Plastic(m) => push_row(&mut self.plastic, m),
            MaterialDesc::RoughPlastic(m) => push_row(&mut self.rough_plastic, m),
            MaterialDesc::RoughDielectric(m) => {
                let front = push_row(&mut self.rough_dielectric, m);
                push_row(&mut self.rough_dielectric, m.seen_from_inside());
                front
            }
        };
        self.names.push(name.to_owned());
        self.refs.push(MaterialRef {
            kind: desc.kind(),
            index,
        });
        self.one_sided.push(one_sided && !desc.kind().transmits());
        self.normal_map.push(NO_NORMAL_MAP);
        self.opacity.push(Opacity::Opaque);
        (self.names.len() - 1) as u32
    }

    /// Give material `id` the normal map `texture` (an index into `textures`).
    pub fn set_normal_map(&mut self, id: u32, texture: u32) {
        self.normal_map[id as usize] = texture;
    }

    /// Give material `id` the opacity `opacity` (Mitsuba's `mask`).
    pub fn set_opacity(&mut self, id: u32, opacity: Opacity) {
        self.opacity[id as usize] = opacity;
        self.masked |= opacity != Opacity::Opaque;
    }

    /// Whether hits on material `id` need more than the material itself: a normal map or a
    /// mask (the one test a hit pays for both, `radiant_render`'s `surface_from`).
    pub fn is_adapted(&self, id: u32) -> bool {
        self.normal_map[id as usize] != NO_NORMAL_MAP
            || self.opacity[id as usize] != Opacity::Opaque
    }

    /// Number of materials of `kind`.
    pub fn count(&self, kind: MaterialKind) -> usize {
        match kind {
            MaterialKind::Diffuse => self.diffuse.len(),
            MaterialKind::RoughConductor => self.rough_conductor.len(),
            MaterialKind::Conductor => self.conductor.len(),
            MaterialKind::TexturedDiffuse => self.textured_diffuse.len(),
            MaterialKind::Dielectric => self.dielectric.len() / 2,
            MaterialKind::ThinDielectric => self.thin_dielectric.len(),
            MaterialKind::Plastic => self.plastic.len(),
            MaterialKind::RoughPlastic => self.rough_plastic.len(),
            MaterialKind::RoughDielectric => self.rough_dielectric.len() / 2,
        }
    }

    /// The kinds that have at least one material: the only kinds whose code a render runs.
    pub fn kinds_present(&self) -> Vec<MaterialKind> {
        MaterialKind::ALL
            .into_iter()
            .filter(|&k| self.count(k) > 0)
            .collect()
    }

    /// The global id of the material called `name`.
    pub fn id_of(&self, name: &str) -> Option<u32> {
        self.names.iter().position(|n| n == name).map(|i| i as u32)
    }
}

impl MaterialTable {
    /// Files a bitmap for textured materials to read; returns its index in `textures`.
    pub fn push_texture(&mut self, bitmap: Bitmap) -> u32 {
        push_row(&mut self.textures, bitmap)
    }
}

fn push_row<T>(table: &mut Vec<T>, row: T) -> u32 {
    table.push(row);
    (table.len() - 1) as u32
}
