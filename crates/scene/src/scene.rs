//! The assembled scene, and the builder that validates it and builds its BVH.

use crate::camera::Camera;
use crate::contact::Contacts;
use crate::light::{LightError, LightTable};
use crate::material::MaterialTable;
use crate::mesh::{BARYCENTRIC_UVS, TriangleMesh};
use crate::render_defaults::RenderDefaults;
use crate::shape::Shapes;
use crate::spheres::SphereShapes;
use glam::{Vec2, Vec3};
use radiant_geometry::{BuildError, BuildPreset, Bvh, Sphere};
use std::path::PathBuf;

/// A scene ready to render: component columns plus the BVH over its triangles.
///
/// Invariants: the BVH's triangle ids are the indices of `mesh.indices`; `mesh.shape` maps them to
/// `shapes`, whose `material_ref` column maps them to a row of a material table. Its sphere `k`
/// is `spheres` row `k`, whose `shape` column maps it to `shapes` likewise.
pub struct Scene {
    /// The file the scene came from (for messages).
    pub source: PathBuf,
    /// The camera.
    pub camera: Camera,
    /// All triangles, in world space.
    pub mesh: TriangleMesh,
    /// The analytic spheres.
    pub spheres: SphereShapes,
    /// The entities.
    pub shapes: Shapes,
    /// Materials by kind.
    pub materials: MaterialTable,
    /// The lights: emissive shapes and delta lights.
    pub lights: LightTable,
    /// Constant radiance for rays that leave the scene (W·sr⁻¹·m⁻², RGB), if any.
    pub background: Option<Vec3>,
    /// Render settings the file suggests.
    pub render: RenderDefaults,
    /// The acceleration structure.
    pub bvh: Bvh,
    /// Coplanar dielectric contacts ([`Contacts::find`] of the mesh; empty when there are none).
    pub contacts: Contacts,
}

/// Collects a scene's parts; [`SceneBuilder::build`] validates them and builds the BVH.
#[derive(Default)]
pub struct SceneBuilder {
    /// The triangles so far.
    pub mesh: TriangleMesh,
    /// The shapes so far.
    pub shapes: Shapes,
    /// The analytic spheres so far.
    pub spheres: SphereShapes,
    /// The materials.
    pub materials: MaterialTable,
    /// The lights so far.
    pub lights: LightTable,
}

/// Why a set of parts is not a scene.
#[derive(Debug)]
pub enum BuildSceneError {
    /// No triangles or spheres at all.
    Empty,
    /// The BVH could not be built.
    Geometry(BuildError),
}

impl SceneBuilder {
    /// Append a shape whose triangles are `positions[indices]` (world space), with per-vertex
    /// shading `normals` (empty, or one per position, zero where missing), material `material`
    /// (a global id) and, if it emits, `emission` = (Le, two-sided).
    pub fn add_shape(
        &mut self,
        name: &str,
        positions: &[Vec3],
        normals: &[Vec3],
        indices: &[[u32; 3]],
        material: u32,
        emission: Option<(Vec3, bool)>,
    ) -> Result<u32, LightError> {
        let base = self.mesh.positions.len() as u32;
        let first = self.mesh.indices.len() as u32;
        let shape = self.shapes.len() as u32;
        self.mesh.positions.extend_from_slice(positions);
        if normals.len() == positions.len() {
            self.mesh.normals.extend_from_slice(normals);
        } else {
            self.mesh
                .normals
                .extend(std::iter::repeat_n(Vec3::ZERO, positions.len()));
        }
        self.mesh
            .indices
            .extend(indices.iter().map(|t| t.map(|v| v + base)));
        self.mesh
            .shape
            .extend(std::iter::repeat_n(shape, indices.len()));
        let count = indices.len() as u32;
        let light = match emission {
            Some((le, two_sided)) => {
                Some(
                    self.lights
                        .push(&self.mesh, shape, (first, count), le, two_sided)?,
                )
            }
            None => None,
        };
        self.push_shape_row(name, (first, count), material, light);
        Ok(shape)
    }

