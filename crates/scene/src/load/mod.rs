//! The scene loaders, chosen by extension: `.xml` is a Mitsuba 3 scene ([`mitsuba`],
//! documented in `docs/mitsuba-import.md`); anything else is Radiant's TOML + OBJ/MTL format,
//! documented key by key in `docs/scene-format.md`. Every error names the file, the line or
//! key, and the problem.

pub mod exr_image;
mod files;
mod line_counter;
mod material_entry;
pub mod mitsuba;
mod mtl;
mod obj;
mod scene_file;
mod transform;
mod validate;

pub use files::{DiskFiles, FileSource, MAX_FILE_BYTES, MemoryFiles};
pub use material_entry::MIN_ALPHA;
pub use mtl::MIRROR_SHININESS;

use crate::camera::{Camera, CameraError, FovAxis};
use crate::error::SceneError;
use crate::material::{MaterialDesc, MaterialKind};
use crate::mesh::BARYCENTRIC_UVS;
use crate::scene::{BuildSceneError, Scene, SceneBuilder};
use crate::texture::{Bitmap, BitmapOptions, TexturedDiffuse};
use glam::{Mat3, Mat4, Vec2, Vec3};
use obj::{ObjFile, ObjShape, read_obj};
use radiant_geometry::{BuildPreset, Sphere};
use scene_file::{CameraSection, FovAxisName, MeshEntry, SceneFile, SphereEntry};
use std::collections::HashMap;
use std::path::Path;
use validate::check_radiance;

/// How to load a scene beyond its path.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct LoadOptions {
    /// Mitsuba scene parameters (`-D name=value`): each replaces the `<default>` of that name
    /// and is substituted for `$name`. TOML scenes take none.
    pub defines: Vec<(String, String)>,
    /// Substitute the nearest supported plugin for an unsupported one (grey diffuse for a
    /// BSDF), with a warning, instead of refusing the scene. Mitsuba scenes only.
    pub lenient: bool,
}

/// A loaded scene with the loader's warnings.
pub struct LoadedScene {
    /// The scene.
    pub scene: Scene,
    /// Every approximation or (lenient) substitution made, at the file and line it concerns,
    /// in the same form as an error.
    pub warnings: Vec<SceneError>,
}

/// Load the scene at `path` (Mitsuba XML for `.xml`, else TOML) with its mesh files, and
/// build its BVH.
pub fn load_scene(path: impl AsRef<Path>) -> Result<Scene, SceneError> {
    load_scene_from(path.as_ref(), &DiskFiles)
}

/// [`load_scene`], reading every file through `files`.
pub fn load_scene_from(path: &Path, files: &dyn FileSource) -> Result<Scene, SceneError> {
    load_scene_with_from(path, &LoadOptions::default(), files).map(|l| l.scene)
}

/// [`load_scene`] with `options`, returning the warnings too.
pub fn load_scene_with(
    path: impl AsRef<Path>,
    options: &LoadOptions,
) -> Result<LoadedScene, SceneError> {
    load_scene_with_from(path.as_ref(), options, &DiskFiles)
}

/// [`load_scene_with`], reading every file through `files`.
pub fn load_scene_with_from(
    path: &Path,
    options: &LoadOptions,
    files: &dyn FileSource,
) -> Result<LoadedScene, SceneError> {
    let is_xml = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("xml"));
    if is_xml {
        return mitsuba::load_mitsuba(path, options, files);
    }
    if let Some((name, _)) = options.defines.first() {
        return Err(SceneError::file(
            path,
            format!("`-D {name}=...`: parameters apply only to Mitsuba (.xml) scenes"),
        ));
    }
    load_toml(path, files).map(|scene| LoadedScene {
        scene,
        warnings: Vec::new(),
    })
}

