//! What the loop integrator asks of guiding along one path ([`Guidance`]): the quadtree that
//! guides a vertex, and, while training, the incident radiance each vertex's continuation
//! found, recorded into the tree when the path ends.
//!
//! The record at a vertex v (Müller et al. 2017, §3.1 and §5): L̂ᵢ(v, ωᵢ), the radiance the
//! estimator found arriving at v along its sampled direction ωᵢ, is every contribution c the
//! path adds after leaving v divided by the throughput β_{v+1} it carried there (c = β_k·X
//! for a later vertex k, so c/β_{v+1} is the sum over k of β_k/β_{v+1}·X, roulette included),
//! per RGB channel. The recorded flux is the channel mean of L̂ᵢ over the density p(ωᵢ) that
//! chose ωᵢ: an estimate of the incident flux over the quadtree leaf holding ωᵢ, which is
//! what [`SdTree::record`] accumulates. Contributions made at v itself (its next-event
//! estimate) arrive from another direction and are not credited to v. Vertices whose direction
//! came from a delta lobe record nothing (no density).

use super::error::GuidingError;
use super::records::GuideRecords;
use super::sd_tree::SdTree;
use glam::Vec3;
use radiant_sampling::guiding::Quadtree;

/// The guiding a path tracer consults: implemented by [`NoGuidance`] (the unguided estimator,
/// every call a no-op that monomorphisation removes) and [`Guided`].
pub trait Guidance<'t> {
    /// The quadtree guiding a vertex at `p`, or `None` when unguided.
    fn guide_at(&self, p: Vec3) -> Option<&'t Quadtree>;
    /// The estimator added `c` to the path's radiance: credit it to the vertices left so far.
    fn add(&mut self, c: Vec3);
    /// The path left the vertex at `p` along world direction `wi`, chosen with density `pdf`
    /// per sr (`delta`: by a delta lobe), with throughput `beta` after that vertex.
    fn leave(&mut self, p: Vec3, wi: Vec3, pdf: f32, delta: bool, beta: Vec3);
    /// The path ended: record its vertices.
    fn end_path(&mut self);
}

/// No guiding.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoGuidance;

impl<'t> Guidance<'t> for NoGuidance {
    #[inline(always)]
    fn guide_at(&self, _p: Vec3) -> Option<&'t Quadtree> {
        None
    }
    #[inline(always)]
    fn add(&mut self, _c: Vec3) {}
    #[inline(always)]
    fn leave(&mut self, _p: Vec3, _wi: Vec3, _pdf: f32, _delta: bool, _beta: Vec3) {}
    #[inline(always)]
    fn end_path(&mut self) {}
}

/// A vertex a training path left, with the radiance credited to it so far.
#[derive(Clone, Copy, Debug)]
struct PathVertex {
    p: Vec3,
    wi: Vec3,
    /// Density per sr of `wi`.
    pdf: f32,
    /// 1/β_{v+1} per channel (0 where β_{v+1} is 0: no contribution can come through it).
    inv_beta: Vec3,
    /// L̂ᵢ so far, per channel.
    radiance: Vec3,
}

/// Guiding by a trained tree; with a [`PathRecorder`], also recording into it (training).
pub struct Guided<'t, 'r> {
    /// The tree whose sampling quadtrees guide.
    pub tree: &'t SdTree,
    /// Where this thread's records go, while training.
    pub recorder: Option<&'r mut PathRecorder>,
}

/// One thread's records of a training iteration, and the vertices of the path in flight.
#[derive(Debug)]
pub struct PathRecorder {
    records: GuideRecords,
    vertices: Vec<PathVertex>,
    error: Option<GuidingError>,
}

impl PathRecorder {
    /// Empty records for `tree`'s current iteration.
    pub fn new(tree: &SdTree) -> Self {
        Self {
            records: tree.new_records(),
            vertices: Vec::new(),
            error: None,
        }
    }

    /// Add `other`'s records (exact: any grouping and order gives the same bits).
    pub fn merge(mut self, other: PathRecorder) -> Self {
        if self.error.is_none() {
            self.error = other.error;
        }
        if let Err(e) = self.records.merge(&other.records)
            && self.error.is_none()
        {
            self.error = Some(e);
        }
        self
    }

    /// The records, or the first error recording met.
    pub fn into_records(self) -> Result<GuideRecords, GuidingError> {
        match self.error {
            Some(e) => Err(e),
            None => Ok(self.records),
        }
    }
}

impl<'t> Guidance<'t> for Guided<'t, '_> {
    #[inline]
    fn guide_at(&self, p: Vec3) -> Option<&'t Quadtree> {
        Some(self.tree.guide_at(p))
    }

    #[inline]
    fn add(&mut self, c: Vec3) {
        if let Some(r) = self.recorder.as_deref_mut() {
            for v in &mut r.vertices {
                v.radiance += c * v.inv_beta;
            }
        }
    }

    #[inline]
    fn leave(&mut self, p: Vec3, wi: Vec3, pdf: f32, delta: bool, beta: Vec3) {
        if let Some(r) = self.recorder.as_deref_mut()
            && !delta
        {
            let inv = |b: f32| if b > 0.0 { 1.0 / b } else { 0.0 };
            r.vertices.push(PathVertex {
                p,
                wi,
                pdf,
                inv_beta: Vec3::new(inv(beta.x), inv(beta.y), inv(beta.z)),
                radiance: Vec3::ZERO,
            });
        }
    }

    fn end_path(&mut self) {
        if let Some(r) = self.recorder.as_deref_mut() {
            for v in r.vertices.drain(..) {
                let flux = v.radiance.element_sum() / 3.0 / v.pdf;
                if let Err(e) = self.tree.record(&mut r.records, v.p, v.wi, flux)
                    && r.error.is_none()
                {
                    r.error = Some(e);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::guiding::GuidingConfig;

    /// Two vertices and a delta one: each records the contributions after it over its
    /// throughput, over its pdf (7 + 3 = 10 in all); the delta vertex and the contribution
    /// made before the first vertex record nothing.
    #[test]
    fn vertices_record_what_came_after_them_over_throughput_and_pdf() {
        let mut tree = SdTree::new(Vec3::ZERO, Vec3::ONE, GuidingConfig::default()).unwrap();
        let mut recorder = PathRecorder::new(&tree);
        let mut g = Guided {
            tree: &tree,
            recorder: Some(&mut recorder),
        };
        g.add(Vec3::splat(100.0));
        g.leave(Vec3::splat(0.5), Vec3::Z, 0.5, false, Vec3::splat(2.0));
        g.add(Vec3::new(4.0, 2.0, 6.0));
        g.leave(Vec3::splat(0.5), Vec3::X, 1.0, true, Vec3::splat(1.5));
        g.leave(Vec3::splat(0.5), -Vec3::Z, 1.0, false, Vec3::ONE);
        g.add(Vec3::splat(3.0));
        g.end_path();
        let records = recorder.into_records().unwrap();
        assert_eq!(records.accepted(), 2);
        tree.finish_iteration(&[records]).unwrap();
        // Vertex 1: channel mean of (4, 2, 6) + (3, 3, 3) = 7, / β 2 / pdf 0.5 = 7; vertex 3:
        // 3 / β 1 / pdf 1 = 3.
        let total = tree.leaf_sampling(0).total_flux();
        assert!((total - 10.0).abs() < 1e-4, "{total}");
    }
}
