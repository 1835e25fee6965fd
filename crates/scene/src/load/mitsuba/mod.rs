//! The Mitsuba 3 XML scene importer (scene version 2.x or 3.x). Every plugin and parameter is
//! listed in `docs/mitsuba-import.md` as supported, approximated or refused; every error names
//! the file, the line, the plugin and what is wrong.
//!
//! - `xml`: the element tree, with `<include>` expanded; `defaults`: `$name` parameters;
//! - `refs`: ids and `<ref>`; `props`: typed parameters; `transform`: `<transform>`;
//! - `shapes` (with `primitives`, `ply` and `serialized`), `bsdfs` (with `metals`, `iors` and `bitmap`),
//!   `emitters` (with `envmap`), `sensor`, `integrator`: the plugins; `errors`: refusals, substitutions and
//!   warnings.

mod bitmap;
mod bsdfs;
mod defaults;
mod emitters;
mod envmap;
mod errors;
mod groups;
mod integrator;
mod iors;
mod metals;
mod ply;
mod primitives;
mod props;
mod refs;
mod sensor;
mod serialized;
mod shapes;
mod transform;
mod values;
mod xml;

pub use primitives::{SPHERE_RINGS, SPHERE_SEGMENTS};
pub use serialized::{SERIALIZED_HEADER, SerializedMesh, read_serialized};

use super::{LoadOptions, LoadedScene};
use crate::delta_light::DeltaLight;
use crate::environment::EnvironmentMap;
use crate::error::SceneError;
use crate::light::LightError;
use crate::load::files::FileSource;
use crate::material::{MaterialKind, NO_NORMAL_MAP, Opacity};
use crate::render_defaults::{Reconstruction, RenderDefaults, RouletteChoice};
use crate::scene::{BuildSceneError, SceneBuilder};
use bitmap::TextureSink;
use bsdfs::{DEFAULT_EMITTER_MATERIAL, DEFAULT_MATERIAL, Material, material_of};
use defaults::Parameters;
use emitters::TopLevelEmitter;
use errors::Diagnostics;
use glam::Vec3;
use integrator::{PathSettings, integrator_of};
use radiant_geometry::BuildPreset;
use refs::Objects;
use sensor::{SensorSetup, sensor_of};
use shapes::{WorldShape, shape_of};
use std::collections::HashMap;
use std::path::Path;
use xml::{Element, Reader};

