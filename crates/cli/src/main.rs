//! `radiant`: the command line. It only parses arguments and calls radiant-render.

mod compare_command;
mod render_command;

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
}

fn main() -> ExitCode {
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
        Command::Render(args) => render_command::run(&args),
        Command::Compare(args) => compare_command::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("radiant: {message}");
            ExitCode::FAILURE
        }
    }
}
