//! Shape plugins: `obj`, `ply`, `serialized`, `rectangle`, `cube`, `disk`, `cylinder` and
//! `sphere`, placed by `to_world`, with
//! `flip_normals`, a nested or referenced `bsdf`, and a nested `area` emitter.

use super::emitters::area_radiance;
use super::errors::{Diagnostics, nearest, supported};
use super::ply::read_ply;
use super::primitives::{LocalMesh, cube, cylinder, disk, rectangle, sphere};
use super::props::{PROPERTY_TAGS, Plugin};
use super::refs::Objects;
use super::serialized::read_serialized;
use super::xml::Element;
use crate::error::SceneError;
use crate::load::files::FileSource;
use crate::load::obj::{ObjShape, read_obj};
use crate::mesh::BARYCENTRIC_UVS;
use glam::{Mat3, Mat4, Vec2, Vec3};
use radiant_geometry::Sphere;
use radiant_sampling::frame::Frame;
use std::io;
use std::path::{Path, PathBuf};

/// One shape, in world space, ready for the scene builder.
pub struct WorldShape<'a> {
    /// The shape element.
    pub el: &'a Element,
    /// Its id, or a name made from its type and line.
    pub name: String,
    /// World-space positions.
    pub positions: Vec<Vec3>,
    /// World-space unit shading normals (or empty).
    pub normals: Vec<Vec3>,
    /// Triangles, counter-clockwise seen from the front.
    pub indices: Vec<[u32; 3]>,
    /// Per-corner texture coordinates, or empty when the file gives none.
    pub uvs: Vec<[Vec2; 3]>,
    /// Whether corners 1 and 2 of every triangle were swapped (by `flip_normals` or a
    /// mirroring `to_world`), so that a mesh without uvs keeps Mitsuba's barycentric uvs.
    pub corners_swapped: bool,
    /// The BSDF element (resolved), if the shape has one.
    pub bsdf: Option<&'a Element>,
    /// Area-light radiance Le, if the shape emits.
    pub emission: Option<Vec3>,
    /// An analytic sphere (then the triangle columns are empty) and whether its front faces
    /// inwards (`flip_normals`).
    pub sphere: Option<(Sphere, bool)>,
}

