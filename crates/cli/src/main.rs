//! `radiant`: the command line. It only parses arguments and calls radiant-render.

mod compare_command;
mod identity;
mod info_command;
mod merge_command;
mod outputs;
mod passes;
mod render_command;
mod scene_args;
mod strategy_args;
mod study;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Radiant, a physically based CPU path tracer.
#[derive(Parser)]
#[command(name = "radiant", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene to EXR and/or PNG.
    Render(render_command::RenderArgs),
    /// Compare an image with a reference: RMSE, relMSE, mean absolute error, image means.
    Compare(compare_command::CompareArgs),
    /// Merge renders of one scene made with different seeds, weighted by sample counts.
    Merge(merge_command::MergeArgs),
    /// Scene statistics: triangles, shapes, lights, materials, BVH build time and memory.
    Info(info_command::InfoArgs),
    /// Compare sampling strategies at equal time and along a spp ladder against a reference.
    Study(study::StudyArgs),
}

/// Exit code of an interrupted render (128 + SIGINT, the shell's convention).
const EXIT_INTERRUPTED: u8 = 130;

fn main() -> ExitCode {
    restore_default_sigpipe();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        // --help and --version print in full; a bad argument is one line (clap's first), exit 2.
        Err(e) if !e.use_stderr() => e.exit(),
        Err(e) => {
            let rendered = e.render().to_string();
            let first = rendered.lines().next().unwrap_or("invalid arguments");
            eprintln!("radiant: {}", first.trim_start_matches("error: "));
            return ExitCode::from(2);
        }
    };
    let result = match cli.command {
        Command::Render(args) => render_command::run(&args).map(|finished| match finished {
            render_command::Finished::Complete => ExitCode::SUCCESS,
            render_command::Finished::Interrupted => ExitCode::from(EXIT_INTERRUPTED),
        }),
        Command::Compare(args) => compare_command::run(&args).map(|()| ExitCode::SUCCESS),
        Command::Merge(args) => merge_command::run(&args).map(|()| ExitCode::SUCCESS),
        Command::Info(args) => info_command::run(&args).map(|()| ExitCode::SUCCESS),
        Command::Study(args) => study::run(&args).map(|()| ExitCode::SUCCESS),
    };
    match result {
        Ok(code) => code,
        Err(message) => {
            eprintln!("radiant: {message}");
            ExitCode::FAILURE
        }
    }
}

/// Output piped into a reader that quits (`radiant compare … | head -1`) ends the process
/// quietly, as it does `cat`, instead of making `println!` panic on the broken pipe.
fn restore_default_sigpipe() {
    #[cfg(unix)]
    // SAFETY: signal(2) with SIG_DFL installs no handler code; it only restores the default
    // disposition (terminate) that Rust's runtime replaced with SIG_IGN at start-up. It runs
    // first thing in main, before any other thread exists.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

/// Parses a duration in seconds: a finite number > 0.
fn positive_seconds(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(s) if s.is_finite() && s > 0.0 => Ok(s),
        _ => Err(format!("{text:?} is not a positive number of seconds")),
    }
}

/// Parses `WIDTHxHEIGHT`, e.g. `64x48`.
fn parse_resolution(text: &str) -> Result<[u32; 2], String> {
    let bad = || format!("{text:?} is not WIDTHxHEIGHT, e.g. 64x48");
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(bad)?;
    let w: u32 = w.trim().parse().map_err(|_| bad())?;
    let h: u32 = h.trim().parse().map_err(|_| bad())?;
    Ok([w, h])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seconds_and_resolutions_parse_or_say_why_not() {
        assert_eq!(positive_seconds("2.5"), Ok(2.5));
        for bad in ["0", "-1", "inf", "NaN", "soon"] {
            assert!(positive_seconds(bad).is_err(), "{bad}");
        }
        assert_eq!(parse_resolution("64x48"), Ok([64, 48]));
        for bad in ["64", "64x", "x48", "64x-1", "axb"] {
            assert!(parse_resolution(bad).is_err(), "{bad}");
        }
    }
}
