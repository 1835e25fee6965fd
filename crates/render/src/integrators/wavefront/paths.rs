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
        push_ray(&mut self.rays, &Ray::new(origin, direction));
        self.beta.push(Vec3::ONE);
        self.radiance.push(Vec3::ZERO);
        self.slot.push(slot);
        self.depth.push(1);
        self.prev_pdf.push(1.0);
        self.prev_delta.push(true);
        self.prev_p.push(origin);
        self.sampler.push(sampler);
    }

    /// Keeps the rows whose `alive` flag is set, in order, and drops the rest; `retire(slot,
    /// radiance)` receives each dropped path's result first.
    pub fn compact(&mut self, alive: &[bool], mut retire: impl FnMut(u32, Vec3)) {
        debug_assert_eq!(alive.len(), self.len());
        let mut w = 0;
        for (r, &keep) in alive.iter().enumerate() {
            if !keep {
                retire(self.slot[r], self.radiance[r]);
                continue;
            }
            if w != r {
                let rays = &mut self.rays;
                rays.ox[w] = rays.ox[r];
                rays.oy[w] = rays.oy[r];
                rays.oz[w] = rays.oz[r];
                rays.dx[w] = rays.dx[r];
                rays.dy[w] = rays.dy[r];
                rays.dz[w] = rays.dz[r];
                rays.tmin[w] = rays.tmin[r];
                rays.tmax[w] = rays.tmax[r];
                self.beta[w] = self.beta[r];
                self.radiance[w] = self.radiance[r];
                self.slot[w] = self.slot[r];
                self.depth[w] = self.depth[r];
                self.prev_pdf[w] = self.prev_pdf[r];
                self.prev_delta[w] = self.prev_delta[r];
                self.prev_p[w] = self.prev_p[r];
                self.sampler[w] = self.sampler[r].clone();
            }
            w += 1;
        }
        self.truncate(w);
    }

    fn truncate(&mut self, n: usize) {
        truncate_rays(&mut self.rays, n);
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

/// Appends `ray` to the batch's columns (inlined here, unlike [`RayBatch::push`], since every
/// camera and shadow ray passes through it).
#[inline(always)]
pub fn push_ray(rays: &mut RayBatch, ray: &Ray) {
    rays.ox.push(ray.origin.x);
    rays.oy.push(ray.origin.y);
    rays.oz.push(ray.origin.z);
    rays.dx.push(ray.direction.x);
    rays.dy.push(ray.direction.y);
    rays.dz.push(ray.direction.z);
    rays.tmin.push(ray.tmin);
    rays.tmax.push(ray.tmax);
}

/// Keeps the first `n` rays of the batch (all of them if it holds fewer).
pub fn truncate_rays(rays: &mut RayBatch, n: usize) {
    rays.ox.truncate(n);
    rays.oy.truncate(n);
    rays.oz.truncate(n);
    rays.dx.truncate(n);
    rays.dy.truncate(n);
    rays.dz.truncate(n);
    rays.tmin.truncate(n);
    rays.tmax.truncate(n);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compact_keeps_live_rows_in_order_and_retires_the_rest() {
        let mut paths = PathColumns::default();
        for slot in 0..5 {
            let o = Vec3::splat(slot as f32);
            paths.push_camera(slot, o, Vec3::Z, IndependentSampler::new(0, slot as u64, 0));
            paths.radiance[slot as usize] = o;
        }
        let mut retired = Vec::new();
        paths.compact(&[false, true, false, true, true], |s, l| {
            retired.push((s, l))
        });
        assert_eq!(paths.slot, [1, 3, 4]);
        assert_eq!(paths.rays.ox, [1.0, 3.0, 4.0]);
        assert_eq!(paths.rays.oz, [1.0, 3.0, 4.0]);
        assert_eq!(retired, [(0, Vec3::ZERO), (2, Vec3::splat(2.0))]);
        assert_eq!(paths.sampler.len(), 3);
    }
}
