//! The wavefront path tracer (pbrt-v4 ch. 15; Laine, Karras and Aila 2013, "Megakernels
//! Considered Harmful"): instead of following one path to its end, each worker keeps a *wave*
//! of paths in SoA columns and advances all of them one bounce at a time, stage by stage:
//!
//! 1. [`trace`]: closest hits of every live path's ray, as one stream, sorted for coherence
//!    ([`order`]: direction octant, then the Morton code of the origin) and traced in packets of
//!    eight rays (`radiant_geometry::Bvh::intersect_packet`);
//! 2. [`emission`]: misses and emitter hits add their MIS-weighted emission (the light pdf
//!    includes the pick probability);
//! 3. [`sort`]: a counting sort buckets the hits by material kind, and [`shade`] runs each
//!    kind's kernel over its bucket: light samples into the [`shadow`] queue, the continuation
//!    direction, the throughput update and Russian roulette;
//! 4. [`shadow`]: the shadow queue is traced as an occlusion stream (sorted by the segments'
//!    target cell, so segments to one light go together; packets of eight where they end in the
//!    same cell), and the unoccluded contributions are added;
//! 5. [`paths`]: finished paths leave (compaction) and [`camera`] refills the wave from the
//!    tile's [`budget`] of camera samples.
//!
//! It is the same estimator as the [loop integrator](super::path_loop), path for path: every
//! sample keeps its own `IndependentSampler::new(pixel, sample, seed)` stream and draws the same
//! numbers for the same decisions, the stages perform the loop's floating-point operations in
//! the loop's order, and results are added to the film in the loop's (pixel, sample) order. So
//! the two integrators give bit-identical images under every strategy, whatever the thread
//! count (the `wavefront` integration tests check this). Tracing order and packets change only
//! when a ray is traced, never its answer: the packet queries are bit-identical to single rays.
//!
//! Speed against the loop is measured by the `render` bench (`docs/benchmarks.md`).

pub mod budget;
pub mod camera;
pub mod emission;
pub mod order;
pub mod paths;
pub mod shade;
pub mod shadow;
pub mod sort;
pub mod trace;
pub mod wave;

use crate::film::FilmTile;
use crate::render::RenderSettings;
use budget::Budget;
use radiant_scene::Scene;
use std::cell::RefCell;
use wave::Wave;

/// Slots one [`Wave::run`] takes at most: the results of a tile with many samples per pixel are
/// buffered (and added to the film) this many at a time, so the buffer stays small (12 bytes
/// per slot) whatever the spp.
pub const SLOTS_PER_RUN: u32 = 1 << 16;

thread_local! {
    /// Each worker thread's wave, reused across the tiles it renders.
    static WAVE: RefCell<Wave> = RefCell::new(Wave::default());
}

/// Renders samples `first_sample .. first_sample + spp` of every pixel of `tile` with this
/// thread's wave, adding the results onto what the tile holds in
/// the loop integrator's order.
pub fn add_tile_samples(scene: &Scene, settings: &RenderSettings, tile: &mut FilmTile) {
    let bounds = tile.bounds();
    let budget = Budget {
        bounds,
        spp: settings.spp,
        first_sample: settings.first_sample,
        image_width: scene.camera.resolution[0],
    };
    let total = budget.len() as u32;
    WAVE.with(|wave| {
        let mut wave = wave.borrow_mut();
        let mut start = 0;
        while start < total {
            let end = total.min(start.saturating_add(SLOTS_PER_RUN));
            let results = wave.run(
                scene,
                &settings.strategy,
                settings.seed,
                &budget,
                start..end,
            );
            for (slot, &radiance) in (start..end).zip(results) {
                let (x, y) = budget.pixel(slot);
                tile.add_sample(x, y, radiance);
            }
            start = end;
        }
    });
}
