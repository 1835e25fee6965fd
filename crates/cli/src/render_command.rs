//! `radiant render`: flags to a [`RenderSettings`], then the render in passes and its outputs.

use crate::identity::{check_resumable, render_metadata};
use crate::outputs::{check_output_dir, write_outputs};
use crate::passes::{self, Budget, Checkpoint};
use crate::strategy_args::StrategyArgs;
use clap::Args;
use radiant_render::RenderSettings;
use radiant_render::control::RenderControl;
use radiant_render::output::exr::{RenderMetadata, read_film_exr};
use radiant_render::progressive::ProgressiveRender;
use radiant_render::render::guiding_active;
use radiant_render::strategy::Guiding;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// Arguments of `radiant render`.
#[derive(Args)]
pub struct RenderArgs {
    #[command(flatten)]
    scene: crate::scene_args::SceneArgs,
    /// Samples per pixel in total (default: the scene's `[render] spp`, else 16).
    #[arg(long, conflicts_with = "time", value_parser = clap::value_parser!(u32).range(1..))]
    spp: Option<u32>,
    /// Render for this many seconds instead of to a spp count.
    #[arg(long, value_parser = crate::positive_seconds)]
    time: Option<f64>,
    #[command(flatten)]
    strategy: StrategyArgs,
    /// Worker threads (default: all cores).
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// Seed of the random streams (default 0; a resume continues the file's seed).
    #[arg(long)]
    seed: Option<u64>,
    /// Override the camera's resolution, as WIDTHxHEIGHT (e.g. 64x48; a resume takes the file's).
    #[arg(long, value_parser = crate::parse_resolution)]
    resolution: Option<[u32; 2]>,
    /// Linear EXR output (with statistics and exact moments for resume and merge, and the
    /// render's metadata). With --resume, defaults to the resumed file.
    #[arg(long)]
    out: Option<PathBuf>,
    /// sRGB PNG output.
    #[arg(long)]
    png: Option<PathBuf>,
    /// No progress bar (it is also off when stderr is not a terminal).
    #[arg(long)]
    quiet: bool,
    /// Rewrite the outputs (atomically) every SECONDS while rendering.
    #[arg(long, value_parser = crate::positive_seconds)]
    checkpoint: Option<f64>,
    /// Continue the render in this Radiant EXR (same scene) up to --spp in total, or for --time
    /// more seconds, at the size, integrator, strategy and seed the file records.
    #[arg(long)]
    resume: Option<PathBuf>,
}

/// How a render command ended.
pub enum Finished {
    /// The budget was met.
    Complete,
    /// Interrupted (SIGINT or SIGTERM); the outputs hold the whole passes done.
    Interrupted,
}

