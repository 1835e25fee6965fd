//! The wave's paths as SoA columns: one row per path in flight.

use glam::Vec3;
use radiant_geometry::{Ray, RayBatch};
use radiant_sampling::sampler::IndependentSampler;

/// The state a path carries from bounce to bounce (pbrt-v4 §15.1's `RayQueue` and
/// `PixelSampleState`, merged): the ray to trace next, the throughput β, the radiance gathered
/// so far, where the sample goes, and what MIS needs of the previous bounce.
///
/// Invariants: every column (and every column of `rays`) has `len()` rows; ray directions are
/// unit length, with `[tmin, tmax] = [0, ∞)`; `depth` is the index (from 1) of the segment
/// `origin + t·direction` about to be traced, at most the strategy's
/// `max_depth`; `prev_pdf` is the solid-angle density (sr⁻¹) with which the previous vertex
/// chose `direction`, meaningful only when `prev_delta` is false (camera rays and delta BSDF
/// samples set it true); `sampler` is the sample's own stream, positioned exactly where the loop
/// integrator's stream would be at this point of the same path.
#[derive(Clone, Debug, Default)]
pub struct PathColumns {
    /// The rays to trace next (world), as the geometry crate's SoA batch: written here by the
    /// stages that make the rays (refill and shading) and traced as they are.
    pub rays: RayBatch,
    /// Throughput β: the path's f·cos/pdf product so far, divided by roulette survival
    /// probabilities.
    pub beta: Vec<Vec3>,
    /// Radiance gathered so far (W·sr⁻¹·m⁻², RGB).
    pub radiance: Vec<Vec3>,
    /// The sample's slot in the tile's budget (see [`super::budget`]).
    pub slot: Vec<u32>,
    /// The segment about to be traced (1 for camera rays).
    pub depth: Vec<u32>,
    /// Solid-angle density of the previous direction sample.
    pub prev_pdf: Vec<f32>,
    /// Whether the previous direction had no density (camera or delta BSDF).
    pub prev_delta: Vec<bool>,
    /// The previous vertex (world; the camera for camera rays): emission found by `direction`
    /// has its light pdf measured from here, not from the offset `origin`.
    pub prev_p: Vec<Vec3>,
    /// The sample's random stream.
    pub sampler: Vec<IndependentSampler>,
}

impl PathColumns {
    /// Number of paths.
    #[inline]
    pub fn len(&self) -> usize {
        self.slot.len()
    }

    /// Whether there are no paths.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.slot.is_empty()
    }

    /// Unit direction of path `i`'s ray.
    #[inline]
    pub fn direction(&self, i: usize) -> Vec3 {
        Vec3::new(self.rays.dx[i], self.rays.dy[i], self.rays.dz[i])
    }

    /// Sets path `i`'s next ray.
    #[inline]
    pub fn set_ray(&mut self, i: usize, ray: &Ray) {
        let r = &mut self.rays;
        (r.ox[i], r.oy[i], r.oz[i]) = (ray.origin.x, ray.origin.y, ray.origin.z);
        (r.dx[i], r.dy[i], r.dz[i]) = (ray.direction.x, ray.direction.y, ray.direction.z);
        (r.tmin[i], r.tmax[i]) = (ray.tmin, ray.tmax);
    }

    /// Removes every path, keeping the allocations.
    pub fn clear(&mut self) {
        self.truncate(0);
    }

    /// Appends a camera path: β = 1, no radiance yet, depth 1, and a "delta" previous bounce
    /// (emission seen directly takes MIS weight 1).
    #[inline]
    pub fn push_camera(
        &mut self,
        slot: u32,
        origin: Vec3,
        direction: Vec3,
        sampler: IndependentSampler,
    ) {
        self.rays.push(&Ray::new(origin, direction));
        self.beta.push(Vec3::ONE);
        self.radiance.push(Vec3::ZERO);
        self.slot.push(slot);
        self.depth.push(1);
        self.prev_pdf.push(1.0);
        self.prev_delta.push(true);
        self.prev_p.push(origin);
        self.sampler.push(sampler);
    }

    /// Appends path `i` of `from` as it goes on from its vertex: its next `ray`, throughput
    /// `beta`, the density `pdf` (`is_delta`) of the ray's direction and the vertex `p`; its
    /// slot, radiance and stream are carried over and its depth steps by one. Returns the new
    /// row. This is how the wave's rows are compacted: shading appends every path that goes on
    /// to the next bounce's columns, so nothing is moved afterwards.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn push_continued(
        &mut self,
        from: &PathColumns,
        i: usize,
        ray: &Ray,
        beta: Vec3,
        pdf: f32,
        is_delta: bool,
        p: Vec3,
    ) -> u32 {
        let row = self.len() as u32;
        self.rays.push(ray);
        self.beta.push(beta);
        self.radiance.push(from.radiance[i]);
        self.slot.push(from.slot[i]);
        self.depth.push(from.depth[i] + 1);
        self.prev_pdf.push(pdf);
        self.prev_delta.push(is_delta);
        self.prev_p.push(p);
        self.sampler.push(from.sampler[i].clone());
        row
    }

    /// Keeps the first `n` rows.
    pub fn truncate(&mut self, n: usize) {
        self.rays.truncate(n);
        self.beta.truncate(n);
        self.radiance.truncate(n);
        self.slot.truncate(n);
        self.depth.truncate(n);
        self.prev_pdf.truncate(n);
        self.prev_delta.truncate(n);
        self.prev_p.truncate(n);
        self.sampler.truncate(n);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use radiant_sampling::sampler::Sampler;

    #[test]
    fn a_continued_row_keeps_its_sample_and_steps_its_depth() {
        let mut from = PathColumns::default();
        for slot in 0..3 {
            let o = Vec3::splat(slot as f32);
            from.push_camera(slot, o, Vec3::Z, IndependentSampler::new(0, slot as u64, 0));
            from.radiance[slot as usize] = o;
        }
        let mut next = PathColumns::default();
        let ray = Ray::new(Vec3::X, Vec3::Y);
        for (k, i) in [2, 0].into_iter().enumerate() {
            let row = next.push_continued(&from, i, &ray, Vec3::splat(0.5), 0.25, false, Vec3::Z);
            assert_eq!(row, k as u32);
        }
        assert_eq!(next.slot, [2, 0]);
        assert_eq!(next.radiance, [Vec3::splat(2.0), Vec3::ZERO]);
        assert_eq!(next.depth, [2, 2]);
        assert_eq!(next.rays.ox, [1.0, 1.0]);
        assert_eq!(next.rays.dy, [1.0, 1.0]);
        assert_eq!(next.prev_pdf, [0.25, 0.25]);
        assert_eq!(next.prev_delta, [false, false]);
        let mut a = next.sampler[0].clone();
        let mut b = IndependentSampler::new(0, 2, 0);
        assert_eq!(a.next_f64(), b.next_f64());
    }
}
