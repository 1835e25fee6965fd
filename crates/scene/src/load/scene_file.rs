//! The TOML scene format, as serde types (every key is documented in docs/scene-format.md).

use crate::render_defaults::RenderDefaults;
use serde::Deserialize;
use std::collections::BTreeMap;

/// A whole scene file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    /// `[camera]`.
    pub camera: CameraSection,
    /// `[render]`.
    #[serde(default)]
    pub render: RenderDefaults,
    /// `[[mesh]]`, in order.
    #[serde(default)]
    pub mesh: Vec<MeshEntry>,
    /// `[[sphere]]`, in order.
    #[serde(default)]
    pub sphere: Vec<SphereEntry>,
    /// `[materials.NAME]`, by name.
    #[serde(default)]
    pub materials: BTreeMap<String, MaterialEntry>,
    /// `background = [r, g, b]`.
    pub background: Option<[f32; 3]>,
    /// `[environment]`: an environment map.
    pub environment: Option<EnvironmentEntry>,
}

/// `[environment]`: a latitude-longitude OpenEXR environment map, as Mitsuba's `envmap`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentEntry {
    /// OpenEXR path, relative to the scene file.
    pub file: String,
    /// Radiance scale (default 1; > 0).
    pub scale: Option<f32>,
    /// Rotation of the map's frame into the world (default none).
    pub rotate: Option<RotateEntry>,
}

/// `[camera]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraSection {
    /// Centre of projection.
    pub position: [f32; 3],
    /// A point the camera looks at.
    pub look_at: [f32; 3],
    /// Up direction (default +y).
    #[serde(default = "default_up")]
    pub up: [f32; 3],
    /// Field of view, degrees.
    pub fov: f32,
    /// `"x"` (default) or `"y"`.
    #[serde(default)]
    pub fov_axis: FovAxisName,
    /// `[width, height]` in pixels.
    pub resolution: [u32; 2],
}

fn default_up() -> [f32; 3] {
    [0.0, 1.0, 0.0]
}

/// `fov_axis` spelling.
#[derive(Clone, Copy, Debug, Default, Deserialize)]
pub enum FovAxisName {
    /// Horizontal.
    #[default]
    #[serde(rename = "x")]
    X,
    /// Vertical.
    #[serde(rename = "y")]
    Y,
}

/// `[[mesh]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshEntry {
    /// OBJ path, relative to the scene file.
    pub file: String,
    /// A material name that replaces the OBJ's materials for this mesh.
    pub material: Option<String>,
    /// Placement in the world.
    pub transform: Option<TransformEntry>,
}

/// `[[sphere]]`: an analytic sphere.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SphereEntry {
    /// Centre (world units).
    pub center: [f32; 3],
    /// Radius (world units), finite and > 0.
    pub radius: f32,
    /// A material name (default `default`); an emitting material makes it a sphere light.
    pub material: Option<String>,
    /// Whether the front (emitting side, outside of a one-sided material) faces inwards
    /// (default false).
    #[serde(default)]
    pub flip_normals: bool,
}

/// `transform = { ... }`: either `matrix`, or any of `scale`, `rotate`, `translate` applied in
/// that order.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TransformEntry {
    /// Row-major 4×4 matrix acting on column vectors.
    pub matrix: Option<[[f32; 4]; 4]>,
    /// Uniform (`2.0`) or per-axis (`[1, 2, 1]`) scale.
    pub scale: Option<ScaleEntry>,
    /// Rotation about an axis through the origin.
    pub rotate: Option<RotateEntry>,
    /// Translation.
    pub translate: Option<[f32; 3]>,
}

/// A uniform or per-axis scale.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub enum ScaleEntry {
    /// The same factor on every axis.
    Uniform(f32),
    /// One factor per axis.
    PerAxis([f32; 3]),
}

/// `rotate = { axis = [x, y, z], angle = degrees }` (counter-clockwise looking down the axis).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotateEntry {
    /// Rotation axis (need not be unit length).
    pub axis: [f32; 3],
    /// Angle in degrees.
    pub angle: f32,
}

/// `[materials.NAME]`: every key optional; see docs/scene-format.md for which apply to which
/// `type`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialEntry {
    /// `diffuse`, `rough_conductor`, `conductor`, `dielectric`, `thin_dielectric`, `plastic` or
    /// `rough_plastic`; omitted to patch the MTL material of the same name.
    #[serde(rename = "type")]
    pub kind: Option<String>,
    /// Diffuse reflectance (of a plastic: its base's, default 0.5).
    pub albedo: Option<[f32; 3]>,
    /// A PNG or JPEG (relative to the scene file) whose sRGB pixels are the diffuse
    /// reflectance, read at the OBJ's `vt` coordinates (instead of `albedo`).
    pub reflectance_texture: Option<String>,
    /// `ggx` (default) or `beckmann`.
    pub distribution: Option<String>,
    /// Microfacet roughness α in [1e-4, 1].
    pub alpha: Option<f32>,
    /// Real part of the conductor's complex index of refraction, per channel.
    pub eta: Option<[f32; 3]>,
    /// Imaginary part (absorption), per channel.
    pub k: Option<[f32; 3]>,
    /// `conductor` (default when eta and k are given) or `none` (Fresnel = 1).
    pub fresnel: Option<String>,
    /// Scale on the specular reflection, default 1.
    pub specular_reflectance: Option<[f32; 3]>,
    /// A dielectric's or plastic's interior index of refraction (default 1.5046, BK7 glass, for
    /// dielectrics; 1.49, polypropylene, for plastics).
    pub int_ior: Option<f32>,
    /// A dielectric's or plastic's exterior index of refraction (default 1.000277, air).
    pub ext_ior: Option<f32>,
    /// Scale on a dielectric's transmission, default 1.
    pub specular_transmittance: Option<[f32; 3]>,
    /// A plastic's `nonlinear` colour shift of internal scattering (default false).
    pub nonlinear: Option<bool>,
    /// Emitted radiance Le, making every shape with this material an area light.
    pub emission: Option<[f32; 3]>,
    /// Whether the light emits from both faces (default false: the counter-clockwise front).
    pub two_sided: Option<bool>,
    /// Whether the BSDF is black from the back (default false: shading flips to the viewer).
    pub one_sided: Option<bool>,
}