/// Run `radiant render`; the error is one line for stderr.
pub fn run(args: &RenderArgs) -> Result<Finished, String> {
    let out = args.out.clone().or_else(|| args.resume.clone());
    if out.is_none() && args.png.is_none() {
        return Err("give --out FILE.exr and/or --png FILE.png".into());
    }
    for path in out.iter().chain(&args.png) {
        check_output_dir(path)?;
    }
    let mut scene = args.scene.load_at(args.resolution)?;
    let digest = args.scene.digest()?;
    // A resume takes what the file records (size, integrator, strategy, seed) where no flag
    // gives it; flags that disagree with the file are refused by `check_resumable`.
    let stored = match &args.resume {
        Some(file) => Some(read_film_exr(file).map_err(|e| e.to_string())?),
        None => None,
    };
    let flags = match (&args.resume, &stored) {
        (Some(file), Some((film, meta))) => {
            let size = [film.width(), film.height()];
            if args.resolution.is_none() && scene.camera.resolution != size {
                scene.camera = scene
                    .camera
                    .with_resolution(size)
                    .map_err(|e| format!("{}: {e}", file.display()))?;
            }
            args.strategy.resumed(file, meta)?
        }
        _ => args.strategy.clone(),
    };
    let strategy = flags.strategy(&scene.render)?;
    if strategy.guiding != Guiding::Off && args.resume.is_some() {
        return Err(
            "--resume with --guiding sd-tree: a guided render cannot be resumed (its SD-tree is \
             not stored)"
                .into(),
        );
    }
    let integrator = flags.integrator_for(&strategy);
    let mut metadata = render_metadata(
        &args.scene.path,
        &digest,
        &strategy,
        integrator,
        args.seed.unwrap_or(0),
        0,
    );
    let resumed = match (&args.resume, stored) {
        (Some(file), Some((film, stored))) => Some(check_resumed(
            file,
            film,
            &stored,
            args.seed,
            &mut metadata,
        )?),
        _ => None,
    };
    let settings = RenderSettings {
        strategy,
        // A resume without --integrator continues the file's (`StrategyArgs::resumed`).
        integrator,
        spp: 0,
        first_sample: 0,
        seed: metadata.seed,
        threads: args.threads,
    };
    let mut render = ProgressiveRender::new(&scene, &settings).map_err(|e| e.to_string())?;
    if let (Some((film, spp)), Some(file)) = (&resumed, &args.resume) {
        render
            .resume_from(film, *spp)
            .map_err(|e| format!("{}: cannot resume at this resolution: {e}", file.display()))?;
    }
    let mut budget = match args.time {
        Some(seconds) => Budget::Seconds(seconds),
        None => Budget::Spp(args.spp.or(scene.render.spp).unwrap_or(16)),
    };

    let control = RenderControl::new();
    catch_interrupts(&control)?;
    if guiding_active(&settings) {
        let seconds = passes::train_guide(&mut render, &control, budget, flags.guiding_config())?;
        if let Some(guide) = render.guide() {
            println!("{}", guide.summary(passes::thread_count(args.threads)));
            println!("guiding training took {seconds:.2} s");
        }
        if let Budget::Seconds(total) = budget {
            budget = Budget::Seconds((total - seconds).max(1e-3));
        }
    }
    let show_progress = !args.quiet && std::io::stderr().is_terminal();
    let write = |render: &ProgressiveRender| {
        let meta = RenderMetadata {
            spp: u64::from(render.spp_done()),
            ..metadata.clone()
        };
        write_outputs(&render.film(), &meta, out.as_deref(), args.png.as_deref())
    };
    let mut write_checkpoint = write;
    let checkpoint = args.checkpoint.map(|s| Checkpoint {
        interval: Duration::from_secs_f64(s),
        write: &mut write_checkpoint,
    });
    let start_spp = render.spp_done();
    let outcome = passes::run(
        &mut render,
        &control,
        budget,
        show_progress,
        checkpoint,
        None,
    )?;
    write(&render)?;
    let seconds = outcome.seconds.max(1e-9);
    let resumed_note = if args.resume.is_some() {
        format!(" (resumed from {start_spp})")
    } else {
        String::new()
    };
    println!(
        "{} spp{resumed_note}, {:.2} s, {:.3} Mpaths/s, {:.3} Mrays/s, {} rejected samples{}",
        render.spp_done(),
        outcome.seconds,
        control.samples_done() as f64 / seconds / 1e6,
        control.rays_traced() as f64 / seconds / 1e6,
        render.film().total_rejected(),
        if outcome.cancelled {
            ", interrupted"
        } else {
            ""
        }
    );
    Ok(if outcome.cancelled {
        Finished::Interrupted
    } else {
        Finished::Complete
    })
}

/// Checks the film to resume (`stored` its metadata) against this run's `metadata`, and sets
/// the seed.
fn check_resumed(
    file: &Path,
    film: radiant_render::film::Film,
    stored: &RenderMetadata,
    seed: Option<u64>,
    metadata: &mut RenderMetadata,
) -> Result<(radiant_render::film::Film, u32), String> {
    check_resumable(file, stored, metadata)?;
    if let Some(seed) = seed
        && seed != stored.seed
    {
        return Err(format!(
            "{} was rendered with seed {}, not {seed}; a resume continues the file's seed",
            file.display(),
            stored.seed
        ));
    }
    let spp = u32::try_from(stored.spp)
        .map_err(|_| format!("{}: spp {} is out of range", file.display(), stored.spp))?;
    metadata.seed = stored.seed;
    Ok((film, spp))
}

/// SIGINT and SIGTERM set the control's cancel flag (the render stops after the tiles in
/// flight); a second one exits at once with 130.
fn catch_interrupts(control: &RenderControl) -> Result<(), String> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let flag = control.cancel_flag();
    for signal in [SIGINT, SIGTERM] {
        signal_hook::flag::register_conditional_shutdown(signal, 130, flag.clone())
            .and_then(|_| signal_hook::flag::register(signal, flag.clone()))
            .map_err(|e| format!("cannot catch signal {signal}: {e}"))?;
    }
    Ok(())
}
