//! The render driver: fixed tiles rendered in parallel, each pixel sample with its own random
//! stream, then splatted into the film in a fixed order ([`crate::splat`]), so the image is
//! identical for any thread count and pass structure.

use crate::control::{RenderControl, thread_ray_count};
use crate::film::{Film, tile_grid};
use crate::guiding::path::Guided;
use crate::guiding::{GuidingConfig, GuidingError, SdTree};
use crate::integrators::{IntegratorKind, camera_ray, path_loop, recursive_v0, wavefront};
use crate::shading::triangle_table::TriangleTable;
use crate::splat::{FilmTile, Splatter};
use crate::strategy::{Guiding, SamplerKind};
use crate::training::TrainedGuide;
use radiant_sampling::sampler::Sampler;
use radiant_scene::Scene;
use rayon::prelude::*;

/// Everything that, with the scene, determines an image (defined in [`crate::settings`]).
pub use crate::settings::RenderSettings;

pub use crate::settings::TILE_SIZE;

/// Most samples one batch holds in memory (12 bytes each) before it is splatted into the film:
/// a pass of more samples than this is rendered in batches of whole spp. Batching does not
/// change the image ([`crate::splat`]).
pub const BATCH_SAMPLES: usize = 1 << 22;

/// Why a render could not run.
#[derive(Debug)]
pub enum RenderError {
    /// The thread pool could not be created.
    ThreadPool(rayon::ThreadPoolBuildError),
    /// The guiding tree could not be built or trained.
    Guiding(GuidingError),
}

impl std::fmt::Display for RenderError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::ThreadPool(e) => write!(f, "cannot start the render threads: {e}"),
            Self::Guiding(e) => write!(f, "path guiding: {e}"),
        }
    }
}

impl std::error::Error for RenderError {}

/// The pool of `threads` render workers (0: all cores).
pub(crate) fn thread_pool(threads: usize) -> Result<rayon::ThreadPool, RenderError> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(RenderError::ThreadPool)
}

/// Render `scene` with `settings` into a film of the camera's resolution. With guiding on
/// ([`guiding_active`]) an SD-tree is first trained with a budget of `settings.spp` spp
/// ([`crate::training`]); the film holds only the `spp` guided samples after it.
pub fn render(scene: &Scene, settings: &RenderSettings) -> Result<Film, RenderError> {
    Ok(render_guided(scene, settings, settings.spp, GuidingConfig::default())?.0)
}

/// [`render`] with a guiding training budget of `training_spp` spp and tree configuration
/// `config`; also returns the trained guide (`None` when guiding is off).
pub fn render_guided(
    scene: &Scene,
    settings: &RenderSettings,
    training_spp: u32,
    config: GuidingConfig,
) -> Result<(Film, Option<TrainedGuide>), RenderError> {
    let [width, height] = scene.camera.resolution;
    let pool = thread_pool(settings.threads)?;
    let mut film = Film::new(width, height);
    let guide = if guiding_active(settings) {
        let mut guide = TrainedGuide::untrained(scene, config).map_err(RenderError::Guiding)?;
        guide
            .train(scene, settings, training_spp, &pool, None)
            .map_err(RenderError::Guiding)?;
        Some(guide)
    } else {
        None
    };
    let tree = guide.as_ref().map(|g| &g.tree);
    add_samples_guided(scene, settings, &pool, &mut film, None, tree);
    Ok((film, guide))
}

/// Whether `settings` render guided: [`Guiding::SdTree`] with the loop or the wavefront
/// integrator (which then renders by the loop: guiding is the loop's alone). The recursive v0
/// estimator ignores guiding (its strategy records it off).
pub fn guiding_active(settings: &RenderSettings) -> bool {
    settings.strategy.guiding == Guiding::SdTree
        && settings.integrator != IntegratorKind::RecursiveV0
}

/// Adds samples `first_sample .. first_sample + spp` of every pixel to `film` (of the camera's
/// resolution), in batches of at most [`BATCH_SAMPLES`] samples: each batch's tiles rendered in
/// parallel on `pool`, then splatted. With a `control`, returns `false` as soon as it is
/// cancelled before a tile starts (the film then holds a part of the samples: discard it);
/// progress goes to it per tile.
pub fn add_samples(
    scene: &Scene,
    settings: &RenderSettings,
    pool: &rayon::ThreadPool,
    film: &mut Film,
    control: Option<&RenderControl>,
) -> bool {
    add_samples_guided(scene, settings, pool, film, control, None)
}

