//! One worker's wave: the path columns, the per-bounce scratch columns and queues, and the
//! bounce loop that runs the stages until the tile's budget is spent.

use super::ahead::AHEAD;
use super::buckets::KindBuckets;
use super::budget::Budget;
use super::camera::refill;
use super::emission::{add_background, add_emission};
use super::light_lanes::{LaneWeighting, LightLanes};
use super::paths::PathColumns;
use super::shade::DiffuseLanes;
use super::shade::{VertexColumns, shade_row};
use super::shadow::ShadowQueue;
use super::surface_lanes::SurfaceLanes;
use super::trace::trace_closest;
use crate::shading::hidden::{is_hidden, past_hidden_emitters};
use crate::shading::mask::{Passage, passage, tracks_validity};
use crate::shading::sphere_surface::sphere_surface_hit;
use crate::shading::surface::SurfaceHit;
use crate::shading::triangle_table::TriangleTable;
use crate::strategy::DirectionSampling;
use crate::strategy::Strategy;
use glam::Vec3;
use radiant_geometry::{Hit, HitBatch, sphere_of};
use radiant_sampling::roulette::RoulettePolicy;
use radiant_scene::Scene;
use std::ops::Range;

/// Paths in flight per wave (defined with the column sizes, the bottom layer of the wavefront).
pub use super::lane_columns::WAVE_SIZE;

/// [`Wave::dest`] of a path that ends.
const GONE: u32 = u32::MAX;

/// A wave and its scratch space, reused from tile to tile (nothing is allocated per path).
#[derive(Debug, Default)]
pub struct Wave {
    paths: PathColumns,
    /// The next bounce's rows: shading appends each path that goes on (the wave's compaction).
    next: PathColumns,
    hits: HitBatch,
    /// Each row's row in `next`, [`GONE`] for a path that ends this bounce.
    dest: Vec<u32>,
    vertex: VertexColumns,
    /// The hits' surfaces, reconstructed by a column kernel.
    surfaces: SurfaceLanes,
    shadow: ShadowQueue,
    /// The hit rows by material kind (used when the scene has more than one kind).
    buckets: KindBuckets,
    /// Whether the scene has more than one material kind, so hits are bucketed.
    bucketed: bool,
    /// The light samples and continuations of diffuse vertices, valued by kernels per batch.
    lanes: DiffuseLanes,
    /// Whether the scene's vertices fit the lanes (at most [`super::light_lanes::LANES`]
    /// lights), so diffuse vertices use them.
    use_lanes: bool,
    /// The scene's triangle facts, memoised in this run (the loop integrator's memo too).
    triangles: TriangleTable,
    /// Per-slot radiance of the tile's budget.
    results: Vec<Vec3>,
    /// Whether this render tracks which paths are valid ([`tracks_validity`]: a scene with
    /// masks and nothing that escaping rays see).
    track: bool,
    /// Per row, whether its path is valid (Mitsuba's `valid_ray`, `shading::mask`); all false
    /// and unread unless `track`.
    valid: Vec<bool>,
    /// The next bounce's `valid`.
    next_valid: Vec<bool>,
    /// The shaded row's `valid` before its vertex validated it (restored if it passes through
    /// a mask).
    was_valid: bool,
}

impl Wave {
    /// Runs the samples in slots `slots` of `budget` and returns their radiance, slot
    /// `slots.start` first.
    pub fn run(
        &mut self,
        scene: &Scene,
        strategy: &Strategy,
        seed: u64,
        budget: &Budget,
        slots: Range<u32>,
    ) -> &[Vec3] {
        self.results.clear();
        self.results.resize(slots.len(), Vec3::ZERO);
        self.paths.clear();
        self.next.clear();
        self.triangles.begin(scene);
        self.bucketed = scene.materials.kinds_present().len() > 1;
        self.track = tracks_validity(scene, strategy);
        self.valid.clear();
        self.use_lanes = LightLanes::fit(scene);
        self.lanes.light.begin(scene, strategy);
        self.lanes.rough_light.begin(scene, strategy);
        self.lanes.continue_in_lanes = strategy.direction != DirectionSampling::Uniform;
        self.lanes.light_in_lanes = !scene.lights.has_special();
        let first = slots.start;
        let mut pending = slots;
        loop {
            refill(
                scene,
                strategy,
                seed,
                budget,
                &mut pending,
                WAVE_SIZE,
                &mut self.paths,
            );
            if self.paths.is_empty() {
                break;
            }
            trace_closest(scene, &self.paths, &mut self.hits);
            self.shade(scene, strategy);
            self.shadow.resolve(scene, &mut self.vertex.direct);
            self.finish_bounce(first);
        }
        &self.results
    }

