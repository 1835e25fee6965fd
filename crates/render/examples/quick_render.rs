//! Renders a scene with the default strategy and prints timing: a smoke test while developing.
use radiant_render::{RenderSettings, Strategy, render};
use std::time::Instant;

fn main() {
    let path = std::env::args()
        .nth(1)
        .expect("usage: quick_render SCENE [SPP] [THREADS]");
    let spp: u32 = std::env::args()
        .nth(2)
        .map_or(4, |s| s.parse().expect("spp"));
    let threads: usize = std::env::args()
        .nth(3)
        .map_or(0, |s| s.parse().expect("threads"));
    let scene = radiant_scene::load_scene(&path).unwrap_or_else(|e| panic!("{e}"));
    let strategy = Strategy::from_scene(&scene.render);
    let settings = RenderSettings {
        strategy,
        spp,
        threads,
        ..RenderSettings::default()
    };
    let start = Instant::now();
    let film = render(&scene, &settings).expect("render");
    let seconds = start.elapsed().as_secs_f64();
    let paths = film.total_samples() as f64;
    println!(
        "{path}: {spp} spp in {seconds:.3} s, {:.3} Mpaths/s, mean {:?}, rejected {}",
        paths / seconds / 1e6,
        film.image_mean(),
        film.total_rejected()
    );
}
