//! `radiant render`: flags to a [`RenderSettings`], then the render and its outputs.

use clap::{Args, ValueEnum};
use radiant_render::output::RgbImage;
use radiant_render::output::exr::{FilmChannels, RenderMetadata, write_film_exr};
use radiant_render::output::png::write_srgb_png;
use radiant_render::strategy::{DirectLighting, DirectionSampling, LightSelection, RouletteChoice};
use radiant_render::{IntegratorKind, RenderSettings, Strategy, render};
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `radiant render`.
#[derive(Args)]
pub struct RenderArgs {
    /// The scene file (TOML).
    scene: PathBuf,
    /// Samples per pixel (default: the scene's `[render] spp`, else 16).
    #[arg(long)]
    spp: Option<u32>,
    /// The integrator.
    #[arg(long, value_enum, default_value_t = Integrator::Loop)]
    integrator: Integrator,
    /// Direction sampling.
    #[arg(long, value_enum)]
    direction: Option<Direction>,
    /// Direct lighting.
    #[arg(long, value_enum)]
    direct: Option<Direct>,
    /// Light selection for next-event estimation.
    #[arg(long, value_enum)]
    light_select: Option<Select>,
    /// Russian roulette.
    #[arg(long, value_enum)]
    rr: Option<Roulette>,
    /// Maximum path segments (1 = emitters only, 2 = plus direct light).
    #[arg(long)]
    max_depth: Option<u32>,
    /// Worker threads (default: all cores).
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// Seed of the random streams.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Linear EXR output (with variance channels and the render's metadata).
    #[arg(long)]
    out: Option<PathBuf>,
    /// sRGB PNG output.
    #[arg(long)]
    png: Option<PathBuf>,
}

#[derive(Clone, Copy, ValueEnum)]
enum Integrator {
    Loop,
    RecursiveV0,
}

#[derive(Clone, Copy, ValueEnum)]
enum Direction {
    Uniform,
    Cosine,
    Bsdf,
}

#[derive(Clone, Copy, ValueEnum)]
enum Direct {
    None,
    Light,
    MisBalance,
    MisPower,
}

#[derive(Clone, Copy, ValueEnum)]
enum Select {
    Uniform,
    Power,
    All,
}

#[derive(Clone, Copy, ValueEnum)]
enum Roulette {
    Off,
    Reflectance,
    SampledDirection,
    Throughput,
}

/// The strategy: the scene's `[render]` defaults, overridden by the flags given.
fn strategy(args: &RenderArgs, scene_defaults: &radiant_scene::RenderDefaults) -> Strategy {
    let mut s = Strategy::from_scene(scene_defaults);
    if let Some(d) = args.direction {
        s.direction = match d {
            Direction::Uniform => DirectionSampling::Uniform,
            Direction::Cosine => DirectionSampling::Cosine,
            Direction::Bsdf => DirectionSampling::Bsdf,
        };
    }
    if let Some(d) = args.direct {
        s.direct = match d {
            Direct::None => DirectLighting::None,
            Direct::Light => DirectLighting::Light,
            Direct::MisBalance => DirectLighting::MisBalance,
            Direct::MisPower => DirectLighting::MisPower,
        };
    }
    if let Some(l) = args.light_select {
        s.light_select = match l {
            Select::Uniform => LightSelection::Uniform,
            Select::Power => LightSelection::Power,
            Select::All => LightSelection::All,
        };
    }
    if let Some(r) = args.rr {
        s.rr = match r {
            Roulette::Off => RouletteChoice::Off,
            Roulette::Reflectance => RouletteChoice::Reflectance,
            Roulette::SampledDirection => RouletteChoice::SampledDirection,
            Roulette::Throughput => RouletteChoice::Throughput,
        };
    }
    if let Some(d) = args.max_depth {
        s.max_depth = d;
    }
    s
}

/// Run `radiant render`; the error is one line for stderr.
pub fn run(args: &RenderArgs) -> Result<(), String> {
    if args.out.is_none() && args.png.is_none() {
        return Err("give --out FILE.exr and/or --png FILE.png".into());
    }
    let scene = radiant_scene::load_scene(&args.scene).map_err(|e| e.to_string())?;
    let integrator = match args.integrator {
        Integrator::Loop => IntegratorKind::Loop,
        Integrator::RecursiveV0 => IntegratorKind::RecursiveV0,
    };
    let settings = RenderSettings {
        strategy: strategy(args, &scene.render),
        integrator,
        spp: args.spp.or(scene.render.spp).unwrap_or(16),
        first_sample: 0,
        seed: args.seed,
        threads: args.threads,
    };
    let start = Instant::now();
    let film = render(&scene, &settings).map_err(|e| e.to_string())?;
    let seconds = start.elapsed().as_secs_f64();
    if let Some(path) = &args.out {
        let metadata = RenderMetadata {
            spp: settings.spp as u64,
            seed: settings.seed,
            scene: args.scene.display().to_string(),
            strategy: settings.strategy.label(),
            integrator: integrator.name().to_owned(),
            extra: Vec::new(),
        };
        write_film_exr(path, &film, &metadata, FilmChannels::MeanAndStatistics)
            .map_err(|e| e.to_string())?;
    }
    if let Some(path) = &args.png {
        let image: RgbImage = film.mean_image();
        write_srgb_png(path, &image, 0.0).map_err(|e| e.to_string())?;
    }
    let paths = film.total_samples() as f64;
    println!(
        "{} spp, {seconds:.2} s, {:.3} Mpaths/s, {} rejected samples",
        settings.spp,
        paths / seconds.max(1e-9) / 1e6,
        film.total_rejected()
    );
    Ok(())
}