/// The environment map of `[environment]` in scene file `path`: `file` (OpenEXR, relative to
/// the scene file) times `scale`, turned by `rotate`; every error names its key.
fn environment_of(
    path: &Path,
    entry: &scene_file::EnvironmentEntry,
    files: &dyn FileSource,
) -> Result<crate::environment::EnvironmentMap, SceneError> {
    let file = path.parent().unwrap_or(Path::new("")).join(&entry.file);
    let at_file = |m: String| SceneError::key(path, "environment.file", m);
    let bytes = files
        .read(&file)
        .map_err(|e| at_file(format!("cannot read `{}`: {e}", file.display())))?;
    let (width, height, pixels) =
        exr_image::decode_exr(&bytes).map_err(|m| at_file(format!("`{}`: {m}", file.display())))?;
    let rotation = match &entry.rotate {
        None => glam::Mat3::IDENTITY,
        Some(r) => glam::Mat3::from_quat(
            transform::rotation_of(r)
                .map_err(|(_, m)| SceneError::key(path, "environment.rotate", m))?,
        ),
    };
    let scale = entry.scale.unwrap_or(1.0);
    crate::environment::EnvironmentMap::new(width, height, &pixels, scale, rotation).map_err(|e| {
        let key = match e {
            crate::environment::EnvironmentError::BadScale(_) => "environment.scale",
            _ => "environment.file",
        };
        SceneError::key(path, key, format!("`{}`: {e}", file.display()))
    })
}

/// The TOML loader.
fn load_toml(path: &Path, files: &dyn FileSource) -> Result<Scene, SceneError> {
    let bytes = files
        .read(path)
        .map_err(|e| SceneError::file(path, format!("cannot read scene file: {e}")))?;
    let text = std::str::from_utf8(&bytes)
        .map_err(|e| SceneError::file(path, format!("is not UTF-8 text: {e}")))?;
    let parsed: SceneFile = toml::from_str(text).map_err(|e| toml_error(path, text, &e))?;
    let camera = camera_of(path, &parsed.camera)?;
    parsed
        .render
        .check_filter()
        .map_err(|(key, m)| SceneError::key(path, format!("render.{key}"), m))?;
    let background = match parsed.background {
        Some(b) => {
            let b = Vec3::from(b);
            check_radiance(b).map_err(|m| SceneError::key(path, "background", m))?;
            Some(b)
        }
        None => None,
    };
    let dir = path.parent().unwrap_or(Path::new(""));
    let objs = parsed
        .mesh
        .iter()
        .map(|m| read_obj(&dir.join(&m.file), files))
        .collect::<Result<Vec<_>, _>>()?;
    let catalogue = Catalogue::new(path, &parsed, &objs)?;
    let mut builder = SceneBuilder::default();
    let mut ids: HashMap<String, u32> = HashMap::new();
    for (i, (entry, obj)) in parsed.mesh.iter().zip(&objs).enumerate() {
        let obj_path = dir.join(&entry.file);
        let placement = placement_of(path, i, entry)?;
        for shape in &obj.shapes {
            let name = material_name(path, i, entry, obj, shape, &catalogue)?;
            let material = catalogue.id(&name, &mut builder, &mut ids, files)?;
            let emission = catalogue.emission[&name];
            add_shape(
                &mut builder,
                &obj_path,
                shape,
                &placement,
                material,
                emission,
                &name,
            )?;
        }
    }
    for (i, entry) in parsed.sphere.iter().enumerate() {
        add_sphere(path, i, entry, &catalogue, &mut builder, &mut ids, files)?;
    }
    if let Some(entry) = &parsed.environment {
        let map = environment_of(path, entry, files)?;
        builder.lights.push_environment(map).map_err(|e| {
            SceneError::key(
                path,
                "environment",
                format!("the environment map {}", e.reason()),
            )
        })?;
    }
    builder
        .build(
            path.to_path_buf(),
            camera,
            background,
            parsed.render,
            BuildPreset::Medium,
        )
        .map_err(|e| match e {
            BuildSceneError::Empty => {
                SceneError::key(path, "mesh", "the scene has no triangles or spheres")
            }
            BuildSceneError::Geometry(g) => {
                SceneError::file(path, format!("cannot build the BVH: {g}"))
            }
            BuildSceneError::Instancing(g) => {
                SceneError::file(path, format!("cannot build the instances: {g}"))
            }
        })
}