/// [`add_samples`], guided by `tree` when given ([`add_tile_samples_guided`]).
pub fn add_samples_guided(
    scene: &Scene,
    settings: &RenderSettings,
    pool: &rayon::ThreadPool,
    film: &mut Film,
    control: Option<&RenderControl>,
    tree: Option<&SdTree>,
) -> bool {
    let [width, height] = scene.camera.resolution;
    let tiles = tile_grid(width, height, TILE_SIZE);
    let pixels = (width as usize * height as usize).max(1);
    let batch = (BATCH_SAMPLES / pixels).clamp(1, u32::MAX as usize) as u32;
    let splatter = Splatter {
        filter: settings.strategy.film_filter(),
        seed: settings.seed,
        sobol: settings.strategy.sampler == SamplerKind::Sobol,
    };
    let end = settings.first_sample.saturating_add(settings.spp);
    let mut first = settings.first_sample;
    while first < end {
        let spp = batch.min(end - first);
        let batch_settings = RenderSettings {
            first_sample: first,
            spp,
            ..*settings
        };
        let done: Option<Vec<FilmTile>> = pool.install(|| {
            tiles
                .par_iter()
                .map(|&bounds| {
                    if control.is_some_and(RenderControl::is_cancelled) {
                        return None;
                    }
                    let mut tile = FilmTile::new(bounds, first, spp);
                    let before = thread_ray_count();
                    add_tile_samples_guided(scene, &batch_settings, tree, &mut tile);
                    if let Some(c) = control {
                        let rays = thread_ray_count().wrapping_sub(before);
                        c.add_tile(bounds.pixel_count() as u64 * u64::from(spp), rays);
                    }
                    Some(tile)
                })
                .collect()
        });
        let Some(done) = done else {
            return false;
        };
        pool.install(|| splatter.splat_tiles(film, &done, TILE_SIZE));
        first += spp;
    }
    true
}

/// Renders samples `first_sample .. first_sample + spp` of every pixel of `tile` into it, in slot
/// order (rows, pixels, samples).
///
/// Kept out of line (one call per tile) so that profilers can scope the rendering of tiles to
/// it (`callgrind --toggle-collect`, `docs/benchmarks.md`).
#[inline(never)]
pub fn add_tile_samples(scene: &Scene, settings: &RenderSettings, tile: &mut FilmTile) {
    add_tile_samples_guided(scene, settings, None, tile)
}

/// [`add_tile_samples`], guided by `tree` when given: then every integrator but recursive v0
/// renders by the loop ([`path_loop::radiance_guided`]), the wavefront included (it has no
/// guided form; [`guiding_active`]).
#[inline(never)]
pub fn add_tile_samples_guided(
    scene: &Scene,
    settings: &RenderSettings,
    tree: Option<&SdTree>,
    tile: &mut FilmTile,
) {
    let guided = tree.filter(|_| settings.integrator != IntegratorKind::RecursiveV0);
    if settings.integrator == IntegratorKind::Wavefront && guided.is_none() {
        return wavefront::add_tile_samples(scene, settings, tile);
    }
    let bounds = tile.bounds();
    let width = scene.camera.resolution[0];
    path_loop::with_triangles(scene, |triangles| {
        for y in bounds.y..bounds.y + bounds.height {
            for x in bounds.x..bounds.x + bounds.width {
                let pixel = y as u64 * width as u64 + x as u64;
                for s in settings.first_sample..settings.first_sample + settings.spp {
                    let mut sampler =
                        settings
                            .strategy
                            .path_sampler(pixel, s as u64, settings.seed);
                    let radiance = match guided {
                        None => sample_pixel_in(scene, settings, x, y, &mut sampler, triangles),
                        Some(tree) => {
                            let ray = camera_ray(scene, &settings.strategy, x, y, &mut sampler);
                            let mut guidance = Guided {
                                tree,
                                recorder: None,
                            };
                            path_loop::radiance_guided(
                                scene,
                                &settings.strategy,
                                ray,
                                &mut sampler,
                                triangles,
                                &mut guidance,
                            )
                        }
                    };
                    tile.add_sample(x, y, radiance);
                }
            }
        }
    });
}

/// One camera sample of pixel (x, y). The wavefront integrator renders whole tiles; one sample
/// of it is the loop's (the same estimator, bit for bit).
#[inline]
pub fn sample_pixel(
    scene: &Scene,
    settings: &RenderSettings,
    x: u32,
    y: u32,
    sampler: &mut impl Sampler,
) -> glam::Vec3 {
    sample_pixel_in(
        scene,
        settings,
        x,
        y,
        sampler,
        &mut TriangleTable::default(),
    )
}

/// [`sample_pixel`] with the loop's surfaces built through `triangles` (the same bits).
#[inline]
pub fn sample_pixel_in(
    scene: &Scene,
    settings: &RenderSettings,
    x: u32,
    y: u32,
    sampler: &mut impl Sampler,
    triangles: &mut TriangleTable,
) -> glam::Vec3 {
    let ray = camera_ray(scene, &settings.strategy, x, y, sampler);
    match settings.integrator {
        IntegratorKind::Loop | IntegratorKind::Wavefront => {
            path_loop::radiance_in(scene, &settings.strategy, ray, sampler, triangles)
        }
        IntegratorKind::RecursiveV0 => {
            recursive_v0::radiance(scene, &settings.strategy, ray, sampler)
        }
    }
}