/// Load the Mitsuba scene at `path` through `files`.
pub fn load_mitsuba(
    path: &Path,
    options: &LoadOptions,
    files: &dyn FileSource,
) -> Result<LoadedScene, SceneError> {
    let mut params = Parameters::new(&options.defines);
    let root = Reader::new(files).read_scene(path, &mut params, 0)?;
    check_version(&root)?;
    let objects = Objects::collect(&root)?;
    let mut notes = Diagnostics {
        lenient: options.lenient,
        warnings: Vec::new(),
    };
    let parts = top_level(&root, &objects, files, &mut notes)?;
    let sensor = parts.sensor.ok_or_else(|| {
        SceneError::file(
            path,
            "the scene has no <sensor>; add a <sensor type=\"perspective\">",
        )
    })?;
    let mut builder = SceneBuilder::default();
    let mut filed: HashMap<usize, u32> = HashMap::new();
    let mut sink = TextureSink {
        files,
        textures: Vec::new(),
        read: HashMap::new(),
    };
    for shape in &parts.shapes {
        add_shape(
            &mut builder,
            shape,
            &objects,
            &mut sink,
            &mut filed,
            &mut notes,
        )?;
    }
    // Each group's shapes as one contiguous run of mesh rows, then its instances.
    let mut group_index: HashMap<usize, u32> = HashMap::new();
    for group in &parts.groups {
        let index = builder.begin_group();
        for shape in &group.shapes {
            add_shape(
                &mut builder,
                shape,
                &objects,
                &mut sink,
                &mut filed,
                &mut notes,
            )?;
            let last = *builder.shapes.material.last().expect("a shape was added");
            if builder.materials.normal_map[last as usize] != NO_NORMAL_MAP {
                return Err(shape.el.error(format!(
                    "shape `{}`: a `normalmap` in a shape group is not supported",
                    shape.name
                )));
            }
        }
        builder.end_group();
        group_index.insert(group.el.uid, index);
    }
    for instance in &parts.instances {
        let group = group_index.get(&instance.group).ok_or_else(|| {
            instance
                .el
                .error("shape `instance`: its shape group is not at the top level of the scene")
        })?;
        builder.add_instance(*group, instance.to_world);
    }
    builder.materials.textures = sink.textures;
    if let Some((map, el)) = parts.environment {
        builder
            .lights
            .push_environment(*map)
            .map_err(|e| el.error(format!("emitter `envmap` {}", e.reason())))?;
    }
    for &(light, el) in &parts.delta {
        builder.lights.push_delta(light).map_err(|e| {
            el.error(format!(
                "emitter `{}` {}",
                el.attr("type").unwrap_or("?"),
                e.reason()
            ))
        })?;
    }
    let render = RenderDefaults {
        spp: Some(sensor.spp),
        max_depth: Some(parts.path.max_depth),
        rr: Some(RouletteChoice::Throughput),
        rr_start_depth: Some(parts.path.rr_depth),
        hide_emitters: Some(parts.path.hide_emitters),
        direct: parts.path.direct,
        pixel_filter: Some(sensor.pixel_filter.kind),
        filter_radius: sensor.pixel_filter.radius,
        filter_stddev: sensor.pixel_filter.stddev,
        filter_b: sensor.pixel_filter.b,
        filter_c: sensor.pixel_filter.c,
        filter_lobes: sensor.pixel_filter.lobes,
        reconstruction: Some(Reconstruction::Splat),
        sampler: sensor.sampler,
        ..RenderDefaults::default()
    };
    let scene = builder
        .build(
            path.to_path_buf(),
            sensor.camera,
            parts.background,
            render,
            BuildPreset::Medium,
        )
        .map_err(|e| match e {
            BuildSceneError::Empty => SceneError::file(path, "the scene has no shapes"),
            BuildSceneError::Geometry(g) => {
                SceneError::file(path, format!("cannot build the BVH: {g}"))
            }
            BuildSceneError::Instancing(g) => {
                SceneError::file(path, format!("cannot build the instances: {g}"))
            }
        })?;
    Ok(LoadedScene {
        scene,
        warnings: notes.warnings,
    })
}

/// Mitsuba 3 reads scene versions 2.x and 3.x; 0.x files use other parameter names.
fn check_version(root: &Element) -> Result<(), SceneError> {
    let version = root.required("version", "the scene")?;
    let major = version.split('.').next().unwrap_or("");
    match major.trim().parse::<u32>() {
        Ok(2 | 3) => Ok(()),
        Ok(m) if m < 2 => Err(root.error(format!(
            "scene version {version} is the Mitsuba 0.x format; convert it to version 3 \
             (Mitsuba 3 upgrades it on load and can write it back with its XML writer)"
        ))),
        _ => Err(root.error(format!(
            "scene version `{version}` is not supported; expected 2.x or 3.x"
        ))),
    }
}

/// What the top-level elements define.
struct Parts<'a> {
    shapes: Vec<WorldShape<'a>>,
    /// The shape groups, in document order.
    groups: Vec<groups::Group<'a>>,
    /// The instances, in document order.
    instances: Vec<groups::Instance<'a>>,
    sensor: Option<SensorSetup>,
    background: Option<Vec3>,
    /// The delta lights, with their elements (for messages).
    delta: Vec<(DeltaLight, &'a Element)>,
    /// The environment map, with its element.
    environment: Option<(Box<EnvironmentMap>, &'a Element)>,
    path: PathSettings,
}

fn top_level<'a>(
    root: &'a Element,
    objects: &Objects<'a>,
    files: &dyn FileSource,
    notes: &mut Diagnostics,
) -> Result<Parts<'a>, SceneError> {
    let mut parts = Parts {
        shapes: Vec::new(),
        groups: Vec::new(),
        instances: Vec::new(),
        sensor: None,
        background: None,
        delta: Vec::new(),
        environment: None,
        path: PathSettings::default(),
    };
    let mut integrator_seen = false;
    for el in &root.children {
        match el.tag.as_str() {
            "shape" if el.attr("type") == Some("shapegroup") => {
                parts
                    .groups
                    .push(groups::group_of(el, objects, files, notes)?);
            }
            "shape" if el.attr("type") == Some("instance") => {
                parts
                    .instances
                    .push(groups::instance_of(el, objects, notes)?);
            }
            "shape" => parts.shapes.push(shape_of(el, objects, files, notes)?),
            // Named objects, checked where they are used.
            "bsdf" | "texture" => {}
            "emitter" => match emitters::top_level_emitter(el, files, notes)? {
                TopLevelEmitter::Background(le) => {
                    parts.background = Some(parts.background.unwrap_or(Vec3::ZERO) + le);
                }
                TopLevelEmitter::Delta(light) => parts.delta.push((light, el)),
                TopLevelEmitter::Environment(_) if parts.environment.is_some() => {
                    return Err(el.error(
                        "a second `envmap`: a scene has at most one environment map (as in \
                         Mitsuba)",
                    ));
                }
                TopLevelEmitter::Environment(map) => parts.environment = Some((map, el)),
            },
            "sensor" if parts.sensor.is_some() => notes.approximated(
                el,
                "only the first <sensor> is used (Mitsuba renders sensor 0 by default)",
            ),
            "sensor" => parts.sensor = Some(sensor_of(el, notes)?),
            "integrator" if integrator_seen => {
                return Err(el.error("the scene has more than one <integrator>"));
            }
            "integrator" => {
                parts.path = integrator_of(el, notes)?;
                integrator_seen = true;
            }
            "medium" | "phase" | "volume" => {
                return Err(el.error(format!(
                    "<{}>: participating media are not supported",
                    el.tag
                )));
            }
            other => {
                return Err(el.error(format!(
                    "<{other}> is not supported at the top level of a scene (expected shape, \
                     bsdf, texture, emitter, sensor, integrator, default or include)"
                )));
            }
        }
    }
    Ok(parts)
}

