//! The grey image mean of a render and its standard error, as the furnace-style tests read it.

use radiant_render::film::Film;
use radiant_render::render::{RenderSettings, render};
use radiant_scene::Scene;

/// Renders and returns (mean over pixels and channels, its standard error); asserts that no
/// sample was rejected as non-finite.
pub fn mean_and_error(scene: &Scene, settings: &RenderSettings) -> (f64, f64) {
    let film = render(scene, settings).unwrap();
    assert_eq!(film.total_rejected(), 0, "{settings:?}");
    film_mean_and_error(&film)
}

/// (mean over pixels and channels, its standard error) of a rendered film.
pub fn film_mean_and_error(film: &Film) -> (f64, f64) {
    let mean = film.image_mean();
    let se = film
        .image_mean_standard_error()
        .expect("several samples per pixel");
    ((mean.x + mean.y + mean.z) / 3.0, (se.x + se.y + se.z) / 3.0)
}
