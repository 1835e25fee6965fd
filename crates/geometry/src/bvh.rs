//! [`Bvh`]: the built tree with its triangles, and the single-ray queries.

use crate::node::Node8;
use crate::soa::TriangleSoA;
use crate::sphere::{SPHERE_ID, Sphere, any_sphere, closest_sphere};
use crate::traverse::{Dispatch, Kernel};
use crate::{BuildError, Hit, Ray};

/// An 8-wide BVH over triangles in leaf order: obvhs builds a binary BVH, which the build
/// collapses into nodes of eight uncompressed f32 child boxes for traversal.
///
/// Analytic spheres ([`Bvh::with_spheres`]) sit beside the tree in a flat list, in world
/// coordinates: every query tests them first (with the ray's own `tmax`), then walks the
/// triangles with `tmax` shortened to the nearest sphere hit, so one query answers for both
/// kinds; a scene without spheres skips the list with one predictable branch.
///
/// Invariants (established by [`Bvh::build`]): every child index and leaf in `nodes` is in
/// bounds of `nodes` and `triangles` (see `Node8`); the tree is at most
/// [`MAX_DEPTH`](crate::MAX_DEPTH) deep; every sphere satisfies [`Sphere`]'s invariant and there
/// are fewer than [`SPHERE_ID`] of them.
#[derive(Clone, Debug)]
pub struct Bvh {
    pub(crate) nodes: Vec<Node8>,
    pub(crate) triangles: TriangleSoA,
    pub(crate) depth: usize,
    /// The power of two the build multiplied every vertex by (see `Bvh::build`); queries
    /// multiply ray origins and distances by it and divide hit distances by it, exactly.
    pub(crate) scale: f32,
    pub(crate) dispatch: Dispatch,
    /// The analytic spheres (world coordinates), tested before the triangles.
    pub(crate) spheres: Vec<Sphere>,
}

impl Bvh {
    /// The closest hit in `[ray.tmin, ray.tmax]`, or `None` (also for invalid rays, see [`Ray`]).
    /// When several primitives are hit at exactly the same distance, the smallest id wins (so a
    /// triangle wins a tie with a sphere).
    #[inline]
    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        let sphere = self.closest_sphere(ray);
        let mut internal = self.to_internal(ray);
        if let Some(s) = sphere {
            internal.tmax = s.t * self.scale;
        }
        match self
            .dispatch
            .closest(&self.nodes, &self.triangles, &internal)
        {
            Some(hit) => Some(Hit {
                t: hit.t / self.scale,
                ..hit
            }),
            None => sphere,
        }
    }

    /// Whether any triangle or sphere is hit in `[ray.tmin, ray.tmax]` (false for invalid rays).
    #[inline]
    pub fn occluded(&self, ray: &Ray) -> bool {
        self.sphere_occludes(ray)
            || self
                .dispatch
                .occluded(&self.nodes, &self.triangles, &self.to_internal(ray))
    }

    /// The closest sphere hit of `ray` in `[ray.tmin, ray.tmax]` (none without spheres or for
    /// an invalid ray), its id tagged with [`SPHERE_ID`] and zero `u`, `v`.
    #[inline(always)]
    pub(crate) fn closest_sphere(&self, ray: &Ray) -> Option<Hit> {
        if self.spheres.is_empty() || !ray.is_valid() {
            return None;
        }
        let (t, k) = closest_sphere(&self.spheres, ray, ray.tmax)?;
        Some(Hit::on_sphere(t, k))
    }

    /// Whether `ray` hits a sphere in `[ray.tmin, ray.tmax]` (false without spheres).
    #[inline(always)]
    pub(crate) fn sphere_occludes(&self, ray: &Ray) -> bool {
        !self.spheres.is_empty() && ray.is_valid() && any_sphere(&self.spheres, ray)
    }

    /// The tree with `spheres` added: hits on sphere `k` report the id `SPHERE_ID | k`
    /// ([`Hit::sphere`]). Each sphere must have a finite centre and a finite, positive radius
    /// (else [`BuildError::InvalidSphere`]), and there must be fewer than [`SPHERE_ID`].
    ///
    /// Spheres are kept in a flat list tested before the triangle walk, not inside the 8-wide
    /// leaves: the AVX2/AVX-512 leaf kernels test eight triangles per block with no room for a
    /// second primitive kind, and the scenes that use analytic spheres hold a few (lights).
    /// Each query then costs one quadratic per sphere.
    pub fn with_spheres(mut self, spheres: &[Sphere]) -> Result<Self, BuildError> {
        if let Some(sphere) = spheres.iter().position(|s| !s.is_valid()) {
            return Err(BuildError::InvalidSphere {
                sphere,
                center: spheres[sphere].center.to_array(),
                radius: spheres[sphere].radius,
            });
        }
        if spheres.len() >= (SPHERE_ID - 1) as usize {
            return Err(BuildError::TooManyTriangles {
                count: spheres.len(),
            });
        }
        self.spheres = spheres.to_vec();
        Ok(self)
    }

    /// The analytic spheres, in the order given to [`Bvh::with_spheres`].
    pub fn spheres(&self) -> &[Sphere] {
        &self.spheres
    }

    /// The ray in the build's normalised coordinates: origin and interval times `scale`, the
    /// same direction, so `t_internal = t * scale`. Exact for powers of two unless the origin
    /// overflows (then the ray is invalid and hits nothing) or becomes subnormal.
    #[inline(always)]
    pub(crate) fn to_internal(&self, ray: &Ray) -> Ray {
        Ray {
            origin: ray.origin * self.scale,
            direction: ray.direction,
            tmin: ray.tmin * self.scale,
            tmax: ray.tmax * self.scale,
        }
    }

    /// The traversal kernel in use.
    pub fn kernel(&self) -> Kernel {
        self.dispatch.kernel()
    }

    /// Selects a traversal kernel; returns `false` (and changes nothing) if the CPU lacks it.
    /// All kernels give identical results; this is for testing and benchmarking.
    pub fn set_kernel(&mut self, kernel: Kernel) -> bool {
        match Dispatch::new(kernel) {
            Some(d) => {
                self.dispatch = d;
                true
            }
            None => false,
        }
    }

    /// The triangles in leaf order.
    pub fn triangles(&self) -> &TriangleSoA {
        &self.triangles
    }

    /// Number of wide nodes.
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Depth of the tree in wide nodes (0 when empty).
    pub fn depth(&self) -> usize {
        self.depth
    }

    /// Heap bytes held by nodes (256 bytes each) and triangle columns.
    pub fn memory_bytes(&self) -> usize {
        self.nodes.capacity() * size_of::<Node8>()
            + self.triangles.memory_bytes()
            + self.spheres.capacity() * size_of::<Sphere>()
    }
}

#[cfg(test)]
mod tests;
