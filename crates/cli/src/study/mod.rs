//! `radiant study SCENE`: the speed/accuracy trade of sampling strategies. Each strategy renders
//! once for `--time` seconds; on the way its error is measured at 1, 4, 16, … spp (the
//! convergence ladder), and at the end at equal time. Errors are against a reference image;
//! efficiency = 1 / (relMSE · seconds) (Veach 1997, §2.2: efficiency as inverse variance times
//! cost).

mod plot;
mod report;
mod strategies;

use crate::identity::render_metadata;
use crate::outputs::write_outputs;
use crate::passes::{self, Budget};
use crate::strategy_args::StrategyArgs;
use clap::Args;
use radiant_render::RenderSettings;
use radiant_render::compare::compare_images;
use radiant_render::control::RenderControl;
use radiant_render::output::RgbImage;
use radiant_render::output::exr::read_exr;
use radiant_render::progressive::ProgressiveRender;
use radiant_scene::Scene;
use std::io::IsTerminal;
use std::path::PathBuf;

/// How much longer than one strategy's budget a reference made by the study renders.
pub const REFERENCE_FACTOR: f64 = 16.0;

/// Arguments of `radiant study`.
#[derive(Args)]
pub struct StudyArgs {
    #[command(flatten)]
    scene: crate::scene_args::SceneArgs,
    /// The reference image (EXR); without it the study renders one with the default strategy
    /// for 16× the time budget.
    #[arg(long)]
    reference: Option<PathBuf>,
    /// Seconds of rendering per strategy (the equal-time budget).
    #[arg(long, default_value_t = 10.0, value_parser = crate::positive_seconds)]
    time: f64,
    /// Strategies to compare: a comma-separated list of mis-balance, mis-power, bsdf-only,
    /// light-only, cosine-mis, uniform-mis, mis-area, mis-solid-angle, light-area,
    /// light-solid-angle (the four with a measure set it; the others keep the base's),
    /// guided-mis (MIS with SD-tree guiding, its training inside its time), or `all`.
    #[arg(long, default_value = "mis-balance,mis-power,bsdf-only,light-only")]
    strategies: String,
    /// Output directory (created if missing).
    #[arg(long, default_value = "study")]
    out: PathBuf,
    /// Base strategy and integrator; each named strategy sets direction, direct lighting and
    /// guiding.
    #[command(flatten)]
    base: StrategyArgs,
    /// Override the camera's resolution, as WIDTHxHEIGHT.
    #[arg(long, value_parser = crate::parse_resolution)]
    resolution: Option<[u32; 2]>,
    /// Worker threads (default: all cores).
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// Seed of the strategies' renders (the study's own reference uses seed + 1).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// No progress bars.
    #[arg(long)]
    quiet: bool,
}

/// One measurement: a strategy's render after `spp` samples and `seconds` of rendering.
#[derive(Clone, Debug)]
pub struct Measurement {
    /// The strategy's name.
    pub strategy: String,
    /// `ladder` or `equal-time`.
    pub kind: &'static str,
    /// Samples per pixel.
    pub spp: u32,
    /// Wall time of rendering so far (measurements excluded).
    pub seconds: f64,
    /// Root mean squared error against the reference.
    pub rmse: f64,
    /// mean((a − b)² / (b² + 10⁻²)) against the reference.
    pub rel_mse: f64,
    /// 1 / (relMSE · seconds).
    pub efficiency: f64,
    /// The image file (in the output directory) for equal-time rows.
    pub image: Option<String>,
}

/// Where the reference came from, for the report.
pub enum ReferenceSource {
    /// Given with `--reference`.
    File(PathBuf),
    /// Rendered by the study: strategy text, spp, seconds.
    Rendered(String, u32, f64),
}

