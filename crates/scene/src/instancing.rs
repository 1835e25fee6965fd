//! Instanced geometry in a scene: shape groups (Mitsuba's `shapegroup`) whose triangles are
//! stored once, in object space, and the instances that place them ([`SceneInstances`]), with
//! the scene-level queries that combine the single-level tree and the instances.
//!
//! A group's triangles are rows of the scene's [`TriangleMesh`](crate::TriangleMesh) like any
//! other (so their shape, material, uvs and memoised facts are the usual per-triangle columns)
//! but left out of the world tree: each group is a prototype [`Bvh`] of its own, and a hit on an
//! instance reports the group triangle's scene id with [`Hit::instance`] set. Shading
//! reconstructs the hit in object space and carries it to world space with the instance's
//! transform (`radiant_render::shading::instance_surface`).

use glam::{Affine3A, Vec3};
use radiant_geometry::{
    BuildError, BuildPreset, Bvh, Hit, HitBatch, InstanceError, Instances, NO_INSTANCE, Ray,
    RayBatch,
};

/// A shape group's rows in the scene mesh: triangles `first_triangle..+triangle_count`, whose
/// indices all lie in vertices `first_vertex..+vertex_count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GroupRange {
    /// The group's first triangle (scene id).
    pub first_triangle: u32,
    /// Its number of triangles.
    pub triangle_count: u32,
    /// Its first vertex.
    pub first_vertex: u32,
    /// Its number of vertices.
    pub vertex_count: u32,
}

/// The instances of a scene: the two-level tree and each prototype's first scene triangle.
///
/// Invariant: prototype `k` of `tree` is group `k`, built over the triangles
/// `first_triangle[k]..` of the scene mesh in order, so prototype triangle `j` is scene
/// triangle `first_triangle[k] + j`.
#[derive(Clone, Debug)]
pub struct SceneInstances {
    /// The two-level tree.
    pub tree: Instances,
    /// Each prototype's first scene triangle.
    pub first_triangle: Vec<u32>,
}

/// Why the instances could not be built.
#[derive(Debug)]
pub enum InstancingError {
    /// A group's triangles could not be built into a tree.
    Group(u32, BuildError),
    /// The instances could not.
    Instances(InstanceError),
}

impl std::fmt::Display for InstancingError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Group(g, e) => write!(f, "shape group {g}: {e}"),
            Self::Instances(e) => write!(f, "{e}"),
        }
    }
}

impl SceneInstances {
    /// One prototype per group of `indices` (scene triangles over `positions`), placed by
    /// `instances` (group, world from object).
    pub fn build(
        positions: &[Vec3],
        indices: &[[u32; 3]],
        groups: &[GroupRange],
        instances: &[(u32, Affine3A)],
        preset: BuildPreset,
    ) -> Result<Self, InstancingError> {
        let mut prototypes = Vec::with_capacity(groups.len());
        for (k, g) in groups.iter().enumerate() {
            let v0 = g.first_vertex as usize;
            let vertices = &positions[v0..v0 + g.vertex_count as usize];
            let t0 = g.first_triangle as usize;
            let local: Vec<[u32; 3]> = indices[t0..t0 + g.triangle_count as usize]
                .iter()
                .map(|t| t.map(|v| v - g.first_vertex))
                .collect();
            let bvh = Bvh::build(vertices, &local, preset)
                .map_err(|e| InstancingError::Group(k as u32, e))?;
            prototypes.push(bvh);
        }
        let to_world: Vec<Affine3A> = instances.iter().map(|i| i.1).collect();
        let which: Vec<u32> = instances.iter().map(|i| i.0).collect();
        let tree =
            Instances::build(prototypes, &to_world, &which).map_err(InstancingError::Instances)?;
        Ok(Self {
            tree,
            first_triangle: groups.iter().map(|g| g.first_triangle).collect(),
        })
    }

    /// `hit` (the single-level tree's answer for `ray`, or `None`) or the closest instance hit
    /// before it, whichever is closer (the single-level hit on a tie), with the instance hit's
    /// triangle as its scene id.
    #[inline]
    pub fn closer(&self, ray: &Ray, hit: Option<Hit>) -> Option<Hit> {
        let bounded = Ray {
            tmax: hit.map_or(ray.tmax, |h| h.t),
            ..*ray
        };
        match self.tree.intersect(&bounded) {
            Some(ih) if hit.is_none_or(|h| ih.hit.t < h.t) => {
                let proto = self.tree.prototype_of(ih.instance) as usize;
                Some(Hit {
                    triangle: self.first_triangle[proto] + ih.hit.triangle,
                    ..ih.hit
                })
            }
            _ => hit,
        }
    }

    /// [`Self::closer`] for every row of a batch the single-level tree filled: `hits` gains its
    /// `instance` column.
    pub fn closer_batch(&self, rays: &RayBatch, hits: &mut HitBatch) {
        let n = hits.len();
        hits.instance.clear();
        hits.instance.resize(n, NO_INSTANCE);
        for i in 0..n {
            if let Some(h) = self.closer(&rays.get(i), hits.get(i))
                && h.instance != NO_INSTANCE
            {
                (hits.t[i], hits.triangle[i], hits.u[i], hits.v[i]) = (h.t, h.triangle, h.u, h.v);
                hits.instance[i] = h.instance;
            }
        }
    }

    /// Sets the bit of every row of `rays` an instance occludes (`mask` as
    /// [`Bvh::occluded_batch`] fills it; rows already occluded are skipped).
    pub fn occluded_batch(&self, rays: &RayBatch, mask: &mut [u64]) {
        for i in 0..rays.len() {
            if mask[i / 64] >> (i % 64) & 1 == 0 && self.tree.occluded(&rays.get(i)) {
                mask[i / 64] |= 1 << (i % 64);
            }
        }
    }

    /// The world box of group `g`'s instances' object boxes, grown into `(lo, hi)`.
    pub fn grow_bounds(
        &self,
        positions: &[Vec3],
        groups: &[GroupRange],
        (mut lo, mut hi): (Vec3, Vec3),
    ) -> (Vec3, Vec3) {
        let boxes: Vec<(Vec3, Vec3)> = groups
            .iter()
            .map(|g| {
                let v0 = g.first_vertex as usize;
                positions[v0..v0 + g.vertex_count as usize]
                    .iter()
                    .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(a, b), &p| {
                        (a.min(p), b.max(p))
                    })
            })
            .collect();
        for i in 0..self.tree.len() as u32 {
            let (a, b) = boxes[self.tree.prototype_of(i) as usize];
            if !a.cmple(b).all() {
                continue;
            }
            let m = self.tree.to_world(i);
            for k in 0..8 {
                let c = Vec3::new(
                    if k & 1 == 0 { a.x } else { b.x },
                    if k & 2 == 0 { a.y } else { b.y },
                    if k & 4 == 0 { a.z } else { b.z },
                );
                let p = m.transform_point3(c);
                (lo, hi) = (lo.min(p), hi.max(p));
            }
        }
        (lo, hi)
    }
}
