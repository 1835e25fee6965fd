//! Stage 4: the shadow queue, traced as one occlusion stream in queue order; unoccluded samples
//! add their contribution to their path's direct-light sum.

use glam::Vec3;
use radiant_geometry::Ray;
use radiant_scene::Scene;

/// Light samples waiting for their visibility test, in the order shading queued them (rows in
/// increasing order; for one path, its lights in increasing order).
///
/// Invariant: `rays`, `row` and `contribution` have one entry per queued sample; `row` is the
/// path's row in the wave; `contribution` is f·cosθi·Le·w / p_light, the value of the sample if
/// its segment is unoccluded (already finite).
#[derive(Clone, Debug, Default)]
pub struct ShadowQueue {
    /// The segments, from just off the shading point to just short of the light point.
    pub rays: Vec<Ray>,
    /// Which path each sample belongs to.
    pub row: Vec<u32>,
    /// Each sample's unoccluded contribution.
    pub contribution: Vec<Vec3>,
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
        self.rays.clear();
        self.row.clear();
        self.contribution.clear();
    }

    /// Queues the sample of path `row` along `ray` worth `contribution` if unoccluded.
    #[inline]
    pub fn push(&mut self, row: u32, ray: Ray, contribution: Vec3) {
        self.rays.push(ray);
        self.row.push(row);
        self.contribution.push(contribution);
    }

    /// Traces every queued segment for occlusion, in queue order, and adds each unoccluded
    /// contribution to `direct[row]` (so each path's sum is formed in its lights' order, as the
    /// loop integrator forms it).
    pub fn resolve(&self, scene: &Scene, direct: &mut [Vec3]) {
        crate::control::count_rays(self.len() as u64);
        for ((ray, &row), &c) in self.rays.iter().zip(&self.row).zip(&self.contribution) {
            if !scene.bvh.occluded(ray) {
                direct[row as usize] += c;
            }
        }
    }
}
