//! Stage 4: the shadow queue, traced as one occlusion stream through the geometry crate's batch
//! API ([`radiant_geometry::Bvh::occluded_batch`]); unoccluded samples add their contribution to
//! their path's direct-light sum.

use glam::Vec3;
use radiant_geometry::{Ray, RayBatch};
use radiant_scene::Scene;

/// Light samples waiting for their visibility test, in the order shading queued them (rows in
/// shading order; one path's samples together, its lights in increasing order).
///
/// Invariant: `rays`, `row` and `contribution` have one entry per queued sample; `row` is the
/// path's row in the wave; `contribution` is f·cosθi·Le·w / p_light, the value of the sample if
/// its segment is unoccluded (already finite).
#[derive(Clone, Debug, Default)]
pub struct ShadowQueue {
    /// The segments, from just off the shading point to just short of the light point, as the
    /// SoA batch the occlusion query reads (filled by shading as it samples the lights).
    pub rays: RayBatch,
    /// Which path each sample belongs to.
    pub row: Vec<u32>,
    /// Each sample's unoccluded contribution.
    pub contribution: Vec<Vec3>,
    /// Occlusion bits of the last [`ShadowQueue::resolve`] (bit `j % 64` of word `j / 64`).
    occluded: Vec<u64>,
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
        self.rays.truncate(0);
        self.row.clear();
        self.contribution.clear();
    }

    /// Queues the sample of path `row` along `ray` worth `contribution` if unoccluded.
    #[inline]
    pub fn push(&mut self, row: u32, ray: Ray, contribution: Vec3) {
        self.rays.push(&ray);
        self.row.push(row);
        self.contribution.push(contribution);
    }

    /// Traces every queued segment for occlusion as one batch, then adds each unoccluded
    /// contribution to `direct[row]` in queue order (so each path's sum is formed in its
    /// lights' order, as the loop integrator forms it).
    pub fn resolve(&mut self, scene: &Scene, direct: &mut [Vec3]) {
        let n = self.len();
        crate::control::count_rays(n as u64);
        self.occluded.clear();
        self.occluded.resize(n.div_ceil(64), 0);
        scene.occluded_batch(&self.rays, &mut self.occluded);
        for (j, (&row, &c)) in self.row.iter().zip(&self.contribution).enumerate() {
            if self.occluded[j / 64] >> (j % 64) & 1 == 0 {
                direct[row as usize] += c;
            }
        }
    }
}
