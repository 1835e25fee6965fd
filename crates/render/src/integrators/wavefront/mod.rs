//! The wavefront path tracer (pbrt-v4 ch. 15; Laine, Karras and Aila 2013, "Megakernels
//! Considered Harmful"): instead of following one path to its end, each worker keeps a *wave*
//! of paths in SoA columns and advances all of them one bounce at a time, stage by stage:
//!
//! 1. [`trace`]: closest hits of every live path's ray, as one stream through the geometry
//!    crate's batch API over the wave's SoA ray columns, in row (slot) order;
//! 2. [`surface_lanes`]: the hits' surfaces (point, error bound, normals, shading frame, ωo)
//!    are reconstructed by one column kernel over the wave's rows, SIMD across rows, with the
//!    scalar code's function applied lane by lane;
//!    [`buckets`]: the hit rows are bucketed by material kind (a counting sort keyed by the
//!    triangle facts' material; skipped when the scene has a single kind), and
//!    [`emission`]: misses and emitter hits add their MIS-weighted emission (the light pdf
//!    includes the pick probability);
//! 3. [`shade`]: bucket by bucket, each hit is shaded through the shared scalar dispatch on its
//!    material kind (so every kind is handled): light samples into the [`shadow`] queue, the
//!    continuation direction, the throughput update and Russian roulette. Emission and shading
//!    run fused, row by row, from the surface columns. Diffuse and GGX rough-conductor
//!    vertices (without a Fresnel term, under BSDF sampling) only draw their random numbers and
//!    pick their light points there: their light samples ([`light_lanes`]) and continuations
//!    ([`continue_lanes`]) are valued afterwards by column kernels, one set of lanes per BSDF,
//!    SIMD across vertices, with the scalar code's operations;
//! 4. [`shadow`]: the shadow queue is traced as an occlusion stream through the batch API, and
//!    the unoccluded contributions are added;
//! 5. [`paths`]: the paths that go on were appended by shading to the next bounce's columns
//!    (the compaction), finished ones hand in their radiance, and [`camera`] refills the wave
//!    from the tile's [`budget`] of camera samples.
//!
//! The design's ray sorts (rays by direction octant and origin Morton code, shadow rays by target
//! cell) and 8-ray packets were measured and removed: on the bench scenes (tiny trees) they cost
//! more than they saved (`docs/benchmarks-history.md`, "render").
//!
//! It is the same estimator as the [loop integrator](super::path_loop), path for path: every
//! sample keeps its own `Strategy::path_sampler(pixel, sample, seed)` stream and draws the same
//! numbers for the same decisions, the stages perform the loop's floating-point operations in
//! the loop's order, and results are added to the film in the loop's (pixel, sample) order. So
//! the two integrators give bit-identical images under every strategy, whatever the thread
//! count (the `wavefront` integration tests check this).
//!
//! Speed against the loop is measured by the `render` bench (`docs/benchmarks.md`).

pub mod ahead;
pub mod buckets;
pub mod budget;
pub mod camera;
pub mod continue_lanes;
pub mod emission;
pub mod lane_columns;
pub mod light_lanes;
pub mod paths;
pub mod shade;
pub mod shadow;
pub mod surface_lanes;
pub mod trace;
pub mod wave;

use crate::settings::RenderSettings;
use crate::splat::FilmTile;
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
/// thread's wave, storing the results in the tile in slot order (the loop integrator's).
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
            let mut cursor = budget::SlotCursor::at(&budget, start);
            for &radiance in results {
                let (x, y) = cursor.pixel;
                tile.add_sample(x, y, radiance);
                cursor.advance(&budget);
            }
            start = end;
        }
    });
}
