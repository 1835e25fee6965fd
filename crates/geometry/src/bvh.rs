//! [`Bvh`]: the built tree with its triangles, and the single-ray queries.

use crate::node::Node8;
use crate::soa::TriangleSoA;
use crate::traverse::{Dispatch, Kernel};
use crate::{Hit, Ray};

/// An 8-wide BVH over triangles in leaf order: obvhs builds a binary BVH, which the build
/// collapses into nodes of eight uncompressed f32 child boxes for traversal.
///
/// Invariants (established by [`Bvh::build`]): every child index and leaf in `nodes` is in
/// bounds of `nodes` and `triangles` (see `Node8`); the tree is at most
/// [`MAX_DEPTH`](crate::MAX_DEPTH) deep.
#[derive(Clone, Debug)]
pub struct Bvh {
    pub(crate) nodes: Vec<Node8>,
    pub(crate) triangles: TriangleSoA,
    pub(crate) depth: usize,
    /// The power of two the build multiplied every vertex by (see `Bvh::build`); queries
    /// multiply ray origins and distances by it and divide hit distances by it, exactly.
    pub(crate) scale: f32,
    pub(crate) dispatch: Dispatch,
}

impl Bvh {
    /// The closest hit in `[ray.tmin, ray.tmax]`, or `None` (also for invalid rays, see [`Ray`]).
    /// When several triangles are hit at exactly the same distance, the smallest id wins.
    #[inline]
    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        let hit = self
            .dispatch
            .closest(&self.nodes, &self.triangles, &self.to_internal(ray))?;
        Some(Hit {
            t: hit.t / self.scale,
            ..hit
        })
    }

    /// Whether any triangle is hit in `[ray.tmin, ray.tmax]` (false for invalid rays).
    #[inline]
    pub fn occluded(&self, ray: &Ray) -> bool {
        self.dispatch
            .occluded(&self.nodes, &self.triangles, &self.to_internal(ray))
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
        self.nodes.capacity() * size_of::<Node8>() + self.triangles.memory_bytes()
    }
}

#[cfg(test)]
mod tests;