/// The shape `el`.
pub fn shape_of<'a>(
    el: &'a Element,
    objects: &Objects<'a>,
    files: &dyn FileSource,
    notes: &mut Diagnostics,
) -> Result<WorldShape<'a>, SceneError> {
    let plugin = Plugin::new(el)?;
    let (mut local, known): (LocalMesh, &[&str]) = match plugin.kind {
        "obj" => (
            mesh_file(plugin, files)?,
            &[
                "filename",
                "face_normals",
                "flip_normals",
                "flip_tex_coords",
                "to_world",
            ],
        ),
        "ply" => (
            mesh_file(plugin, files)?,
            &["filename", "face_normals", "flip_normals", "to_world"],
        ),
        "serialized" => (
            mesh_file(plugin, files)?,
            &[
                "filename",
                "shape_index",
                "face_normals",
                "flip_normals",
                "to_world",
            ],
        ),
        "rectangle" => (rectangle(), &["flip_normals", "to_world"]),
        "cube" => (cube(), &["flip_normals", "to_world"]),
        "disk" => (disk(), &["flip_normals", "to_world"]),
        "cylinder" => (
            cylinder(),
            &["p0", "p1", "radius", "flip_normals", "to_world"],
        ),
        // Tessellated below only if `to_world` is not a similarity.
        "sphere" => (
            LocalMesh::default(),
            &["center", "radius", "flip_normals", "to_world"],
        ),
        kind => {
            return Err(el.error(format!(
                "shape `{kind}` is not supported (supported: {}; nearest: {})",
                supported("shape"),
                nearest("shape", kind)
            )));
        }
    };
    plugin.check_names(known, notes)?;
    let mut to_world = plugin.transform("to_world")?.unwrap_or(Mat4::IDENTITY);
    if plugin.kind == "sphere" {
        let centre = plugin.vector3("center")?.unwrap_or(Vec3::ZERO);
        let radius = plugin.float("radius")?.unwrap_or(1.0);
        if !(radius > 0.0) {
            let at = plugin.property("radius").unwrap_or(el);
            return Err(plugin.error(at, format!("`radius` must be > 0, got {radius}")));
        }
        if !centre.is_finite() || !radius.is_finite() {
            let key = if centre.is_finite() {
                "radius"
            } else {
                "center"
            };
            let at = plugin.property(key).unwrap_or(el);
            return Err(plugin.error(at, format!("`{key}` must be finite")));
        }
        to_world =
            to_world * Mat4::from_translation(centre) * Mat4::from_scale(Vec3::splat(radius));
        match similarity(to_world) {
            Some(sphere) => return analytic_sphere(plugin, objects, notes, sphere),
            None => {
                notes.approximated(
                    el,
                    "`sphere` with a non-uniform scale in `to_world` (an ellipsoid): tessellated",
                );
                local = sphere();
            }
        }
    }
    if plugin.kind == "cylinder" {
        to_world *= cylinder_frame(plugin, el)?;
    }
    let flip = plugin.boolean("flip_normals")?.unwrap_or(false);
    if flip {
        local.indices.iter_mut().for_each(|t| t.swap(1, 2));
        local.uvs.iter_mut().for_each(|t| t.swap(1, 2));
        local.normals.iter_mut().for_each(|n| *n = -*n);
    }
    let (bsdf, emission) = nested_objects(plugin, objects, notes)?;
    let name = el.attr("id").map_or_else(
        || format!("{} (line {})", plugin.kind, el.line),
        str::to_owned,
    );
    let mut shape = place(el, &name, local, to_world, bsdf, emission)?;
    shape.corners_swapped ^= flip;
    Ok(shape)
}

/// Mitsuba's `cylinder` placement before `to_world`: translate(p0) · frame(p1 − p0) ·
/// scale(radius, radius, |p1 − p0|), the frame being Mitsuba's `coordinate_system` of the axis
/// (Duff et al. 2017, as [`Frame::from_normal`]), so the uv seam lies where Mitsuba's does.
/// Defaults p0 = 0, p1 = +z, radius 1; a radius ≤ 0, coincident ends or a non-finite value is
/// an error at its line.
fn cylinder_frame(plugin: Plugin, el: &Element) -> Result<Mat4, SceneError> {
    let p0 = plugin.vector3("p0")?.unwrap_or(Vec3::ZERO);
    let p1 = plugin.vector3("p1")?.unwrap_or(Vec3::Z);
    let radius = plugin.float("radius")?.unwrap_or(1.0);
    let at = |key: &str| plugin.property(key).unwrap_or(el);
    if !(radius > 0.0 && radius.is_finite()) {
        let message = format!("`radius` must be finite and > 0, got {radius}");
        return Err(plugin.error(at("radius"), message));
    }
    for (key, p) in [("p0", p0), ("p1", p1)] {
        if !p.is_finite() {
            return Err(plugin.error(at(key), format!("`{key}` must be finite")));
        }
    }
    let axis = p1 - p0;
    let length = axis.length();
    if !(length > 0.0 && length.is_finite()) {
        return Err(plugin.error(at("p1"), "`p0` and `p1` must differ"));
    }
    let frame = Frame::from_normal(axis / length);
    let rotation = Mat4::from_cols(
        frame.s.extend(0.0),
        frame.t.extend(0.0),
        frame.n.extend(0.0),
        glam::Vec4::W,
    );
    Ok(Mat4::from_translation(p0) * rotation * Mat4::from_scale(Vec3::new(radius, radius, length)))
}

