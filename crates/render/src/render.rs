//! The render driver: fixed tiles rendered in parallel, each pixel sample with its own random
//! stream, merged in tile order, so the image is identical for any thread count.

use crate::film::{Film, FilmTile, TileBounds, tile_grid};
use crate::integrators::{IntegratorKind, path_loop, recursive_v0, wavefront};
use crate::pixel_filter::sample_film_position;
use crate::shading::triangle_facts::TriangleTable;
use crate::strategy::Strategy;
use radiant_geometry::Ray;
use radiant_sampling::sampler::{IndependentSampler, Sampler};
use radiant_scene::Scene;
use rayon::prelude::*;

/// Side of the square tiles the image is split into (pixels).
pub const TILE_SIZE: u32 = 16;

/// Everything that, with the scene, determines an image.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RenderSettings {
    /// The estimator's sampling choices.
    pub strategy: Strategy,
    /// Which integrator.
    pub integrator: IntegratorKind,
    /// Samples per pixel to take.
    pub spp: u32,
    /// Index of the first sample (samples `first_sample .. first_sample + spp` are taken), so a
    /// render can be continued with fresh streams.
    pub first_sample: u32,
    /// Seed of every random stream.
    pub seed: u64,
    /// Worker threads; 0 means all cores.
    pub threads: usize,
}

impl Default for RenderSettings {
    fn default() -> Self {
        Self {
            strategy: Strategy::default(),
            integrator: IntegratorKind::Loop,
            spp: 16,
            first_sample: 0,
            seed: 0,
            threads: 0,
        }
    }
}

/// Why a render could not run.
#[derive(Debug)]
pub enum RenderError {
    /// The thread pool could not be created.
    ThreadPool(rayon::ThreadPoolBuildError),
}

impl std::fmt::Display for RenderError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::ThreadPool(e) => write!(f, "cannot start the render threads: {e}"),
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

/// Render `scene` with `settings` into a film of the camera's resolution.
pub fn render(scene: &Scene, settings: &RenderSettings) -> Result<Film, RenderError> {
    let [width, height] = scene.camera.resolution;
    let pool = thread_pool(settings.threads)?;
    let film = Film::new(width, height);
    let tiles = tile_grid(width, height, TILE_SIZE);
    let rendered: Vec<FilmTile> = pool.install(|| {
        tiles
            .par_iter()
            .map(|&bounds| render_tile(scene, settings, &film, bounds))
            .collect()
    });
    let mut film = film;
    for tile in &rendered {
        film.merge_tile(tile)
            .expect("tiles come from this film's grid");
    }
    Ok(film)
}

/// Render the samples of every pixel of one tile.
pub fn render_tile(
    scene: &Scene,
    settings: &RenderSettings,
    film: &Film,
    bounds: TileBounds,
) -> FilmTile {
    let mut tile = film
        .new_tile(bounds)
        .expect("bounds come from the film's grid");
    add_tile_samples(scene, settings, &mut tile);
    tile
}

/// Add samples `first_sample .. first_sample + spp` of every pixel of `tile` to its statistics.
/// Each pixel's samples are added in sample order onto what the tile holds, so a tile rendered in
/// passes (0..a, then a..b) holds the same bits as one rendered 0..b at once.
///
/// Kept out of line (one call per tile) so that profilers can scope the rendering of tiles to
/// it (`callgrind --toggle-collect`, `docs/benchmarks.md`).
#[inline(never)]
pub fn add_tile_samples(scene: &Scene, settings: &RenderSettings, tile: &mut FilmTile) {
    if settings.integrator == IntegratorKind::Wavefront {
        return wavefront::add_tile_samples(scene, settings, tile);
    }
    let bounds = tile.bounds();
    let width = scene.camera.resolution[0];
    path_loop::with_triangles(scene, |triangles| {
        for y in bounds.y..bounds.y + bounds.height {
            for x in bounds.x..bounds.x + bounds.width {
                let pixel = y as u64 * width as u64 + x as u64;
                for s in settings.first_sample..settings.first_sample + settings.spp {
                    let mut sampler = IndependentSampler::new(pixel, s as u64, settings.seed);
                    let radiance = sample_pixel_in(scene, settings, x, y, &mut sampler, triangles);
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
    let film_position =
        sample_film_position(settings.strategy.pixel_filter, x, y, sampler.next_2d());
    let ray = Ray::new(scene.camera.position, scene.camera.direction(film_position));
    match settings.integrator {
        IntegratorKind::Loop | IntegratorKind::Wavefront => {
            path_loop::radiance_in(scene, &settings.strategy, ray, sampler, triangles)
        }
        IntegratorKind::RecursiveV0 => {
            recursive_v0::radiance(scene, &settings.strategy, ray, sampler)
        }
    }
}