    /// The shape columns' row of a new shape: its name, triangle range (first, count), material
    /// and light. One place for every primitive kind, so the columns stay the same length.
    fn push_shape_row(
        &mut self,
        name: &str,
        triangles: (u32, u32),
        material: u32,
        light: Option<u32>,
    ) {
        self.shapes.name.push(name.to_owned());
        self.shapes.first_triangle.push(triangles.0);
        self.shapes.triangle_count.push(triangles.1);
        self.shapes.material.push(material);
        self.shapes
            .material_ref
            .push(self.materials.refs[material as usize]);
        self.shapes.light.push(light);
    }

    /// Append an analytic sphere shape (`sphere` must satisfy [`Sphere`]'s invariant: loaders
    /// check it and name the key), its front facing `inward` or out, with material `material` and
    /// optional `emission` = (Le, two-sided).
    pub fn add_sphere(
        &mut self,
        name: &str,
        sphere: Sphere,
        inward: bool,
        material: u32,
        emission: Option<(Vec3, bool)>,
    ) -> Result<u32, LightError> {
        let shape = self.shapes.len() as u32;
        let row = self.spheres.len() as u32;
        let light = match emission {
            Some((le, two_sided)) => {
                Some(self.lights.push_sphere(shape, row, sphere, le, two_sided)?)
            }
            None => None,
        };
        self.spheres.geometry.push(sphere);
        self.spheres.shape.push(shape);
        self.spheres.inward.push(inward);
        let first = self.mesh.indices.len() as u32;
        self.push_shape_row(name, (first, 0), material, light);
        Ok(shape)
    }

    /// Give shape `shape` texture coordinates: `uvs[i]` are the corner uvs of its triangle i
    /// (in the order of its `indices`). Loaders call this only for shapes with a textured
    /// material, so scenes without textures store no uvs (see [`TriangleMesh`]'s invariants).
    pub fn set_uvs(&mut self, shape: u32, uvs: &[[Vec2; 3]]) {
        let first = self.shapes.first_triangle[shape as usize] as usize;
        let count = self.shapes.triangle_count[shape as usize] as usize;
        self.mesh
            .uvs
            .resize(self.mesh.indices.len(), BARYCENTRIC_UVS);
        for (slot, uv) in self.mesh.uvs[first..first + count].iter_mut().zip(uvs) {
            *slot = *uv;
        }
    }

    /// The sphere around the axis-aligned bounds of every triangle and sphere so far: centre
    /// and radius (half the diagonal), the scene's bounding sphere of pbrt-v4's
    /// `Bounds3::BoundingSphere`.
    fn bounding_sphere(&self) -> (Vec3, f32) {
        let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
        for t in &self.mesh.indices {
            for &v in t {
                let p = self.mesh.positions[v as usize];
                (lo, hi) = (lo.min(p), hi.max(p));
            }
        }
        for s in &self.spheres.geometry {
            (lo, hi) = (lo.min(s.center - s.radius), hi.max(s.center + s.radius));
        }
        if !(lo.cmple(hi).all()) {
            return (Vec3::ZERO, 0.0);
        }
        (0.5 * (lo + hi), 0.5 * (hi - lo).length())
    }

    /// Validate and build the BVH with `preset`.
    pub fn build(
        mut self,
        source: PathBuf,
        camera: Camera,
        background: Option<Vec3>,
        render: RenderDefaults,
        preset: BuildPreset,
    ) -> Result<Scene, BuildSceneError> {
        if self.mesh.indices.is_empty() && self.spheres.is_empty() {
            return Err(BuildSceneError::Empty);
        }
        let (center, radius) = self.bounding_sphere();
        self.lights.finish(center, radius);
        if !self.mesh.uvs.is_empty() {
            self.mesh
                .uvs
                .resize(self.mesh.indices.len(), BARYCENTRIC_UVS);
        }
        let bvh = Bvh::build(&self.mesh.positions, &self.mesh.indices, preset)
            .and_then(|bvh| bvh.with_spheres(&self.spheres.geometry))
            .map_err(BuildSceneError::Geometry)?;
        let contacts = Contacts::find(&self.mesh, &self.shapes);
        Ok(Scene {
            source,
            camera,
            mesh: self.mesh,
            spheres: self.spheres,
            shapes: self.shapes,
            materials: self.materials,
            lights: self.lights,
            background,
            render,
            bvh,
            contacts,
        })
    }
}