/// The sphere `to_world` maps the unit sphere to, if its linear part is a rotation (or
/// mirror) times a uniform scale (columns orthogonal and of equal length within 10⁻⁴): the
/// centre is the image of the origin, the radius the columns' length. `None` for an ellipsoid.
fn similarity(to_world: Mat4) -> Option<Sphere> {
    let m = Mat3::from_mat4(to_world);
    let (x, y, z) = (m.x_axis, m.y_axis, m.z_axis);
    let r = (x.length() + y.length() + z.length()) / 3.0;
    let tol = 1e-4 * r * r;
    let equal = [x, y, z]
        .iter()
        .all(|c| (c.length_squared() - r * r).abs() <= 2.0 * tol);
    let orthogonal = x.dot(y).abs() <= tol && y.dot(z).abs() <= tol && z.dot(x).abs() <= tol;
    let sphere = Sphere {
        center: to_world.transform_point3(Vec3::ZERO),
        radius: r,
    };
    (equal && orthogonal && sphere.is_valid()).then_some(sphere)
}

/// The analytic sphere shape of `plugin`, its front outwards unless `flip_normals`.
fn analytic_sphere<'a>(
    plugin: Plugin<'a>,
    objects: &Objects<'a>,
    notes: &mut Diagnostics,
    sphere: Sphere,
) -> Result<WorldShape<'a>, SceneError> {
    let el = plugin.el;
    let inward = plugin.boolean("flip_normals")?.unwrap_or(false);
    let (bsdf, emission) = nested_objects(plugin, objects, notes)?;
    let name = el.attr("id").map_or_else(
        || format!("{} (line {})", plugin.kind, el.line),
        str::to_owned,
    );
    Ok(WorldShape {
        el,
        name,
        positions: Vec::new(),
        normals: Vec::new(),
        indices: Vec::new(),
        uvs: Vec::new(),
        corners_swapped: false,
        bsdf,
        emission,
        sphere: Some((sphere, inward)),
    })
}

impl WorldShape<'_> {
    /// The corner uvs of every triangle: the file's, or Mitsuba's barycentric default.
    pub fn corner_uvs(&self) -> Vec<[Vec2; 3]> {
        if !self.uvs.is_empty() {
            return self.uvs.clone();
        }
        let [a, b, c] = BARYCENTRIC_UVS;
        let corners = if self.corners_swapped {
            [a, c, b]
        } else {
            [a, b, c]
        };
        vec![corners; self.indices.len()]
    }
}

fn place<'a>(
    el: &'a Element,
    name: &str,
    local: LocalMesh,
    to_world: Mat4,
    bsdf: Option<&'a Element>,
    emission: Option<Vec3>,
) -> Result<WorldShape<'a>, SceneError> {
    let linear = Mat3::from_mat4(to_world);
    let normal_matrix = linear.inverse().transpose();
    let positions: Vec<Vec3> = local
        .positions
        .iter()
        .map(|&p| to_world.transform_point3(p))
        .collect();
    if let Some(v) = positions.iter().position(|p| !p.is_finite()) {
        return Err(el.error(format!(
            "shape `{name}`: vertex {v} is not finite after `to_world`"
        )));
    }
    let normals = local
        .normals
        .iter()
        .map(|&n| {
            let n = (normal_matrix * n).normalize_or_zero();
            if n.is_finite() { n } else { Vec3::ZERO }
        })
        .collect();
    // A mirroring transform turns counter-clockwise into clockwise: swap to keep the front on
    // the side of the transformed normal (the inverse transpose), as Mitsuba's frames do.
    let mut indices = local.indices;
    let mut uvs = local.uvs;
    let mirrored = linear.determinant() < 0.0;
    if mirrored {
        indices.iter_mut().for_each(|t| t.swap(1, 2));
        uvs.iter_mut().for_each(|t| t.swap(1, 2));
    }
    Ok(WorldShape {
        el,
        name: name.to_owned(),
        positions,
        normals,
        indices,
        uvs,
        corners_swapped: mirrored,
        bsdf,
        emission,
        sphere: None,
    })
}

