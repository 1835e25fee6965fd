//! The scene argument every command shares: the file, Mitsuba parameters (`-D name=value`) and
//! `--lenient`.

use crate::identity::scene_digest;
use clap::Args;
use radiant_scene::Scene;
use radiant_scene::load::{LoadOptions, load_scene_with};
use std::path::PathBuf;

/// The scene file and how to load it.
#[derive(Args)]
pub struct SceneArgs {
    /// The scene file: TOML, or Mitsuba 3 XML (`.xml`).
    #[arg(value_name = "SCENE")]
    pub path: PathBuf,
    /// A Mitsuba scene parameter, replacing its `<default>` (repeatable), e.g. -D spp=16.
    #[arg(short = 'D', value_name = "NAME=VALUE", value_parser = parse_define)]
    pub defines: Vec<(String, String)>,
    /// Mitsuba scenes: render an unsupported BSDF as grey diffuse (reported), not an error.
    #[arg(long)]
    pub lenient: bool,
}

impl SceneArgs {
    /// Load the scene, printing each loader warning on stderr.
    pub fn load(&self) -> Result<Scene, String> {
        let options = LoadOptions {
            defines: self.defines.clone(),
            lenient: self.lenient,
        };
        let loaded = load_scene_with(&self.path, &options).map_err(|e| e.to_string())?;
        for warning in &loaded.warnings {
            eprintln!("radiant: warning: {warning}");
        }
        Ok(loaded.scene)
    }

    /// [`SceneArgs::load`], with the camera's resolution replaced by `resolution` if given
    /// (`--resolution`).
    pub fn load_at(&self, resolution: Option<[u32; 2]>) -> Result<Scene, String> {
        let mut scene = self.load()?;
        if let Some(resolution) = resolution {
            scene.camera = scene
                .camera
                .with_resolution(resolution)
                .map_err(|e| format!("--resolution: {e}"))?;
        }
        Ok(scene)
    }

    /// The scene's identity for resume and merge: the file's digest, and the parameters given.
    pub fn digest(&self) -> Result<String, String> {
        let mut digest = scene_digest(&self.path)?;
        for (name, value) in &self.defines {
            digest.push_str(&format!(" {name}={value}"));
        }
        Ok(digest)
    }
}

/// `NAME=VALUE` for `-D`.
fn parse_define(text: &str) -> Result<(String, String), String> {
    match text.split_once('=') {
        Some((name, value)) if !name.is_empty() => Ok((name.to_owned(), value.to_owned())),
        _ => Err(format!("`{text}` is not NAME=VALUE")),
    }
}

#[cfg(test)]
mod tests {
    use super::parse_define;

    #[test]
    fn defines_need_a_name_and_an_equals_sign() {
        assert_eq!(parse_define("spp=16"), Ok(("spp".into(), "16".into())));
        assert_eq!(parse_define("a=b=c"), Ok(("a".into(), "b=c".into())));
        assert!(parse_define("spp").is_err());
        assert!(parse_define("=16").is_err());
    }
}