/// A toml/serde error, at the line its span starts on.
fn toml_error(path: &Path, text: &str, e: &toml::de::Error) -> SceneError {
    let message = e.message().trim().to_owned();
    match e.span() {
        Some(span) => {
            let line = text[..span.start.min(text.len())].matches('\n').count() + 1;
            SceneError::line(path, line, message)
        }
        None => SceneError::file(path, message),
    }
}

fn camera_of(path: &Path, c: &CameraSection) -> Result<Camera, SceneError> {
    let axis = match c.fov_axis {
        FovAxisName::X => FovAxis::X,
        FovAxisName::Y => FovAxis::Y,
    };
    let [position, look_at, up] = [c.position, c.look_at, c.up].map(Vec3::from);
    Camera::new(position, look_at, up, c.fov, axis, c.resolution).map_err(|e| {
        let key = match e {
            CameraError::Resolution(_) => "camera.resolution",
            CameraError::FieldOfView(_) => "camera.fov",
            CameraError::DegenerateBasis | CameraError::Projection(_) | CameraError::Crop(..) => {
                "camera"
            }
        };
        SceneError::key(path, key, e.to_string())
    })
}

/// Every material a scene can refer to, by name, with its emission; filed into the builder's
/// table only when a shape first uses it, so unused materials cost nothing.
struct Catalogue {
    desc: HashMap<String, (MaterialDesc, bool)>,
    emission: HashMap<String, Option<(Vec3, bool)>>,
    /// The `reflectance_texture` of a material, as (scene file, texture path).
    texture: HashMap<String, (std::path::PathBuf, std::path::PathBuf)>,
}

/// Name of the material given to shapes that have none.
const DEFAULT_MATERIAL: &str = "default";

impl Catalogue {
    fn new(path: &Path, parsed: &SceneFile, objs: &[ObjFile]) -> Result<Self, SceneError> {
        let mut base: HashMap<String, mtl::MtlMaterial> = HashMap::new();
        for obj in objs {
            for (m, file) in &obj.materials {
                if !base.contains_key(&m.name) {
                    base.insert(m.name.clone(), mtl::map_mtl(file, m)?);
                }
            }
        }
        let mut desc = HashMap::new();
        let mut emission = HashMap::new();
        let mut texture = HashMap::new();
        let dir = path.parent().unwrap_or(Path::new(""));
        for (name, m) in &base {
            desc.insert(name.clone(), (m.desc, false));
            emission.insert(name.clone(), m.emission.map(|le| (le, false)));
        }
        for (name, entry) in &parsed.materials {
            let key = |k: &str| {
                if k.is_empty() {
                    format!("materials.{name}")
                } else {
                    format!("materials.{name}.{k}")
                }
            };
            let mtl = base.get(name);
            let d = material_entry::desc_from_entry(entry, mtl.map(|m| m.desc))
                .map_err(|(k, m)| SceneError::key(path, key(&k), m))?;
            let le = match entry.emission {
                Some(le) => {
                    let le = Vec3::from(le);
                    check_radiance(le).map_err(|m| SceneError::key(path, key("emission"), m))?;
                    (le.max_element() > 0.0).then_some(le)
                }
                None => mtl.and_then(|m| m.emission),
            };
            desc.insert(name.clone(), (d, entry.one_sided.unwrap_or(false)));
            if let Some(file) = &entry.reflectance_texture {
                texture.insert(name.clone(), (path.to_path_buf(), dir.join(file)));
            }
            emission.insert(
                name.clone(),
                le.map(|le| (le, entry.two_sided.unwrap_or(false))),
            );
        }
        if !desc.contains_key(DEFAULT_MATERIAL) {
            let grey = MaterialDesc::Diffuse(crate::bsdf::Diffuse {
                albedo: Vec3::splat(0.5),
            });
            desc.insert(DEFAULT_MATERIAL.to_owned(), (grey, false));
            emission.insert(DEFAULT_MATERIAL.to_owned(), None);
        }
        Ok(Self {
            desc,
            emission,
            texture,
        })
    }

