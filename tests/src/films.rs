//! Rendering a film for a test: one strategy, spp and seed with the default integrator, and
//! the check every statistical test relies on (no sample rejected as non-finite).

use radiant_render::film::Film;
use radiant_render::render::{RenderSettings, render};
use radiant_render::strategy::Strategy;
use radiant_scene::Scene;

/// The film of `scene` under `strategy` at `spp` samples per pixel with `seed`; panics if the
/// render fails or rejects a sample.
pub fn film_of(scene: &Scene, strategy: Strategy, spp: u32, seed: u64) -> Film {
    let settings = RenderSettings {
        strategy,
        spp,
        seed,
        ..RenderSettings::default()
    };
    let film = render(scene, &settings).unwrap();
    assert_eq!(film.total_rejected(), 0, "{}", strategy.label());
    film
}