/// Run `radiant study`; the error is one line for stderr.
pub fn run(args: &StudyArgs) -> Result<(), String> {
    let named = strategies::parse_strategy_list(&args.strategies)?;
    let scene = args.scene.load_at(args.resolution)?;
    std::fs::create_dir_all(&args.out)
        .map_err(|e| format!("cannot create {}: {e}", args.out.display()))?;
    let digest = args.scene.digest()?;
    let base = args.base.strategy(&scene.render)?;
    let settings = RenderSettings {
        strategy: base,
        integrator: args.base.integrator(),
        spp: 0,
        first_sample: 0,
        seed: args.seed,
        threads: args.threads,
    };
    let show = !args.quiet && std::io::stderr().is_terminal();
    let (reference, source) = match &args.reference {
        Some(path) => {
            let (image, _) = read_exr(path).map_err(|e| e.to_string())?;
            let [w, h] = scene.camera.resolution;
            if (image.width, image.height) != (w, h) {
                return Err(format!(
                    "the reference {} is {}×{}, the scene renders {w}×{h}",
                    path.display(),
                    image.width,
                    image.height
                ));
            }
            (image, ReferenceSource::File(path.clone()))
        }
        None => {
            let seconds = args.time * REFERENCE_FACTOR;
            eprintln!(
                "radiant study: no --reference; rendering one with the default strategy for {seconds:.1} s"
            );
            let reference_settings = RenderSettings {
                seed: args.seed.wrapping_add(1),
                ..settings
            };
            let mut render =
                ProgressiveRender::new(&scene, &reference_settings).map_err(|e| e.to_string())?;
            let control = RenderControl::new();
            passes::run(
                &mut render,
                &control,
                Budget::Seconds(seconds),
                show,
                None,
                None,
            )?;
            let film = render.film();
            let metadata = render_metadata(
                &args.scene.path,
                &digest,
                &base,
                settings.integrator,
                reference_settings.seed,
                u64::from(render.spp_done()),
            );
            write_outputs(
                &film,
                &metadata,
                Some(&args.out.join("reference.exr")),
                None,
            )?;
            let text = crate::strategy_args::strategy_text(&base);
            (
                film.mean_image(),
                ReferenceSource::Rendered(text, render.spp_done(), seconds),
            )
        }
    };

    let mut rows: Vec<Measurement> = Vec::new();
    let mut equal_time: Vec<(String, RgbImage)> = Vec::new();
    for strategy in &named {
        let applied = strategy.apply(base);
        let strategy_settings = RenderSettings {
            strategy: applied,
            integrator: args.base.integrator_for(&applied),
            ..settings
        };
        let (ladder, last, image) = measure_strategy(
            &scene,
            &strategy_settings,
            strategy.name,
            &reference,
            args.time,
            show,
            args.base.guiding_config(),
        )?;
        let file = format!("equal-time-{}.exr", strategy.name);
        let metadata = render_metadata(
            &args.scene.path,
            &digest,
            &strategy_settings.strategy,
            strategy_settings.integrator,
            settings.seed,
            u64::from(last.spp),
        );
        write_outputs(&image, &metadata, Some(&args.out.join(&file)), None)?;
        rows.extend(ladder);
        rows.push(Measurement {
            image: Some(file),
            ..last
        });
        equal_time.push((strategy.name.to_owned(), image.mean_image()));
    }

    report::write_csv(&args.out.join("study.csv"), &rows)?;
    report::write_markdown(
        &args.out.join("study.md"),
        &args.scene.path,
        scene.camera.resolution,
        args.time,
        &source,
        &rows,
    )?;
    let series = report::convergence_series(&rows);
    plot::convergence_plot(&args.out.join("convergence.png"), &series)?;
    let mut grid: Vec<(String, &RgbImage)> = vec![("reference".to_owned(), &reference)];
    for (name, image) in &equal_time {
        let row = rows
            .iter()
            .find(|r| r.kind == "equal-time" && &r.strategy == name)
            .expect("every strategy has an equal-time row");
        grid.push((
            format!("{name}: {} spp, relMSE {:.3e}", row.spp, row.rel_mse),
            image,
        ));
    }
    plot::image_grid(&args.out.join("equal-time.png"), &grid)?;
    print!("{}", report::ranking_table(&rows));
    println!("wrote {}", args.out.join("study.md").display());
    Ok(())
}

/// Seconds per spp so far, if any spp was taken.
fn speed(seconds: f64, render: &ProgressiveRender) -> Option<f64> {
    (render.spp_done() > 0).then(|| seconds / f64::from(render.spp_done()))
}

/// Renders one strategy for `time` seconds: the ladder measurements at 1, 4, 16, … spp while
/// they fit in the budget, the equal-time measurement at the end, and the final film. A guided
/// strategy first trains its tree for up to half the time ([`passes::train_guide`]); those
/// seconds count in every measurement's time.
fn measure_strategy(
    scene: &Scene,
    settings: &RenderSettings,
    name: &str,
    reference: &RgbImage,
    time: f64,
    show: bool,
    guiding: radiant_render::guiding::GuidingConfig,
) -> Result<(Vec<Measurement>, Measurement, radiant_render::film::Film), String> {
    let mut render = ProgressiveRender::new(scene, settings).map_err(|e| e.to_string())?;
    let control = RenderControl::new();
    let mut seconds = 0.0;
    if radiant_render::render::guiding_active(settings) {
        seconds = passes::train_guide(&mut render, &control, Budget::Seconds(time), guiding)?;
        if let Some(guide) = render.guide() {
            eprintln!(
                "{name}: {}",
                guide.summary(passes::thread_count(settings.threads))
            );
        }
    }
    let mut ladder = Vec::new();
    let mut target = 1u32;
    let measure = |render: &ProgressiveRender, seconds: f64, kind| -> Result<Measurement, String> {
        let c =
            compare_images(&render.film().mean_image(), reference).map_err(|e| e.to_string())?;
        Ok(Measurement {
            strategy: name.to_owned(),
            kind,
            spp: render.spp_done(),
            seconds,
            rmse: c.rmse,
            rel_mse: c.rel_mse,
            efficiency: 1.0 / (c.rel_mse * seconds),
            image: None,
        })
    };
    loop {
        if render.spp_done() > 0 {
            let per_spp = seconds / f64::from(render.spp_done());
            if seconds + f64::from(target - render.spp_done()) * per_spp > time {
                break;
            }
        }
        let hint = speed(seconds, &render);
        let outcome = passes::run(
            &mut render,
            &control,
            Budget::Spp(target),
            false,
            None,
            hint,
        )?;
        seconds += outcome.seconds;
        ladder.push(measure(&render, seconds, "ladder")?);
        match target.checked_mul(4) {
            Some(next) => target = next,
            None => break,
        }
    }
    if seconds < time {
        let budget = Budget::Seconds(time - seconds);
        let hint = speed(seconds, &render);
        let outcome = passes::run(&mut render, &control, budget, show, None, hint)?;
        seconds += outcome.seconds;
    }
    let last = measure(&render, seconds, "equal-time")?;
    Ok((ladder, last, render.film()))
}
