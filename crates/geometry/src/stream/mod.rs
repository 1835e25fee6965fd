//! Packet queries: up to eight rays handed to the BVH together (the wavefront integrator's
//! sorted streams are traced through this API).
//!
//! A ray-parallel packet visits the union of the nodes its rays visit and amortises each node
//! and triangle test over its lanes (Wald et al. 2001, "Interactive Rendering with Coherent Ray
//! Tracing"); that pays on deep trees with coherent rays. Status: each packet is answered ray by
//! ray with the single-ray kernel. A ray-parallel AVX2 kernel on the 8-wide f32 nodes was
//! written and measured: bit-identical, but about 5 % slower in the wavefront on the bench
//! scenes, whose trees are too small for packets to share work (docs/benchmarks.md, "render").
//!
//! Results are the single-ray queries' ([`Bvh::intersect`], [`Bvh::occluded`]) ray for ray,
//! which any future packet kernel must keep (the tests compare them exactly).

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
