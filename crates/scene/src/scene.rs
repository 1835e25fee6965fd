//! The assembled scene, and the builder that validates it and builds its BVH.

use crate::camera::Camera;
use crate::light::{LightError, LightTable};
use crate::material::MaterialTable;
use crate::mesh::{BARYCENTRIC_UVS, TriangleMesh};
use crate::render_defaults::RenderDefaults;
use crate::shape::Shapes;
use glam::{Vec2, Vec3};
use radiant_geometry::{BuildError, BuildPreset, Bvh};
use std::path::PathBuf;

/// A scene ready to render: component columns plus the BVH over its triangles.
///
/// Invariants: the BVH's triangle ids are the indices of `mesh.indices`; `mesh.shape` maps them to
/// `shapes`, whose `material_ref` column maps them to a row of a material table.
pub struct Scene {
    /// The file the scene came from (for messages).
    pub source: PathBuf,
    /// The camera.
    pub camera: Camera,
    /// All triangles, in world space.
    pub mesh: TriangleMesh,
    /// The entities.
    pub shapes: Shapes,
    /// Materials by kind.
    pub materials: MaterialTable,
    /// Emissive shapes.
    pub lights: LightTable,
    /// Constant radiance for rays that leave the scene (W·sr⁻¹·m⁻², RGB), if any.
    pub background: Option<Vec3>,
    /// Render settings the file suggests.
    pub render: RenderDefaults,
    /// The acceleration structure.
    pub bvh: Bvh,
}

/// Collects a scene's parts; [`SceneBuilder::build`] validates them and builds the BVH.
#[derive(Default)]
pub struct SceneBuilder {
    /// The triangles so far.
    pub mesh: TriangleMesh,
    /// The shapes so far.
    pub shapes: Shapes,
    /// The materials.
    pub materials: MaterialTable,
    /// The lights so far.
    pub lights: LightTable,
}

/// Why a set of parts is not a scene.
#[derive(Debug)]
pub enum BuildSceneError {
    /// No triangles at all.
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
        self.shapes.name.push(name.to_owned());
        self.shapes.first_triangle.push(first);
        self.shapes.triangle_count.push(count);
        self.shapes.material.push(material);
        self.shapes
            .material_ref
            .push(self.materials.refs[material as usize]);
        self.shapes.light.push(light);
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

    /// Validate and build the BVH with `preset`.
    pub fn build(
        mut self,
        source: PathBuf,
        camera: Camera,
        background: Option<Vec3>,
        render: RenderDefaults,
        preset: BuildPreset,
    ) -> Result<Scene, BuildSceneError> {
        if self.mesh.indices.is_empty() {
            return Err(BuildSceneError::Empty);
        }
        self.lights.finish();
        if !self.mesh.uvs.is_empty() {
            self.mesh
                .uvs
                .resize(self.mesh.indices.len(), BARYCENTRIC_UVS);
        }
        let bvh = Bvh::build(&self.mesh.positions, &self.mesh.indices, preset)
            .map_err(BuildSceneError::Geometry)?;
        Ok(Scene {
            source,
            camera,
            mesh: self.mesh,
            shapes: self.shapes,
            materials: self.materials,
            lights: self.lights,
            background,
            render,
            bvh,
        })
    }
}