/// The shape's BSDF (at most one) and area emitter (at most one).
fn nested_objects<'a>(
    plugin: Plugin<'a>,
    objects: &Objects<'a>,
    notes: &mut Diagnostics,
) -> Result<(Option<&'a Element>, Option<Vec3>), SceneError> {
    let (mut bsdf, mut emission) = (None, None);
    for child in &plugin.el.children {
        if PROPERTY_TAGS.contains(&child.tag.as_str()) {
            continue;
        }
        match objects.class_of(child) {
            Some("bsdf") => {
                if bsdf.is_some() {
                    return Err(plugin.error(child, "has more than one <bsdf>"));
                }
                bsdf = Some(objects.resolve(child, "bsdf")?);
            }
            Some("emitter") => {
                if emission.is_some() {
                    return Err(plugin.error(child, "has more than one <emitter>"));
                }
                let e = objects.resolve(child, "emitter")?;
                emission = Some(area_radiance(e, notes)?);
            }
            None => {
                // An unknown reference: resolve it for its error.
                objects.resolve(child, "bsdf")?;
            }
            Some(other) => {
                notes.unsupported(
                    child,
                    &format!(
                        "{}: a nested <{other}> is not supported (a shape takes a <bsdf> and \
                         an area <emitter>)",
                        plugin.label()
                    ),
                    "ignored",
                )?;
            }
        }
    }
    Ok((bsdf, emission))
}

/// The mesh of an `obj`, `ply` or `serialized` plugin (mesh `shape_index` of the file, default
/// 0; a bad file is an error at the `filename` line naming it): its `filename`, relative to the scene file, with
/// vertex normals as Mitsuba makes them (the file's, else angle-weighted averages; none with
/// `face_normals`).
fn mesh_file(plugin: Plugin, files: &dyn FileSource) -> Result<LocalMesh, SceneError> {
    let el = plugin.el;
    let filename = plugin
        .string("filename")?
        .ok_or_else(|| plugin.error(el, "needs a <string name=\"filename\">"))?;
    let dir = el.file.parent().unwrap_or(Path::new(""));
    let path = dir.join(filename);
    let missing = |e: io::Error| {
        plugin.error(
            plugin.property("filename").unwrap_or(el),
            format!("cannot read `{}`: {e}", path.display()),
        )
    };
    let mut mesh = if plugin.kind == "obj" {
        // Mitsuba ignores an OBJ's `mtllib`: read the OBJ alone, with every MTL empty.
        files.read(&path).map_err(missing)?;
        let only = ObjAlone {
            files,
            obj: path.clone(),
        };
        let obj = read_obj(&path, &only)?;
        let flip_v = plugin.boolean("flip_tex_coords")?.unwrap_or(true);
        let mut mesh = LocalMesh {
            uvs: obj_uvs(&obj.shapes, flip_v),
            ..LocalMesh::default()
        };
        for s in obj.shapes {
            let base = mesh.positions.len() as u32;
            let with_normals = s.normals.len() == s.positions.len();
            mesh.normals.extend(if with_normals {
                s.normals
            } else {
                vec![Vec3::ZERO; s.positions.len()]
            });
            mesh.positions.extend(s.positions);
            mesh.indices
                .extend(s.indices.iter().map(|t| t.map(|v| v + base)));
        }
        if mesh.normals.contains(&Vec3::ZERO) {
            mesh.normals.clear();
        }
        mesh
    } else if plugin.kind == "serialized" {
        let index = plugin.integer("shape_index")?.unwrap_or(0);
        let at = |key: &str| plugin.property(key).unwrap_or(el);
        let index = u32::try_from(index).map_err(|_| {
            plugin.error(
                at("shape_index"),
                format!("`shape_index` must be ≥ 0, got {index}"),
            )
        })?;
        let bytes = files.read(&path).map_err(missing)?;
        let m = read_serialized(&bytes, index)
            .map_err(|e| plugin.error(at("filename"), format!("`{}`: {e}", path.display())))?;
        let mut mesh = LocalMesh {
            positions: m.positions,
            normals: m.normals,
            indices: m.indices,
            uvs: Vec::new(),
        };
        if !m.texcoords.is_empty() {
            mesh.uvs = mesh.corner_uvs(&m.texcoords);
        }
        mesh
    } else {
        let bytes = files.read(&path).map_err(missing)?;
        let ply = read_ply(&path, &bytes)?;
        let mut mesh = LocalMesh {
            positions: ply.positions,
            normals: ply.normals,
            indices: ply.indices,
            uvs: Vec::new(),
        };
        if !ply.texcoords.is_empty() {
            mesh.uvs = mesh.corner_uvs(&ply.texcoords);
        }
        mesh
    };
    if mesh.indices.is_empty() {
        return Err(plugin.error(el, format!("`{}` has no triangles", path.display())));
    }
    if plugin.boolean("face_normals")?.unwrap_or(false) {
        mesh.normals.clear();
    } else if mesh.normals.is_empty() {
        mesh.normals = vertex_normals(&mesh.positions, &mesh.indices);
    }
    Ok(mesh)
}