    /// The global id of `name`, filing it into the table on first use (reading its texture,
    /// if it has one, only then).
    fn id(
        &self,
        name: &str,
        builder: &mut SceneBuilder,
        ids: &mut HashMap<String, u32>,
        files: &dyn FileSource,
    ) -> Result<u32, SceneError> {
        if let Some(&id) = ids.get(name) {
            return Ok(id);
        }
        let (mut desc, one_sided) = self.desc[name];
        if let Some((scene, file)) = self.texture.get(name) {
            let key = format!("materials.{name}.reflectance_texture");
            let bytes = files.read(file).map_err(|e| {
                SceneError::key(
                    scene,
                    &key,
                    format!("cannot read `{}`: {e}", file.display()),
                )
            })?;
            let bitmap = Bitmap::from_file_bytes(&bytes, BitmapOptions::default())
                .map_err(|e| SceneError::key(scene, &key, format!("`{}`: {e}", file.display())))?;
            let texture = builder.materials.push_texture(bitmap);
            desc = MaterialDesc::TexturedDiffuse(TexturedDiffuse { texture });
        }
        let id = builder.materials.push(name, desc, one_sided);
        ids.insert(name.to_owned(), id);
        Ok(id)
    }
}

/// `[[sphere]]` entry `i`: its centre and radius checked (naming the key), its material filed.
fn add_sphere(
    path: &Path,
    i: usize,
    entry: &SphereEntry,
    catalogue: &Catalogue,
    builder: &mut SceneBuilder,
    ids: &mut HashMap<String, u32>,
    files: &dyn FileSource,
) -> Result<(), SceneError> {
    let key = |k: &str| format!("sphere[{i}].{k}");
    let center = Vec3::from(entry.center);
    if !center.is_finite() {
        return Err(SceneError::key(
            path,
            key("center"),
            format!("must be finite, got {center}"),
        ));
    }
    let radius = entry.radius;
    if !(radius.is_finite() && radius > 0.0) {
        return Err(SceneError::key(
            path,
            key("radius"),
            format!("must be finite and > 0, got {radius}"),
        ));
    }
    let sphere = Sphere { center, radius };
    if !sphere.is_valid() {
        return Err(SceneError::key(
            path,
            key("radius"),
            "the sphere's bounds overflow f32",
        ));
    }
    let name = entry
        .material
        .clone()
        .unwrap_or_else(|| DEFAULT_MATERIAL.to_owned());
    if !catalogue.desc.contains_key(&name) {
        return Err(SceneError::key(
            path,
            key("material"),
            format!("no material named `{name}`"),
        ));
    }
    let material = catalogue.id(&name, builder, ids, files)?;
    let emission = catalogue.emission[&name];
    builder
        .add_sphere(
            &format!("sphere[{i}]"),
            sphere,
            entry.flip_normals,
            material,
            emission,
        )
        .map_err(|e| SceneError::key(path, key(""), format!("the sphere light {}", e.reason())))?;
    Ok(())
}

fn material_name(
    path: &Path,
    i: usize,
    entry: &MeshEntry,
    obj: &ObjFile,
    shape: &ObjShape,
    catalogue: &Catalogue,
) -> Result<String, SceneError> {
    let name = match (&entry.material, shape.material) {
        (Some(name), _) => name.clone(),
        (None, Some(m)) => obj
            .materials
            .get(m)
            .map_or(DEFAULT_MATERIAL.to_owned(), |(m, _)| m.name.clone()),
        (None, None) => DEFAULT_MATERIAL.to_owned(),
    };
    if catalogue.desc.contains_key(&name) {
        Ok(name)
    } else {
        Err(SceneError::key(
            path,
            format!("mesh[{i}].material"),
            format!("no material is called `{name}`"),
        ))
    }
}

