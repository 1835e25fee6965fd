//! What a render is, for its EXR metadata: the scene (path and a digest of the scene file), the
//! strategy's full text, the integrator, seed and spp; and the check that a resumed file is a
//! render of the same thing.

use crate::strategy_args::strategy_text;
use radiant_render::output::exr::{MERGED_PARTS_KEY, RenderMetadata};
use radiant_render::{IntegratorKind, Strategy};
use std::path::Path;

/// The `extra` key of the scene file's digest.
pub const SCENE_DIGEST_KEY: &str = "scene_digest";

/// The 64-bit FNV-1a hash of the scene file's bytes, in hex (it identifies the scene file's
/// content; meshes it references are not hashed). Fowler–Noll–Vo, FNV-1a, 64-bit parameters.
pub fn scene_digest(path: &Path) -> Result<String, String> {
    let bytes =
        std::fs::read(path).map_err(|e| format!("cannot read scene {}: {e}", path.display()))?;
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        hash ^= u64::from(b);
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    }
    Ok(format!("{hash:016x}"))
}

/// The metadata of a render of `scene` (as given on the command line) whose file has `digest`.
pub fn render_metadata(
    scene: &Path,
    digest: &str,
    strategy: &Strategy,
    integrator: IntegratorKind,
    seed: u64,
    spp: u64,
) -> RenderMetadata {
    RenderMetadata {
        spp,
        seed,
        scene: scene.display().to_string(),
        strategy: strategy_text(strategy),
        integrator: integrator.name().to_owned(),
        extra: vec![(SCENE_DIGEST_KEY.to_owned(), digest.to_owned())],
    }
}

/// Whether the render stored in `file` (metadata `stored`) can be continued by this run
/// (`wanted`): same scene content, strategy and integrator, and a single seed (not a merge).
pub fn check_resumable(
    file: &Path,
    stored: &RenderMetadata,
    wanted: &RenderMetadata,
) -> Result<(), String> {
    let name = file.display();
    if stored.extra_value(MERGED_PARTS_KEY).is_some() {
        return Err(format!(
            "{name} is a merge of several seeds and cannot be resumed; resume a part"
        ));
    }
    let stored_digest = stored.extra_value(SCENE_DIGEST_KEY);
    if stored_digest != wanted.extra_value(SCENE_DIGEST_KEY) {
        return Err(format!(
            "{name} is a render of another scene ({} with digest {}), not of {} (digest {})",
            stored.scene,
            stored_digest.unwrap_or("none"),
            wanted.scene,
            wanted.extra_value(SCENE_DIGEST_KEY).unwrap_or("none")
        ));
    }
    for (field, old, new) in [
        ("strategy", &stored.strategy, &wanted.strategy),
        ("integrator", &stored.integrator, &wanted.integrator),
    ] {
        if old != new {
            return Err(format!(
                "{name} was rendered with {field} {old}, this run asks for {new}"
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn meta(strategy: &Strategy, digest: &str) -> RenderMetadata {
        render_metadata(
            Path::new("s.toml"),
            digest,
            strategy,
            IntegratorKind::Loop,
            1,
            4,
        )
    }

    #[test]
    fn resume_checks_scene_strategy_integrator_and_merges() {
        let s = Strategy::default();
        let file = Path::new("f.exr");
        assert!(check_resumable(file, &meta(&s, "ab"), &meta(&s, "ab")).is_ok());
        let err = check_resumable(file, &meta(&s, "ab"), &meta(&s, "cd")).unwrap_err();
        assert!(err.contains("another scene"), "{err}");
        let deeper = Strategy { max_depth: 2, ..s };
        let err = check_resumable(file, &meta(&s, "ab"), &meta(&deeper, "ab")).unwrap_err();
        assert!(err.contains("strategy"), "{err}");
        let mut other = meta(&s, "ab");
        other.integrator = "recursive-v0".into();
        assert!(check_resumable(file, &other, &meta(&s, "ab")).is_err());
        let mut merged = meta(&s, "ab");
        merged
            .extra
            .push((MERGED_PARTS_KEY.to_owned(), "1:4,2:4".to_owned()));
        assert!(check_resumable(file, &merged, &meta(&s, "ab")).is_err());
    }

    #[test]
    fn the_digest_depends_on_the_content() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a"), dir.path().join("b"));
        std::fs::write(&a, "x = 1").unwrap();
        std::fs::write(&b, "x = 2").unwrap();
        assert_ne!(scene_digest(&a).unwrap(), scene_digest(&b).unwrap());
        assert_eq!(scene_digest(&a).unwrap(), scene_digest(&a).unwrap());
        // FNV-1a of the empty input is the offset basis.
        std::fs::write(&a, "").unwrap();
        assert_eq!(scene_digest(&a).unwrap(), "cbf29ce484222325");
    }
}
