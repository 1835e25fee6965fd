//! Writing a render's outputs: the EXR (exact statistics and metadata) and the sRGB PNG.

use radiant_render::film::Film;
use radiant_render::output::exr::{FilmChannels, RenderMetadata, write_film_exr};
use radiant_render::output::png::write_srgb_png;
use std::path::Path;

/// Refuses an output path whose directory does not exist, before any work is done.
pub fn check_output_dir(path: &Path) -> Result<(), String> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if dir.is_dir() {
        Ok(())
    } else {
        Err(format!(
            "cannot write {}: the directory {} does not exist",
            path.display(),
            dir.display()
        ))
    }
}

/// Writes `film` to the EXR `out` (with [`FilmChannels::Exact`]) and the PNG `png`, each
/// atomically, whichever are given.
pub fn write_outputs(
    film: &Film,
    metadata: &RenderMetadata,
    out: Option<&Path>,
    png: Option<&Path>,
) -> Result<(), String> {
    if let Some(path) = out {
        write_film_exr(path, film, metadata, FilmChannels::Exact).map_err(|e| e.to_string())?;
    }
    if let Some(path) = png {
        write_srgb_png(path, &film.mean_image(), 0.0).map_err(|e| e.to_string())?;
    }
    Ok(())
}
