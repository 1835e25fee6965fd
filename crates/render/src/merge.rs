//! Merging renders of one scene made with different seeds (e.g. one per machine of a cluster).
//!
//! Each part is a [`Film`] of per-pixel sums, sums of squares and counts, so the merge is the
//! pixel-wise sum of the parts' statistics: the merged mean Σx / n weights each part by its
//! sample count, and the variance of the mean comes out of the summed moments. Parts are added
//! in the order given, which keeps the f64 sums reproducible.
//!
//! Parts must render the same thing: same scene, strategy and integrator
//! ([`RenderMetadata::merged`]), the same value of every `extra` key listed in
//! [`IDENTITY_KEYS`] (e.g. a digest of the scene file), the same image size, and distinct
//! seeds (the same seed would count the same sample streams twice).

use crate::film::{Film, FilmError};
use crate::output::exr::{MetadataMismatch, RenderMetadata};

/// `extra` keys whose values must agree between parts (absent counts as a value).
pub const IDENTITY_KEYS: [&str; 1] = ["scene_digest"];

/// Why renders could not be merged.
#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    /// The metadata differ or repeat a seed.
    #[error("{0}")]
    Metadata(#[from] MetadataMismatch),
    /// An identity key of the metadata differs.
    #[error("part {index} has a different {key} ({part:?}) than the first part ({first:?})")]
    Identity {
        /// Index of the offending part.
        index: usize,
        /// The `extra` key.
        key: &'static str,
        /// The first part's value.
        first: Option<String>,
        /// The offending part's value.
        part: Option<String>,
    },
    /// An image size differs.
    #[error("part {index}: {source}")]
    Size {
        /// Index of the offending part.
        index: usize,
        /// The size mismatch.
        source: FilmError,
    },
}

/// The merge of `parts` (film and metadata each; see the module docs): the summed film and
/// [`RenderMetadata::merged`]'s metadata.
pub fn merge_renders(
    parts: &[(Film, RenderMetadata)],
) -> Result<(Film, RenderMetadata), MergeError> {
    let metadata: Vec<RenderMetadata> = parts.iter().map(|(_, m)| m.clone()).collect();
    let merged_metadata = RenderMetadata::merged(&metadata)?;
    let (first_film, first_meta) = &parts[0];
    for (index, (_, meta)) in parts.iter().enumerate() {
        for key in IDENTITY_KEYS {
            let (a, b) = (first_meta.extra_value(key), meta.extra_value(key));
            if a != b {
                return Err(MergeError::Identity {
                    index,
                    key,
                    first: a.map(str::to_owned),
                    part: b.map(str::to_owned),
                });
            }
        }
    }
    let mut film = Film::new(first_film.width(), first_film.height());
    for (index, (part, _)) in parts.iter().enumerate() {
        film.merge(part)
            .map_err(|source| MergeError::Size { index, source })?;
    }
    Ok((film, merged_metadata))
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn part(seed: u64, spp: u64, value: f32, width: u32) -> (Film, RenderMetadata) {
        let mut film = Film::new(width, 1);
        for _ in 0..spp {
            for x in 0..width {
                film.add_sample(x, 0, Vec3::splat(value));
            }
        }
        let meta = RenderMetadata {
            spp,
            seed,
            scene: "s".into(),
            strategy: "t".into(),
            integrator: "loop".into(),
            extra: vec![("scene_digest".into(), "abc".into())],
        };
        (film, meta)
    }

    #[test]
    fn merge_weights_parts_by_their_sample_counts() {
        let (film, meta) = merge_renders(&[part(1, 3, 1.0, 2), part(2, 1, 5.0, 2)]).unwrap();
        // (3 · 1 + 1 · 5) / 4 = 2, not the unweighted (1 + 5) / 2 = 3.
        assert_eq!(film.mean(0, 0).x, 2.0);
        assert_eq!(film.sample_count(1, 0), 4);
        assert_eq!(meta.spp, 4);
        assert_eq!(meta.extra_value("merged_parts"), Some("1:3,2:1"));
    }

    #[test]
    fn mismatched_parts_are_refused() {
        assert!(matches!(
            merge_renders(&[part(1, 1, 1.0, 2), part(1, 1, 1.0, 2)]),
            Err(MergeError::Metadata(MetadataMismatch::RepeatedSeed {
                seed: 1
            }))
        ));
        let mut other_scene = part(2, 1, 1.0, 2);
        other_scene.1.scene = "elsewhere".into();
        assert!(matches!(
            merge_renders(&[part(1, 1, 1.0, 2), other_scene]),
            Err(MergeError::Metadata(MetadataMismatch::Differs {
                field: "scene",
                ..
            }))
        ));
        let mut edited = part(2, 1, 1.0, 2);
        edited.1.extra[0].1 = "def".into();
        assert!(matches!(
            merge_renders(&[part(1, 1, 1.0, 2), edited]),
            Err(MergeError::Identity { index: 1, .. })
        ));
        assert!(matches!(
            merge_renders(&[part(1, 1, 1.0, 2), part(2, 1, 1.0, 3)]),
            Err(MergeError::Size { index: 1, .. })
        ));
    }
}