    /// Stages 2 and 3: the surfaces of all hit rows are reconstructed by the surface kernel,
    /// then each hit adds its emission and is shaded, row by row. With more than one material
    /// kind in the scene, the
    /// hit rows are first bucketed by kind and shaded bucket by bucket; with one, row order is
    /// already a single bucket. The paths that go on are appended to `next` (in shading order)
    /// and `dest` maps each row to its row there.
    fn shade(&mut self, scene: &Scene, strategy: &Strategy) {
        let policy = strategy.roulette();
        let n = self.paths.len();
        self.dest.clear();
        self.dest.resize(n, GONE);
        self.vertex.reset(n);
        self.shadow.clear();
        if self.track {
            // Rows refilled with camera rays start invalid.
            self.valid.resize(n, false);
        }
        let (rays, hits) = (&self.paths.rays, &self.hits);
        self.surfaces
            .build(scene, &mut self.triangles, hits, rays, n);
        self.paths.ahead.fill(&self.paths.sampler, 0..n, AHEAD);
        if !self.bucketed {
            // The hits' triangles taken out for the loop, as `order` below (no reload and bounds
            // check per row).
            let triangles = std::mem::take(&mut self.hits.triangle);
            for (i, &t) in triangles[..n].iter().enumerate() {
                match t {
                    HitBatch::MISS => add_background(scene, strategy, &mut self.paths, i),
                    t => self.shade_hit(scene, strategy, policy, i, t),
                }
            }
            self.hits.triangle = triangles;
            self.flush_lanes(strategy, policy);
            return;
        }
        let (surfaces, paths) = (&self.surfaces, &mut self.paths);
        self.buckets.sort(
            &self.hits,
            n,
            |i| surfaces.kind(i),
            |i| add_background(scene, strategy, paths, i),
        );
        // Taken out for the loop, so that shading (which borrows the wave) cannot change it and
        // its length and rows are not reloaded and checked per row.
        let order = std::mem::take(&mut self.buckets.order);
        for &i in &order {
            let i = i as usize;
            let t = self.hits.triangle[i];
            self.shade_hit(scene, strategy, policy, i, t);
        }
        self.buckets.order = order;
        self.flush_lanes(strategy, policy);
    }

    /// Values what the lanes hold: light samples into the shadow queue, continuations into the
    /// next bounce's rows.
    fn flush_lanes(&mut self, strategy: &Strategy, policy: RoulettePolicy) {
        let lanes = &mut self.lanes;
        let weighting = LaneWeighting::of(strategy);
        lanes.light.flush(weighting, &mut self.shadow);
        lanes.rough_light.flush(weighting, &mut self.shadow);
        let (paths, next) = (&mut self.paths, &mut self.next);
        lanes.next.flush(policy, paths, next, &mut self.dest);
        lanes.rough_next.flush(policy, paths, next, &mut self.dest);
    }

