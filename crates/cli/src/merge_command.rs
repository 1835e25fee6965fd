//! `radiant merge PARTS... --out FILE.exr`: renders of one scene with different seeds, summed
//! by sample count (see [`radiant_render::merge`]).

use crate::outputs::{check_output_dir, write_outputs};
use clap::Args;
use radiant_render::merge::merge_renders;
use radiant_render::output::exr::read_film_exr;
use std::path::PathBuf;

/// Arguments of `radiant merge`.
#[derive(Args)]
pub struct MergeArgs {
    /// The parts: Radiant EXRs of the same scene and strategy with distinct seeds.
    #[arg(required = true, num_args = 1..)]
    parts: Vec<PathBuf>,
    /// The merged EXR.
    #[arg(long)]
    out: PathBuf,
    /// Also an sRGB PNG of the merge.
    #[arg(long)]
    png: Option<PathBuf>,
}

/// Run `radiant merge`; the error is one line for stderr.
pub fn run(args: &MergeArgs) -> Result<(), String> {
    check_output_dir(&args.out)?;
    if let Some(png) = &args.png {
        check_output_dir(png)?;
    }
    let parts = args
        .parts
        .iter()
        .map(|p| read_film_exr(p).map_err(|e| e.to_string()))
        .collect::<Result<Vec<_>, _>>()?;
    let (film, metadata) = merge_renders(&parts).map_err(|e| {
        let names: Vec<String> = args.parts.iter().map(|p| p.display().to_string()).collect();
        format!("cannot merge {}: {e}", names.join(" "))
    })?;
    write_outputs(&film, &metadata, Some(&args.out), args.png.as_deref())?;
    println!(
        "merged {} parts: {} spp, seeds:spp {}",
        parts.len(),
        metadata.spp,
        metadata
            .extra_value(radiant_render::output::exr::MERGED_PARTS_KEY)
            .unwrap_or("")
    );
    Ok(())
}
