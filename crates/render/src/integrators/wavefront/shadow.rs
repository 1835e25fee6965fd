//! Stage 4: the shadow queue, traced as one occlusion stream; unoccluded samples add their
//! contribution to their path's direct-light sum.

use super::order::{Bounds, sort_by_key};
use super::trace::TraceScratch;
use glam::Vec3;
use radiant_geometry::{PACKET, Ray, RayBatch};
use radiant_scene::Scene;

/// Light samples waiting for their visibility test, in the order shading queued them (for one
/// path: its lights in increasing order).
///
/// Invariant: `rays`, `row` and `contribution` have one entry per queued sample; `row` is the
/// path's row in the wave; `contribution` is f·cosθi·Le·w / p_light, the value of the sample if
/// its segment is unoccluded (already finite).
#[derive(Clone, Debug, Default)]
pub struct ShadowQueue {
    /// The segments, from just off the shading point to just short of the light point.
    pub rays: RayBatch,
    /// Which path each sample belongs to.
    pub row: Vec<u32>,
    /// Each sample's unoccluded contribution.
    pub contribution: Vec<Vec3>,
    /// Occlusion bits, one per sample (bit `i % 64` of word `i / 64`).
    pub occluded: Vec<u64>,
}

impl ShadowQueue {
    /// Number of queued samples.
    #[inline]
    pub fn len(&self) -> usize {
        self.row.len()
    }

    /// Whether nothing is queued.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.row.is_empty()
    }

    /// Empties the queue, keeping the allocations.
    pub fn clear(&mut self) {
        let r = &mut self.rays;
        for column in [
            &mut r.ox,
            &mut r.oy,
            &mut r.oz,
            &mut r.dx,
            &mut r.dy,
            &mut r.dz,
            &mut r.tmin,
            &mut r.tmax,
        ] {
            column.clear();
        }
        self.row.clear();
        self.contribution.clear();
    }

    /// Queues the sample of path `row` along `ray` worth `contribution` if unoccluded.
    #[inline]
    pub fn push(&mut self, row: u32, ray: &Ray, contribution: Vec3) {
        self.rays.push(ray);
        self.row.push(row);
        self.contribution.push(contribution);
    }

    /// Traces every queued segment for occlusion, in the coherent order of [`Bounds::segment_key`]: eight at a time
    /// ([`radiant_geometry::Bvh::occluded_packet`]) when all eight end in the same cell (the same
    /// light, or the same part of it), one at a time otherwise; then
    /// adds each unoccluded contribution to `direct[row]` in queue order (so each path's sum is
    /// formed in its lights' order, as the loop integrator forms it).
    pub fn resolve(
        &mut self,
        scene: &Scene,
        bounds: &Bounds,
        buffers: &mut TraceScratch,
        direct: &mut [Vec3],
    ) {
        crate::control::count_rays(self.len() as u64);
        self.occluded.clear();
        self.occluded.resize(self.len().div_ceil(64), 0);
        let r = &self.rays;
        buffers.keys.clear();
        buffers.keys.extend((0..self.len()).map(|i| {
            let origin = Vec3::new(r.ox[i], r.oy[i], r.oz[i]);
            bounds.segment_key(origin, origin + Vec3::new(r.dx[i], r.dy[i], r.dz[i]))
        }));
        sort_by_key(&buffers.keys, &mut buffers.order, &mut buffers.scratch);
        let mut rays = [Ray::new(Vec3::ZERO, Vec3::Z); PACKET];
        for packet in buffers.order.chunks(PACKET) {
            let key = |j: usize| buffers.keys[packet[j] as usize] >> 4;
            let blocked = if key(0) == key(packet.len() - 1) {
                for (ray, &i) in rays.iter_mut().zip(packet) {
                    *ray = r.get(i as usize);
                }
                scene.bvh.occluded_packet(&rays[..packet.len()])
            } else {
                let mut bits = 0u8;
                for (lane, &i) in packet.iter().enumerate() {
                    bits |= (scene.bvh.occluded(&r.get(i as usize)) as u8) << lane;
                }
                bits
            };
            for (lane, &i) in packet.iter().enumerate() {
                let i = i as usize;
                self.occluded[i / 64] |= u64::from(blocked >> lane & 1) << (i % 64);
            }
        }
        for (i, (&row, &c)) in self.row.iter().zip(&self.contribution).enumerate() {
            if self.occluded[i / 64] >> (i % 64) & 1 == 0 {
                direct[row as usize] += c;
            }
        }
    }
}
