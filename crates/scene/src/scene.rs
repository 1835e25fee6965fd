//! The assembled scene, and the builder that validates it and builds its BVH.

use crate::camera::Camera;
use crate::contact::Contacts;
use crate::instancing::{GroupRange, InstancingError, SceneInstances};
use crate::light::{LightError, LightTable};
use crate::material::MaterialTable;
use crate::mesh::{BARYCENTRIC_UVS, TriangleMesh};
use crate::render_defaults::RenderDefaults;
use crate::shape::Shapes;
use crate::spheres::SphereShapes;
use glam::Affine3A;
use glam::{Vec2, Vec3};
use radiant_geometry::{BuildError, BuildPreset, Bvh, Hit, HitBatch, Ray, RayBatch, Sphere};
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
    /// The acceleration structure over the triangles outside shape groups and the spheres.
    pub bvh: Bvh,
    /// The instances of shape groups, if the scene has any (then the groups' triangles are
    /// mesh rows left out of `bvh`: [`crate::instancing`]). Query through
    /// [`Scene::intersect`] and [`Scene::occluded`], which combine both.
    pub instances: Option<SceneInstances>,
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
    /// The shape groups so far (their triangles are mesh rows).
    pub groups: Vec<GroupRange>,
    /// The instances so far: (group, world from object).
    pub instances: Vec<(u32, Affine3A)>,
    /// The group being filled ([`SceneBuilder::begin_group`]), if any.
    open_group: Option<GroupRange>,
}

/// Why a set of parts is not a scene.
#[derive(Debug)]
pub enum BuildSceneError {
    /// No triangles or spheres at all.
    Empty,
    /// The BVH could not be built.
    Geometry(BuildError),
    /// The instances could not be built.
    Instancing(InstancingError),
}

impl Scene {
    /// The closest hit of `ray` on the scene's triangles, spheres and instances (see
    /// [`Bvh::intersect`]; an instance hit has [`Hit::instance`] set and its group triangle's
    /// scene id). Without instances, the single-level tree's answer as it is.
    #[inline]
    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        let hit = self.bvh.intersect(ray);
        match &self.instances {
            None => hit,
            Some(instances) => instances.closer(ray, hit),
        }
    }

    /// Whether anything is hit in `[ray.tmin, ray.tmax]`.
    #[inline]
    pub fn occluded(&self, ray: &Ray) -> bool {
        self.bvh.occluded(ray)
            || self
                .instances
                .as_ref()
                .is_some_and(|instances| instances.tree.occluded(ray))
    }

    /// [`Scene::intersect`] of every ray, row for row the same.
    pub fn intersect_batch(&self, rays: &RayBatch, hits: &mut HitBatch) {
        self.bvh.intersect_batch(rays, hits);
        if let Some(instances) = &self.instances {
            instances.closer_batch(rays, hits);
        }
    }

    /// [`Scene::occluded`] of every ray into the bits of `mask` ([`Bvh::occluded_batch`]).
    pub fn occluded_batch(&self, rays: &RayBatch, mask: &mut [u64]) {
        self.bvh.occluded_batch(rays, mask);
        if let Some(instances) = &self.instances {
            instances.occluded_batch(rays, mask);
        }
    }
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

    /// Starts shape group number `groups.len()`: the shapes added until
    /// [`SceneBuilder::end_group`] are its triangles, stored once in object space and seen only
    /// through instances ([`SceneBuilder::add_instance`]). Only triangle shapes without
    /// emission belong in a group (loaders check it).
    pub fn begin_group(&mut self) -> u32 {
        self.open_group = Some(GroupRange {
            first_triangle: self.mesh.indices.len() as u32,
            triangle_count: 0,
            first_vertex: self.mesh.positions.len() as u32,
            vertex_count: 0,
        });
        self.groups.len() as u32
    }

    /// Ends the group [`SceneBuilder::begin_group`] started.
    pub fn end_group(&mut self) {
        if let Some(mut g) = self.open_group.take() {
            g.triangle_count = self.mesh.indices.len() as u32 - g.first_triangle;
            g.vertex_count = self.mesh.positions.len() as u32 - g.first_vertex;
            self.groups.push(g);
        }
    }

    /// Places group `group` (ended) in the world by `to_world` (world from object).
    pub fn add_instance(&mut self, group: u32, to_world: Affine3A) {
        self.instances.push((group, to_world));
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

    /// Whether triangle `k` belongs to a shape group (object space, not in the world tree).
    fn in_group(&self, k: usize) -> bool {
        let k = k as u32;
        self.groups
            .iter()
            .any(|g| (g.first_triangle..g.first_triangle + g.triangle_count).contains(&k))
    }

    /// The sphere around the axis-aligned bounds of every triangle and sphere so far: centre
    /// and radius (half the diagonal), the scene's bounding sphere of pbrt-v4's
    /// `Bounds3::BoundingSphere`.
    fn bounding_sphere(&self, instances: Option<&SceneInstances>) -> (Vec3, f32) {
        let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
        for (k, t) in self.mesh.indices.iter().enumerate() {
            if self.in_group(k) {
                continue;
            }
            for &v in t {
                let p = self.mesh.positions[v as usize];
                (lo, hi) = (lo.min(p), hi.max(p));
            }
        }
        for s in &self.spheres.geometry {
            (lo, hi) = (lo.min(s.center - s.radius), hi.max(s.center + s.radius));
        }
        if let Some(instances) = instances {
            (lo, hi) = instances.grow_bounds(&self.mesh.positions, &self.groups, (lo, hi));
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
        let instances = if self.groups.is_empty() {
            None
        } else {
            let built = SceneInstances::build(
                &self.mesh.positions,
                &self.mesh.indices,
                &self.groups,
                &self.instances,
                preset,
            )
            .map_err(BuildSceneError::Instancing)?;
            Some(built)
        };
        let (center, radius) = self.bounding_sphere(instances.as_ref());
        self.lights.finish(center, radius);
        if !self.mesh.uvs.is_empty() {
            self.mesh
                .uvs
                .resize(self.mesh.indices.len(), BARYCENTRIC_UVS);
        }
        // Group triangles are left out of the world tree (and out of the contacts, which are
        // between world surfaces) as degenerate stand-ins, which keep every other id.
        let world = (!self.groups.is_empty()).then(|| {
            let mut masked = self.mesh.indices.clone();
            for g in &self.groups {
                let first = g.first_triangle as usize;
                masked[first..first + g.triangle_count as usize].fill([g.first_vertex; 3]);
            }
            std::mem::replace(&mut self.mesh.indices, masked)
        });
        let bvh = Bvh::build(&self.mesh.positions, &self.mesh.indices, preset)
            .and_then(|bvh| bvh.with_spheres(&self.spheres.geometry))
            .map_err(BuildSceneError::Geometry);
        let contacts = Contacts::find(&self.mesh, &self.shapes);
        if let Some(indices) = world {
            self.mesh.indices = indices;
        }
        let bvh = bvh?;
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
            instances,
            contacts,
        })
    }
}