/// The corner uvs of an OBJ's triangles, in file order: `vt` with v flipped (1 − v) when
/// `flip_v` (Mitsuba's `flip_tex_coords`, default true: OBJ's v runs up, a bitmap's down);
/// barycentric for objects without `vt`; empty when no object has any.
fn obj_uvs(shapes: &[ObjShape], flip_v: bool) -> Vec<[Vec2; 3]> {
    if shapes.iter().all(|s| s.texcoords.is_empty()) {
        return Vec::new();
    }
    let flip = |t: Vec2| if flip_v { Vec2::new(t.x, 1.0 - t.y) } else { t };
    shapes
        .iter()
        .flat_map(|s| {
            let given = s.texcoords.len() == s.positions.len();
            s.indices.iter().map(move |t| {
                if given {
                    t.map(|i| flip(s.texcoords[i as usize]))
                } else {
                    BARYCENTRIC_UVS
                }
            })
        })
        .collect()
}

/// Vertex normals as the average of the adjacent faces' normals weighted by the angle each
/// face makes at the vertex (Thürmer and Wüthrich 1998), zero where no face has area.
pub fn vertex_normals(positions: &[Vec3], indices: &[[u32; 3]]) -> Vec<Vec3> {
    let mut normals = vec![Vec3::ZERO; positions.len()];
    for &[a, b, c] in indices {
        let [p0, p1, p2] = [a, b, c].map(|i| positions[i as usize]);
        let n = (p1 - p0).cross(p2 - p0).normalize_or_zero();
        for (i, (p, q, r)) in [(a, (p0, p1, p2)), (b, (p1, p2, p0)), (c, (p2, p0, p1))] {
            let angle = (q - p).angle_between(r - p);
            if angle.is_finite() {
                normals[i as usize] += angle * n;
            }
        }
    }
    normals.iter_mut().for_each(|n| *n = n.normalize_or_zero());
    normals
}

/// A file source that serves one OBJ and an empty file for anything else (its MTLs).
struct ObjAlone<'a> {
    files: &'a dyn FileSource,
    obj: PathBuf,
}

impl FileSource for ObjAlone<'_> {
    fn read(&self, path: &Path) -> io::Result<Vec<u8>> {
        if path == self.obj {
            self.files.read(path)
        } else {
            Ok(Vec::new())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vertex_normals_of_a_tent_lean_between_its_faces() {
        // Two faces meeting at a ridge along x: the ridge vertices' normals point straight up.
        let positions = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.0, -1.0, -1.0),
            Vec3::new(0.0, 1.0, -1.0),
        ];
        let n = vertex_normals(&positions, &[[0, 2, 1], [0, 1, 3]]);
        assert!((n[0] - Vec3::Z).length() < 1e-6, "{}", n[0]);
        assert!((n[1] - Vec3::Z).length() < 1e-6, "{}", n[1]);
        assert!((n[2] - Vec3::new(0.0, -1.0, 1.0).normalize()).length() < 1e-6);
    }
}
