//! Packet queries: up to eight rays traced together through the wide BVH, one ray per SIMD
//! lane (ray-parallel, where [`crate::traverse`] is child-parallel for one ray).
//!
//! A packet visits the union of the nodes its rays visit: at each node every child box is
//! tested against all eight rays at once, and every triangle of a hit leaf against all the rays
//! that reached it at once. Coherent rays (camera rays of one pixel, shadow rays from nearby
//! points, rays sorted by origin and direction) share most of their nodes, so the per-node and
//! per-triangle work is amortised over the packet (Wald et al. 2001, "Interactive Rendering with
//! Coherent Ray Tracing"; Áfra et al. 2016, "Local Shading Coherence Extraction for SIMD-Efficient
//! Path Tracing on CPUs").
//!
//! Status: the ray-parallel AVX2 kernel was written for the CWBVH node layout; since traversal
//! moved to Radiant's own 8-wide f32 nodes ([`crate::traverse`]), a packet is answered ray by
//! ray with the single-ray kernel until that kernel is ported (see docs/benchmarks.md, render).
//!
//! Results are bit-identical to [`Bvh::intersect`] and [`Bvh::occluded`] ray for ray: each lane
//! evaluates the single-ray box test's f32 operations (the same conservative slab test, so a box
//! holding the answer is never culled) and the watertight triangle test's exact f32 operations
//! (lanes needing the f64 fallback take the scalar test), and the closest hit is the
//! lexicographic minimum of (t, triangle id), which does not depend on visiting order.

#[cfg(test)]
mod tests;

use crate::{Bvh, Hit, Ray};

/// Rays per packet: one per lane of an 8 × f32 register.
pub const PACKET: usize = 8;

impl Bvh {
    /// The closest hit of each of `rays` (at most [`PACKET`]), traced as one packet, into
    /// `hits[..rays.len()]`. The same answers as [`Bvh::intersect`] ray by ray.
    pub fn intersect_packet(&self, rays: &[Ray], hits: &mut [Option<Hit>]) {
        assert!(
            rays.len() <= PACKET && hits.len() >= rays.len(),
            "packet too large"
        );
        for (ray, hit) in rays.iter().zip(hits.iter_mut()) {
            *hit = self.intersect(ray);
        }
    }

    /// Occlusion of each of `rays` (at most [`PACKET`]), traced as one packet: bit `i` is set
    /// when ray `i` hits anything. The same answers as [`Bvh::occluded`] ray by ray.
    pub fn occluded_packet(&self, rays: &[Ray]) -> u8 {
        assert!(rays.len() <= PACKET, "packet too large");
        let mut mask = 0;
        for (i, ray) in rays.iter().enumerate() {
            mask |= (self.occluded(ray) as u8) << i;
        }
        mask
    }
}