    /// Emission and shading of hit row `i`, which hit triangle `triangle`.
    #[inline]
    fn shade_hit(
        &mut self,
        scene: &Scene,
        strategy: &Strategy,
        policy: RoulettePolicy,
        i: usize,
        triangle: u32,
    ) {
        // An empty column (every scene without instances) costs one test.
        let instanced = !self.hits.instance.is_empty()
            && self.hits.instance[i] != radiant_geometry::NO_INSTANCE;
        let mut s = match sphere_of(triangle) {
            // Instance hits take the loop's scalar path (the surface kernel's columns are
            // world triangles').
            None if instanced => {
                // From the columns (`triangle` may be taken out of them for the row loop).
                let hit = Hit {
                    t: self.hits.t[i],
                    triangle,
                    u: self.hits.u[i],
                    v: self.hits.v[i],
                    instance: self.hits.instance[i],
                };
                let d = self.paths.rays.get(i).direction;
                self.triangles.surface_hit(scene, d, &hit)
            }
            None => self.surfaces.surface(scene, i, triangle),
            Some(k) => {
                // Sphere hits take the scalar path (the surface kernel is the triangles').
                let ray = self.paths.rays.get(i);
                let hit = Hit {
                    t: self.hits.t[i],
                    triangle,
                    u: 0.0,
                    v: 0.0,
                    instance: radiant_geometry::NO_INSTANCE,
                };
                sphere_surface_hit(scene, ray.origin, ray.direction, k, &hit)
            }
        };
        if is_hidden(strategy, self.paths.depth[i], &s) {
            // Under `hide_emitters` the camera ray goes on through emitting shapes: the
            // loop's code, scalar (its surfaces built through the same triangle table).
            let direction = self.paths.rays.get(i).direction;
            match past_hidden_emitters(scene, &mut self.triangles, direction, &s) {
                Some(behind) => s = behind,
                None => return,
            }
        }
        let go = add_emission(scene, strategy, &mut self.paths, i, &s);
        if self.track {
            // Mitsuba validates a path at an emitter and at a vertex that is not its last
            // (`shading::mask`); a pass-through undoes the second below.
            self.was_valid = self.valid[i] || s.light.is_some();
            self.valid[i] |= s.light.is_some() || self.paths.depth[i] < strategy.max_depth;
        }
        if !go {
            return;
        }
        if !s.reflects {
            self.masked_back(policy, i, &s);
            return;
        }
        let lanes = self.use_lanes.then_some(&mut self.lanes);
        let mut passed = false;
        let row = shade_row(
            scene,
            strategy,
            policy,
            i,
            &s,
            &mut self.paths,
            &mut self.next,
            &mut self.vertex,
            &mut self.shadow,
            lanes,
            &mut passed,
        );
        if passed && self.track {
            self.valid[i] = self.was_valid;
        }
        // `dest` starts at GONE for every row (`shade`), and the continuation lanes set
        // their rows' at their flush.
        if let Some(row) = row {
            self.dest[i] = row;
        }
    }

    /// Row `i` at `s`, a masked surface that does not reflect towards its viewer (the back of a
    /// one-sided BSDF): only the mask's null component can go on (the loop's code; no light
    /// samples, the BSDF being black there).
    #[cold]
    #[inline(never)]
    fn masked_back(&mut self, policy: RoulettePolicy, i: usize, s: &SurfaceHit) {
        let (beta, depth) = (self.paths.beta[i], self.paths.depth[i]);
        let direction = self.paths.rays.get(i).direction;
        let stream = &mut self.paths.stream(i);
        match passage(policy, s, direction, beta, depth, stream) {
            Passage::Through(c) => {
                let row = self.next.push_continued(
                    &self.paths,
                    i,
                    &c.ray,
                    c.beta,
                    c.pdf,
                    true,
                    c.ray.origin,
                );
                self.dest[i] = row;
            }
            // The nested BSDF's (failed) sample validates, as Mitsuba's does.
            Passage::Nested => return,
            Passage::Ends => {}
        }
        if self.track {
            self.valid[i] = self.was_valid;
        }
    }

    /// The end of a bounce: each shaded vertex's direct light β·Σ joins its path's radiance
    /// (in `next` if the path goes on), the paths that ended hand their radiance to the
    /// results (slots from `first`), and `next` becomes the wave.
    fn finish_bounce(&mut self, first: u32) {
        let (paths, next) = (&mut self.paths, &mut self.next);
        for &row in &self.vertex.shaded {
            let i = row as usize;
            let direct = paths.beta[i] * self.vertex.direct[i];
            match self.dest[i] {
                GONE => paths.radiance[i] += direct,
                d => next.radiance[d as usize] += direct,
            }
        }
        if self.track {
            // Mitsuba's `valid_ray` (`shading::mask`): an invalid path that ends gives 0, and
            // a path that goes on takes its validity to its next row.
            self.next_valid.clear();
            self.next_valid.resize(next.len(), false);
            for (i, &d) in self.dest.iter().enumerate() {
                match d {
                    GONE if !self.valid[i] => paths.radiance[i] = Vec3::ZERO,
                    GONE => {}
                    d => self.next_valid[d as usize] = self.valid[i],
                }
            }
            std::mem::swap(&mut self.valid, &mut self.next_valid);
        }
        // Zipped (all three columns have the wave's `n` rows): no bounds check per row.
        let rows = self.dest.iter().zip(&paths.slot).zip(&paths.radiance);
        for ((&d, &slot), &radiance) in rows {
            if d == GONE {
                self.results[(slot - first) as usize] = radiance;
            }
        }
        std::mem::swap(paths, next);
        next.clear();
    }
}