fn add_shape(
    builder: &mut SceneBuilder,
    shape: &WorldShape,
    objects: &Objects,
    sink: &mut TextureSink,
    filed: &mut HashMap<usize, u32>,
    notes: &mut Diagnostics,
) -> Result<(), SceneError> {
    let material = match shape.bsdf {
        Some(el) => match filed.get(&el.uid) {
            Some(&id) => id,
            None => {
                let Material {
                    desc,
                    one_sided,
                    normal_map,
                    opacity,
                } = material_of(el, objects, sink, notes)?;
                let name = el
                    .attr("id")
                    .map_or_else(|| format!("{} bsdf", shape.name), str::to_owned);
                let id = builder.materials.push(&name, desc, one_sided);
                if let Some(texture) = normal_map {
                    builder.materials.set_normal_map(id, texture);
                }
                builder.materials.set_opacity(id, opacity);
                filed.insert(el.uid, id);
                id
            }
        },
        None => {
            // Keys no element has: one default material each for plain and emitting shapes.
            let (key, name, m) = if shape.emission.is_some() {
                (usize::MAX - 1, "default emitter", DEFAULT_EMITTER_MATERIAL)
            } else {
                (usize::MAX, "default", DEFAULT_MATERIAL)
            };
            *filed
                .entry(key)
                .or_insert_with(|| builder.materials.push(name, m.desc, m.one_sided))
        }
    };
    let emission = shape
        .emission
        .filter(|le| le.max_element() > 0.0)
        .map(|le| (le, false));
    let emitter_error = |e: LightError| {
        let reason = e.reason();
        shape
            .el
            .error(format!("shape `{}` is an emitter but {reason}", shape.name))
    };
    let normal_mapped = builder.materials.normal_map[material as usize] != NO_NORMAL_MAP;
    if let Some((sphere, inward)) = shape.sphere {
        if normal_mapped {
            return Err(shape.el.error(format!(
                "shape `{}`: a `normalmap` on an analytic sphere is not supported (it needs \
                 the sphere's dp/du; a mesh sphere, as `obj` or `ply`, is supported)",
                shape.name
            )));
        }
        builder
            .add_sphere(&shape.name, sphere, inward, material, emission)
            .map_err(emitter_error)?;
        return Ok(());
    }
    let id = builder
        .add_shape(
            &shape.name,
            &shape.positions,
            &shape.normals,
            &shape.indices,
            material,
            emission,
        )
        .map_err(emitter_error)?;
    // Only textured, normal-mapped and texture-masked shapes store uvs: other scenes keep the
    // mesh's uv column empty.
    let texture_masked = matches!(
        builder.materials.opacity[material as usize],
        Opacity::Texture(_)
    );
    if builder.materials.refs[material as usize].kind == MaterialKind::TexturedDiffuse
        || normal_mapped
        || texture_masked
    {
        builder.set_uvs(id, &shape.corner_uvs());
    }
    Ok(())
}

#[cfg(test)]
mod tests;