/// How a mesh entry places its OBJ in the world.
struct Placement {
    matrix: Mat4,
    normal_matrix: Mat3,
    mirrored: bool,
}

fn placement_of(path: &Path, i: usize, entry: &MeshEntry) -> Result<Placement, SceneError> {
    let matrix = match &entry.transform {
        Some(t) => transform::matrix_of(t).map_err(|(k, m)| {
            let key = if k.is_empty() {
                format!("mesh[{i}].transform")
            } else {
                format!("mesh[{i}].transform.{k}")
            };
            SceneError::key(path, key, m)
        })?,
        None => Mat4::IDENTITY,
    };
    let linear = Mat3::from_mat4(matrix);
    Ok(Placement {
        matrix,
        normal_matrix: linear.inverse().transpose(),
        mirrored: linear.determinant() < 0.0,
    })
}

fn add_shape(
    builder: &mut SceneBuilder,
    obj_path: &Path,
    shape: &ObjShape,
    placement: &Placement,
    material: u32,
    emission: Option<(Vec3, bool)>,
    material_name: &str,
) -> Result<(), SceneError> {
    let positions: Vec<Vec3> = shape
        .positions
        .iter()
        .map(|&p| placement.matrix.transform_point3(p))
        .collect();
    if let Some(v) = positions.iter().position(|p| !p.is_finite()) {
        return Err(SceneError::key(
            obj_path,
            format!("o {}", shape.name),
            format!(
                "vertex {} is not finite after the transform: {}",
                v + 1,
                shape.positions[v]
            ),
        ));
    }
    let normals: Vec<Vec3> = shape
        .normals
        .iter()
        .map(|&n| {
            let n = (placement.normal_matrix * n).normalize_or_zero();
            if n.is_finite() { n } else { Vec3::ZERO }
        })
        .collect();
    let indices: Vec<[u32; 3]> = if placement.mirrored {
        shape.indices.iter().map(|&[a, b, c]| [a, c, b]).collect()
    } else {
        shape.indices.clone()
    };
    let id = builder
        .add_shape(
            &shape.name,
            &positions,
            &normals,
            &indices,
            material,
            emission,
        )
        .map_err(|e| {
            let reason = e.reason();
            SceneError::key(
                obj_path,
                format!("o {}", shape.name),
                format!("is an emitter (material `{material_name}`) but {reason}"),
            )
        })?;
    if builder.materials.refs[material as usize].kind == MaterialKind::TexturedDiffuse {
        builder.set_uvs(id, &obj_corner_uvs(shape, placement.mirrored));
    }
    Ok(())
}

/// The corner uvs of an OBJ shape's triangles for a texture lookup: `vt` with v flipped
/// (1 − v: OBJ's v runs up from the image's bottom, a bitmap's v down from its top, as in
/// Mitsuba's `flip_tex_coords`), or barycentric without `vt`; corners 1 and 2 swapped like
/// the indices of a mirrored placement.
fn obj_corner_uvs(shape: &ObjShape, mirrored: bool) -> Vec<[Vec2; 3]> {
    let given = shape.texcoords.len() == shape.positions.len();
    shape
        .indices
        .iter()
        .map(|t| {
            let [a, b, c] = if given {
                t.map(|i| {
                    let vt = shape.texcoords[i as usize];
                    Vec2::new(vt.x, 1.0 - vt.y)
                })
            } else {
                BARYCENTRIC_UVS
            };
            if mirrored { [a, c, b] } else { [a, b, c] }
        })
        .collect()
}

#[cfg(test)]
mod tests;
