//! The wave's paths as SoA columns: one row per path in flight.

use super::ahead::{AheadStream, DrawsAhead};
use glam::Vec3;
use radiant_geometry::{Ray, RayBatch};
use radiant_sampling::sampler::PathSampler;

/// Where a batch of camera rays starts: one point for all (a pinhole) or one per ray (a lens
/// or an orthographic camera), as x, y, z columns.
pub enum CameraOrigins<'a> {
    /// Every ray leaves this point.
    Shared(Vec3),
    /// Ray k leaves (`x[k]`, `y[k]`, `z[k]`).
    PerPath([&'a [f32]; 3]),
}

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
    /// The origin of the previous vertex's ray (world; the camera for camera rays): emission
    /// found by `direction` has its light pdf measured from here, where light sampling at that
    /// vertex measured its own.
    pub prev_p: Vec<Vec3>,
    /// The sample's random stream.
    pub sampler: Vec<PathSampler>,
    /// Scratch, not row state: the streams' next requests drawn ahead this bounce
    /// ([`DrawsAhead::fill`] before shading; rows read them through [`Self::stream`]).
    pub ahead: DrawsAhead,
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

    /// Path `i`'s stream, taking its draws ahead ([`AheadStream`]).
    #[inline]
    pub fn stream(&mut self, i: usize) -> AheadStream<'_> {
        AheadStream {
            inner: &mut self.sampler[i],
            ahead: &self.ahead,
            row: i,
        }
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
    pub fn push_camera(&mut self, slot: u32, origin: Vec3, direction: Vec3, sampler: PathSampler) {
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

    /// Appends `directions[0].len()` camera paths whose streams the caller has just appended to
    /// `sampler` (the one column already longer): slots `first_slot, first_slot + 1, …`, rays
    /// from `origins` along `directions` (unit, per axis), and the state [`Self::push_camera`]
    /// gives. Each column grows in one piece (no capacity check per value).
    pub fn extend_camera(
        &mut self,
        first_slot: u32,
        origins: CameraOrigins,
        directions: [&[f32]; 3],
    ) {
        let n = directions[0].len();
        let len = self.len() + n;
        debug_assert_eq!(self.sampler.len(), len);
        let r = &mut self.rays;
        match origins {
            CameraOrigins::Shared(origin) => {
                r.ox.resize(len, origin.x);
                r.oy.resize(len, origin.y);
                r.oz.resize(len, origin.z);
                self.prev_p.resize(len, origin);
            }
            CameraOrigins::PerPath([x, y, z]) => {
                r.ox.extend_from_slice(x);
                r.oy.extend_from_slice(y);
                r.oz.extend_from_slice(z);
                self.prev_p
                    .extend((0..n).map(|k| Vec3::new(x[k], y[k], z[k])));
            }
        }
        r.dx.extend_from_slice(directions[0]);
        r.dy.extend_from_slice(directions[1]);
        r.dz.extend_from_slice(directions[2]);
        // Ray::new's interval.
        r.tmin.resize(len, 0.0);
        r.tmax.resize(len, f32::INFINITY);
        self.beta.resize(len, Vec3::ONE);
        self.radiance.resize(len, Vec3::ZERO);
        self.slot.extend(first_slot..first_slot + n as u32);
        self.depth.resize(len, 1);
        self.prev_pdf.resize(len, 1.0);
        self.prev_delta.resize(len, true);
    }

    /// Appends path `i` of `from` as it goes on from its vertex: its next `ray`, throughput
    /// `beta`, the density `pdf` (`is_delta`) of the ray's direction and its origin `p`; its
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
    fn camera_rows_appended_in_one_piece_are_pushed_rows() {
        let (o, d) = (Vec3::new(1.0, 2.0, 3.0), [Vec3::X, Vec3::Y, Vec3::NEG_Z]);
        let mut pushed = PathColumns::default();
        pushed.push_camera(4, o, Vec3::Z, PathSampler::new(false, 0, 9, 0));
        let mut extended = pushed.clone();
        for (k, &dir) in d.iter().enumerate() {
            pushed.push_camera(
                5 + k as u32,
                o,
                dir,
                PathSampler::new(false, 1, k as u64, 2),
            );
        }
        extended
            .sampler
            .extend((0..3).map(|k| PathSampler::new(false, 1, k, 2)));
        let axis = |a: usize| d.map(|v| v[a]);
        let (x, y, z) = (axis(0), axis(1), axis(2));
        extended.extend_camera(5, CameraOrigins::Shared(o), [&x, &y, &z]);
        assert_eq!(format!("{extended:?}"), format!("{pushed:?}"));
        // Negative control: another first slot gives other rows.
        let mut other = PathColumns::default();
        other.sampler.push(PathSampler::new(false, 0, 9, 0));
        other.extend_camera(3, CameraOrigins::Shared(o), [&[0.0], &[0.0], &[1.0]]);
        assert_ne!(
            format!("{other:?}"),
            format!("{:?}", {
                let mut p = PathColumns::default();
                p.push_camera(4, o, Vec3::Z, PathSampler::new(false, 0, 9, 0));
                p
            })
        );
    }

    #[test]
    fn a_continued_row_keeps_its_sample_and_steps_its_depth() {
        let mut from = PathColumns::default();
        for slot in 0..3 {
            let o = Vec3::splat(slot as f32);
            from.push_camera(slot, o, Vec3::Z, PathSampler::new(false, 0, slot as u64, 0));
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
        let mut b = PathSampler::new(false, 0, 2, 0);
        assert_eq!(a.next_f64(), b.next_f64());
    }
}
