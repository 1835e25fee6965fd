//! Linear RGB f32 OpenEXR files with Radiant's render metadata.
//!
//! # Channels (one scan-line layer: ZIP16 lossless compression for `R`, `G`, `B` alone, none with statistics)
//! - `R`, `G`, `B`: f32, the pixel estimate (radiance, linear RGB, the renderer's primaries);
//! - optional statistics, written together by [`write_film_exr`] with
//!   [`FilmChannels::MeanAndStatistics`]:
//!   - `variance.R`, `variance.G`, `variance.B`: f32, the **variance of the pixel estimate**
//!     R = Σw·L / Σw: the delta-method variance of that ratio,
//!     (Σw²L² − 2R·Σw²L + R²·Σw²) / ((Σw)² − Σw²) (see [`Film::variance_of_mean`]). For unit
//!     weights (box filter, filter importance sampling) it is the unbiased sample variance / n;
//!     `+inf` where undefined (n < 2 for unit weights). Splatted pixels share samples with
//!     their neighbours, so neighbouring pixels' errors are correlated; each pixel's variance
//!     is still its own. The `layer.channel` naming is OpenEXR's layer convention, so viewers
//!     show a `variance` layer;
//!   - `sample_count`: u32, n, the accepted samples taken in the pixel (its spp, whichever
//!     pixels they were splatted into).
//!
//!   With these three a [`Film`] is rebuilt closely enough to resume or merge
//!   ([`read_film_exr`], each pixel taken as n unit-weight samples);
//! - optional exact moments, written with [`FilmChannels::Exact`] on top of the statistics, as
//!   the f64 bits in two u32 channels, high and low 32 bits (bit patterns, not images):
//!   `moments.sum.R.hi`, `moments.sum.R.lo`, … (Σw·L per channel), `moments.sum2.*` (Σ(w·L)²),
//!   `moments.w2l.*` (Σw²·L), `moments.w.hi/lo` (Σw) and `moments.w2.hi/lo` (Σw²). With them
//!   [`read_film_exr`] rebuilds the film losslessly, so a resumed render equals a straight one
//!   bit for bit. A file with `sum` and `sum2` but no weight moments (written before splatting)
//!   is read as unit weights (Σw = Σw² = n, Σw²L = Σw·L).
//!
//! # Metadata (custom header attributes, all of EXR type `string` unless noted)
//! | attribute | content |
//! |---|---|
//! | `radiant.format` | metadata layout version, `"1"`; its presence marks a Radiant file |
//! | `radiant.spp` | samples per pixel reached, decimal u64 |
//! | `radiant.seed` | the render's seed, decimal u64 |
//! | `radiant.scene` | the scene (path or name), UTF-8 |
//! | `radiant.strategy` | the sampling strategy, UTF-8 (the integrator crate's canonical form) |
//! | `radiant.integrator` | the integrator, UTF-8 |
//! | `radiant.rejected` | rejected non-finite samples, decimal u64 (films only) |
//! | `radiant.extra` | `stringvector` of alternating keys and values, in order (absent if none) |
//!
//! u64s are decimal strings because EXR's integer attribute is only i32. Strings are stored as
//! their UTF-8 bytes (EXR strings are byte strings). The header's `software` field says
//! `Radiant <version>`.
//!
//! # Resume and merge
//! - Resume: [`read_film_exr`] gives the [`Film`] and its [`RenderMetadata`]; check
//!   [`RenderMetadata::is_same_render_as`] against the new run, render sample indices
//!   `spp ..` with the *same* seed into a new film, [`Film::merge`] it into the old one, and
//!   write with `spp` = the new total. From a file written with [`FilmChannels::Exact`] the
//!   film is rebuilt losslessly and a resume that continues its sums
//!   ([`crate::progressive`]) equals a straight render bit for bit; from statistics alone it
//!   equals one up to the f32 rounding of the stored means and variances.
//! - Merge (different seeds): read each part's film, merge them in argument order (a fixed
//!   order keeps the f64 sums reproducible), and write [`RenderMetadata::merged`], which sums
//!   `spp`, refuses mismatched or repeated-seed parts, and lists the parts in
//!   `extra["merged_parts"]` as `seed:spp`.
//!
//! # Reading
//! [`read_exr`] reads Radiant's files and plain RGB EXRs from other renderers (f16, f32 or u32
//! channels, any compression the `exr` crate decodes): it takes the first layer with `R`, `G`
//! and `B` channels. Before decoding pixels it reads the headers and refuses images larger than
//! [`MAX_PIXELS`] or files declaring more than [`MAX_FILE_SAMPLES`] samples in all, so a hostile
//! header cannot make it allocate gigabytes. Every error names the file.

use super::atomic::write_atomically;
use super::{OutputError, RgbImage};
use crate::film::{Film, FilmMoments};
use ::exr::meta::attribute::AttributeValue;
use ::exr::prelude::{
    AnyChannel, AnyChannels, Encoding, FlatSamples, Image, Layer, LayerAttributes, MetaData,
    ReadChannels, ReadLayers, SmallVec, Text, WritableImage, read,
};
use glam::Vec3;
use std::collections::HashMap;
use std::fs::File;
use std::io::{BufReader, Cursor, Read, Seek, SeekFrom};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

/// The largest image (width · height) [`read_exr`] accepts: 2²⁵ pixels, e.g. 8K UHD.
pub const MAX_PIXELS: u64 = 1 << 25;

/// The most samples (pixels × channels, over all layers) a file read by [`read_exr`] may
/// declare: 2²⁸, 1 GiB at f32.
pub const MAX_FILE_SAMPLES: u64 = 1 << 28;

/// The metadata layout version written in `radiant.format`.
pub const METADATA_FORMAT_VERSION: u32 = 1;

/// Names of Radiant's channels and attributes.
mod names {
    pub const VARIANCE: [&str; 3] = ["variance.R", "variance.G", "variance.B"];
    pub const SAMPLE_COUNT: &str = "sample_count";
    pub const FORMAT: &str = "radiant.format";
    pub const SPP: &str = "radiant.spp";
    pub const SEED: &str = "radiant.seed";
    pub const SCENE: &str = "radiant.scene";
    pub const STRATEGY: &str = "radiant.strategy";
    pub const INTEGRATOR: &str = "radiant.integrator";
    pub const REJECTED: &str = "radiant.rejected";
    pub const EXTRA: &str = "radiant.extra";
    /// The one header attribute that carries all of the above: a string vector of alternating
    /// names and values (the extra pairs as `radiant.extra:KEY`). The exr crate keeps custom
    /// attributes in a randomly ordered hash map, so separate attributes would make the header
    /// bytes (and so two renders of the same image) differ from run to run.
    pub const METADATA: &str = "radiant.metadata";
    /// Prefix of an extra pair's name inside [`METADATA`].
    pub const EXTRA_PREFIX: &str = "radiant.extra:";
}

/// What a render was: enough to resume it (same scene, strategy and integrator; continue from
/// `spp` with `seed`) or to merge it with renders of other seeds.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct RenderMetadata {
    /// Samples per pixel reached (for an interrupted render, what was actually done).
    pub spp: u64,
    /// The seed of the render's sample streams.
    pub seed: u64,
    /// The scene rendered (its path or name).
    pub scene: String,
    /// The strategy, in the integrator crate's canonical text form.
    pub strategy: String,
    /// The integrator (e.g. `loop`, `wavefront`).
    pub integrator: String,
    /// Further key–value pairs, kept in order (e.g. merged seeds, the Radiant commit).
    pub extra: Vec<(String, String)>,
}

impl RenderMetadata {
    /// Whether `other` renders the same thing: the same scene, strategy and integrator, so the
    /// two may be resumed from or merged (seeds and spp may differ).
    pub fn is_same_render_as(&self, other: &RenderMetadata) -> bool {
        self.scene == other.scene
            && self.strategy == other.strategy
            && self.integrator == other.integrator
    }

    /// The metadata of the merge of `parts` (renders of one scene, strategy and integrator
    /// with distinct seeds, merged by sample count): `spp` is the sum, `seed` the first part's,
    /// `extra` the first part's entries except [`MERGED_PARTS_KEY`], followed by
    /// `merged_parts` = the parts' `seed:spp` list (flattening parts that are merges
    /// themselves), e.g. `"1:64,2:64"`. Refuses parts that differ in scene, strategy or
    /// integrator, or that share a seed (the same sample streams would count twice).
    pub fn merged(parts: &[RenderMetadata]) -> Result<RenderMetadata, MetadataMismatch> {
        let first = parts.first().ok_or(MetadataMismatch::NoParts)?;
        let mut seeds_and_spp: Vec<(u64, u64)> = Vec::new();
        let mut spp = 0u64;
        for (index, part) in parts.iter().enumerate() {
            for (field, left, right) in [
                ("scene", &first.scene, &part.scene),
                ("strategy", &first.strategy, &part.strategy),
                ("integrator", &first.integrator, &part.integrator),
            ] {
                if left != right {
                    return Err(MetadataMismatch::Differs {
                        index,
                        field,
                        first: left.clone(),
                        part: right.clone(),
                    });
                }
            }
            spp = spp.saturating_add(part.spp);
            seeds_and_spp.extend(part.parts());
        }
        for (i, &(seed, _)) in seeds_and_spp.iter().enumerate() {
            if seeds_and_spp[..i].iter().any(|&(s, _)| s == seed) {
                return Err(MetadataMismatch::RepeatedSeed { seed });
            }
        }
        let mut extra: Vec<(String, String)> = first
            .extra
            .iter()
            .filter(|(k, _)| k != MERGED_PARTS_KEY)
            .cloned()
            .collect();
        let listing: Vec<String> = seeds_and_spp
            .iter()
            .map(|(seed, spp)| format!("{seed}:{spp}"))
            .collect();
        extra.push((MERGED_PARTS_KEY.to_owned(), listing.join(",")));
        Ok(RenderMetadata {
            spp,
            seed: first.seed,
            scene: first.scene.clone(),
            strategy: first.strategy.clone(),
            integrator: first.integrator.clone(),
            extra,
        })
    }

    /// The (seed, spp) sample streams this render consists of: its `merged_parts` listing if it
    /// is a merge (malformed entries are skipped), else the single `(seed, spp)`.
    pub fn parts(&self) -> Vec<(u64, u64)> {
        match self.extra_value(MERGED_PARTS_KEY) {
            Some(listing) => listing
                .split(',')
                .filter_map(|entry| {
                    let (seed, spp) = entry.split_once(':')?;
                    Some((seed.trim().parse().ok()?, spp.trim().parse().ok()?))
                })
                .collect(),
            None => vec![(self.seed, self.spp)],
        }
    }

    /// The value of the first `extra` entry named `key`.
    pub fn extra_value(&self, key: &str) -> Option<&str> {
        self.extra
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }
}

/// The `extra` key listing the `seed:spp` parts of a merged render (see
/// [`RenderMetadata::merged`]).
pub const MERGED_PARTS_KEY: &str = "merged_parts";

/// Why [`RenderMetadata::merged`] refused to merge.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum MetadataMismatch {
    /// No parts were given.
    #[error("no renders to merge")]
    NoParts,
    /// A part renders something else than the first.
    #[error("part {index} has a different {field} ({part:?}) than the first part ({first:?})")]
    Differs {
        /// Index of the offending part.
        index: usize,
        /// `scene`, `strategy` or `integrator`.
        field: &'static str,
        /// The first part's value.
        first: String,
        /// The offending part's value.
        part: String,
    },
    /// Two parts used the same seed: they share sample streams and are not independent.
    #[error("two parts use seed {seed}; merged renders need distinct seeds")]
    RepeatedSeed {
        /// The repeated seed.
        seed: u64,
    },
}

/// Which channels [`write_film_exr`] writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FilmChannels {
    /// `R`, `G`, `B` only.
    Mean,
    /// `R`, `G`, `B`, `variance.R/G/B` and `sample_count`: what resume and merge need.
    MeanAndStatistics,
    /// [`FilmChannels::MeanAndStatistics`] plus the exact f64 moments (`moments.*`), for a
    /// lossless resume or merge.
    Exact,
}

/// The names of the exact-moment channels of `moment` (`"sum"` or `"sum2"`): per colour
/// channel, the high and low halves of the f64 bits.
fn moment_channel_names(moment: &str) -> [[String; 2]; 3] {
    ["R", "G", "B"].map(|c| ["hi", "lo"].map(|half| format!("moments.{moment}.{c}.{half}")))
}

/// The two u32 channels (high, low bits) of one colour channel of f64 moments.
fn moment_channels(
    values: &[glam::DVec3],
    moment: &str,
) -> impl Iterator<Item = AnyChannel<FlatSamples>> {
    let names = moment_channel_names(moment);
    (0..3).flat_map(move |channel| {
        let bits: Vec<u64> = values.iter().map(|v| v[channel].to_bits()).collect();
        let high = bits.iter().map(|b| (b >> 32) as u32).collect();
        let low = bits.iter().map(|&b| b as u32).collect();
        [
            AnyChannel::new(names[channel][0].as_str(), FlatSamples::U32(high)),
            AnyChannel::new(names[channel][1].as_str(), FlatSamples::U32(low)),
        ]
    })
}

/// The names (high, low bits) of the exact-moment channels of the scalar `moment`.
fn scalar_moment_channel_names(moment: &str) -> [String; 2] {
    ["hi", "lo"].map(|half| format!("moments.{moment}.{half}"))
}

/// The two u32 channels (high, low bits) of a scalar f64 moment.
fn scalar_moment_channels(values: &[f64], moment: &str) -> [AnyChannel<FlatSamples>; 2] {
    let [high_name, low_name] = scalar_moment_channel_names(moment);
    let high = values.iter().map(|v| (v.to_bits() >> 32) as u32).collect();
    let low = values.iter().map(|v| v.to_bits() as u32).collect();
    [
        AnyChannel::new(high_name.as_str(), FlatSamples::U32(high)),
        AnyChannel::new(low_name.as_str(), FlatSamples::U32(low)),
    ]
}

/// Everything [`read_exr_contents`] finds in a file.
#[derive(Debug, Clone, PartialEq)]
pub struct ExrContents {
    /// The `R`, `G`, `B` channels.
    pub image: RgbImage,
    /// `variance.R/G/B` if all three are present (the variance of the pixel mean).
    pub variance_of_mean: Option<Vec<Vec3>>,
    /// `sample_count` if present.
    pub sample_count: Option<Vec<u32>>,
    /// `radiant.rejected` if present.
    pub rejected: Option<u64>,
    /// Radiant's metadata, if the file has `radiant.format`.
    pub metadata: Option<RenderMetadata>,
    /// The exact moments (Σw·L, Σ(w·L)²) per pixel if all their `moments.*` channels are
    /// present.
    pub moments: Option<(Vec<glam::DVec3>, Vec<glam::DVec3>)>,
    /// The exact weight moments (Σw, Σw², Σw²·L) if all their `moments.*` channels are present.
    pub weight_moments: Option<(Vec<f64>, Vec<f64>, Vec<glam::DVec3>)>,
}

/// Writes `image` as a linear RGB f32 EXR, atomically, with `metadata` in the header if given.
pub fn write_rgb_exr(
    path: &Path,
    image: &RgbImage,
    metadata: Option<&RenderMetadata>,
) -> Result<(), OutputError> {
    check_write_size(path, image.width, image.height, image.pixels.len())?;
    let channels = rgb_channels(&image.pixels);
    let attributes = layer_attributes(metadata, None);
    write_layer(path, image.width, image.height, channels, attributes)
}

/// Writes a film's pixel means (and with [`FilmChannels::MeanAndStatistics`] its variance of
/// the mean and sample counts) atomically, with `metadata` and the film's rejected count.
pub fn write_film_exr(
    path: &Path,
    film: &Film,
    metadata: &RenderMetadata,
    channels: FilmChannels,
) -> Result<(), OutputError> {
    let image = film.mean_image();
    check_write_size(path, image.width, image.height, image.pixels.len())?;
    let mut list = rgb_channels(&image.pixels);
    if channels != FilmChannels::Mean {
        let variance = film.variance_of_mean_image();
        for (channel, name) in names::VARIANCE.iter().enumerate() {
            let values = variance.iter().map(|v| v[channel]).collect();
            list.push(AnyChannel::new(*name, FlatSamples::F32(values)));
        }
        list.push(AnyChannel::new(
            names::SAMPLE_COUNT,
            FlatSamples::U32(film.sample_counts().to_vec()),
        ));
    }
    if channels == FilmChannels::Exact {
        let m = film.moments();
        list.extend(moment_channels(&m.sum, "sum"));
        list.extend(moment_channels(&m.sum_of_squares, "sum2"));
        list.extend(moment_channels(&m.weight_sq_sum, "w2l"));
        list.extend(scalar_moment_channels(&m.weight, "w"));
        list.extend(scalar_moment_channels(&m.weight_sq, "w2"));
    }
    let attributes = layer_attributes(Some(metadata), Some(film.total_rejected()));
    write_layer(path, image.width, image.height, list, attributes)
}

/// Reads the `R`, `G`, `B` image of an EXR and Radiant's metadata if present.
pub fn read_exr(path: &Path) -> Result<(RgbImage, Option<RenderMetadata>), OutputError> {
    let contents = read_exr_contents(path)?;
    Ok((contents.image, contents.metadata))
}

/// Reads a Radiant EXR written with [`FilmChannels::MeanAndStatistics`] back into a [`Film`]
/// (see [`Film::from_pixel_statistics`]) with its metadata: the input of resume and merge.
pub fn read_film_exr(path: &Path) -> Result<(Film, RenderMetadata), OutputError> {
    let contents = read_exr_contents(path)?;
    let invalid = |reason: &str| OutputError::Invalid {
        path: path.to_path_buf(),
        reason: reason.to_owned(),
    };
    let metadata = contents
        .metadata
        .ok_or_else(|| invalid("not written by Radiant (no radiant.format attribute)"))?;
    let (Some(variance), Some(count)) = (contents.variance_of_mean, contents.sample_count) else {
        return Err(invalid(
            "no variance.R/G/B and sample_count channels (written without statistics)",
        ));
    };
    let image = contents.image;
    if let Some((sum, sum_of_squares)) = contents.moments {
        let moments = match contents.weight_moments {
            Some((weight, weight_sq, weight_sq_sum)) => FilmMoments {
                weight,
                weight_sq,
                sum,
                sum_of_squares,
                weight_sq_sum,
                sample_count: count,
            },
            None => FilmMoments::unit_weight(sum, sum_of_squares, count),
        };
        let film = Film::from_moments(
            image.width,
            image.height,
            moments,
            contents.rejected.unwrap_or(0),
        )
        .map_err(|e| invalid(&e.to_string()))?;
        return Ok((film, metadata));
    }
    let film = Film::from_pixel_statistics(
        image.width,
        image.height,
        &image.pixels,
        &variance,
        &count,
        contents.rejected.unwrap_or(0),
    )
    .map_err(|e| invalid(&e.to_string()))?;
    Ok((film, metadata))
}

/// Reads everything Radiant understands from an EXR file (see the module docs).
pub fn read_exr_contents(path: &Path) -> Result<ExrContents, OutputError> {
    let file = File::open(path).map_err(|source| OutputError::Io {
        path: path.to_path_buf(),
        action: "open",
        source,
    })?;
    decode(BufReader::new(file), path)
}

/// [`read_exr_contents`] on bytes in memory (`name` is used in error messages), e.g. for fuzzing.
pub fn parse_exr_bytes(bytes: &[u8], name: &Path) -> Result<ExrContents, OutputError> {
    decode(Cursor::new(bytes), name)
}

// ---------------------------------------------------------------------------------------------
// Writing

fn check_write_size(path: &Path, width: u32, height: u32, len: usize) -> Result<(), OutputError> {
    if width == 0 || height == 0 {
        return Err(OutputError::BadSize {
            path: path.to_path_buf(),
            width: width.into(),
            height: height.into(),
            reason: "empty (OpenEXR needs at least one pixel)".to_owned(),
        });
    }
    if u64::from(width) * u64::from(height) > MAX_PIXELS {
        return Err(OutputError::BadSize {
            path: path.to_path_buf(),
            width: width.into(),
            height: height.into(),
            reason: format!("larger than the {MAX_PIXELS} pixels Radiant reads back"),
        });
    }
    if len != width as usize * height as usize {
        return Err(OutputError::Invalid {
            path: path.to_path_buf(),
            reason: format!("{len} pixels given for a {width}×{height} image"),
        });
    }
    Ok(())
}

fn rgb_channels(pixels: &[Vec3]) -> Vec<AnyChannel<FlatSamples>> {
    ["R", "G", "B"]
        .iter()
        .enumerate()
        .map(|(channel, name)| {
            let values = pixels.iter().map(|p| p[channel]).collect();
            AnyChannel::new(*name, FlatSamples::F32(values))
        })
        .collect()
}

/// An EXR string holding `s`'s UTF-8 bytes.
fn text(s: &str) -> Text {
    Text::from_bytes_unchecked(SmallVec::from_slice(s.as_bytes()))
}

fn layer_attributes(metadata: Option<&RenderMetadata>, rejected: Option<u64>) -> LayerAttributes {
    let mut attributes = LayerAttributes {
        software_name: Some(text(&format!("Radiant {}", env!("CARGO_PKG_VERSION")))),
        ..LayerAttributes::default()
    };
    if let Some(m) = metadata {
        let mut pairs: Vec<Text> = Vec::new();
        let mut put = |name: &str, value: &str| pairs.extend([text(name), text(value)]);
        put(names::FORMAT, &METADATA_FORMAT_VERSION.to_string());
        put(names::SPP, &m.spp.to_string());
        put(names::SEED, &m.seed.to_string());
        put(names::SCENE, &m.scene);
        put(names::STRATEGY, &m.strategy);
        put(names::INTEGRATOR, &m.integrator);
        if let Some(rejected) = rejected {
            put(names::REJECTED, &rejected.to_string());
        }
        for (k, v) in &m.extra {
            put(&format!("{}{k}", names::EXTRA_PREFIX), v);
        }
        attributes
            .other
            .insert(text(names::METADATA), AttributeValue::TextVector(pairs));
    }
    attributes
}

fn write_layer(
    path: &Path,
    width: u32,
    height: u32,
    channels: Vec<AnyChannel<FlatSamples>>,
    attributes: LayerAttributes,
) -> Result<(), OutputError> {
    // ZIP shrinks the exact-moment channels (the f64 bits of sums) by a few percent at a cost
    // of many times the render's own time at high resolution: write them uncompressed.
    let encoding = if channels.len() > 3 {
        Encoding::UNCOMPRESSED
    } else {
        Encoding::SMALL_LOSSLESS
    };
    let list = SmallVec::from_vec(channels);
    let layer = Layer::new(
        (width as usize, height as usize),
        attributes,
        encoding,
        AnyChannels::sort(list),
    );
    let image = Image::from_layer(layer);
    write_atomically(path, |writer| image.write().to_buffered(writer))
}

// ---------------------------------------------------------------------------------------------
// Reading

/// Runs an `exr` decoding step, turning both its errors and its panics into
/// [`OutputError::NotExr`]. The `exr` crate is not guaranteed panic-free on hostile input
/// (its own fuzz tests wrap reads in `catch_unwind`), so every call into it while reading goes
/// through here. A caught panic still prints through the panic hook; the caller gets an `Err`.
fn guarded<T>(
    path: &Path,
    step: impl FnOnce() -> ::exr::error::Result<T>,
) -> Result<T, OutputError> {
    let not_exr = |reason: String| OutputError::NotExr {
        path: path.to_path_buf(),
        reason,
    };
    match catch_unwind(AssertUnwindSafe(step)) {
        Ok(Ok(value)) => Ok(value),
        Ok(Err(error)) => {
            let reason = error.to_string();
            Err(not_exr(if reason.contains("missing bytes") {
                format!("truncated or corrupt ({reason})")
            } else {
                reason
            }))
        }
        Err(panic) => {
            let message = panic
                .downcast_ref::<&str>()
                .map(|s| (*s).to_owned())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown".to_owned());
            Err(not_exr(format!("the decoder panicked ({message})")))
        }
    }
}

/// The first four bytes of every OpenEXR file (20000630 as a little-endian i32).
const EXR_MAGIC: [u8; 4] = [0x76, 0x2f, 0x31, 0x01];

fn rewind(reader: &mut impl Seek, path: &Path) -> Result<(), OutputError> {
    reader
        .seek(SeekFrom::Start(0))
        .map(|_| ())
        .map_err(|source| OutputError::Io {
            path: path.to_path_buf(),
            action: "seek in",
            source,
        })
}

fn decode(mut reader: impl Read + Seek, path: &Path) -> Result<ExrContents, OutputError> {
    let bad_size = |width: u64, height: u64, reason: String| OutputError::BadSize {
        path: path.to_path_buf(),
        width,
        height,
        reason,
    };
    let invalid = |reason: String| OutputError::Invalid {
        path: path.to_path_buf(),
        reason,
    };

    // 0. The magic number, for a clear message on files that are not EXR at all.
    let mut magic = [0u8; 4];
    let mut magic_len = 0;
    while magic_len < 4 {
        match reader.read(&mut magic[magic_len..]) {
            Ok(0) => break,
            Ok(n) => magic_len += n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(source) => {
                return Err(OutputError::Io {
                    path: path.to_path_buf(),
                    action: "read",
                    source,
                });
            }
        }
    }
    if magic_len < 4 || magic != EXR_MAGIC {
        return Err(OutputError::NotExr {
            path: path.to_path_buf(),
            reason: if magic_len < 4 {
                format!("only {magic_len} bytes long")
            } else {
                "no OpenEXR magic number at the start".to_owned()
            },
        });
    }
    rewind(&mut reader, path)?;

    // 1. Headers only: find the RGB layer and bound the allocation before decoding pixels.
    let meta = guarded(path, || MetaData::read_from_buffered(&mut reader, false))?;
    let mut file_samples = 0u64;
    let mut rgb_layer = None;
    let mut found = Vec::new();
    for (index, header) in meta.headers.iter().enumerate() {
        let (width, height) = (header.layer_size.0 as u64, header.layer_size.1 as u64);
        let pixels = width.saturating_mul(height);
        let channel_count = header.channels.list.len() as u64;
        file_samples = file_samples.saturating_add(pixels.saturating_mul(channel_count));
        let names: Vec<String> = header
            .channels
            .list
            .iter()
            .map(|c| c.name.to_string())
            .collect();
        let has = |n: &str| names.iter().any(|c| c == n);
        if rgb_layer.is_none() && !header.deep && has("R") && has("G") && has("B") {
            rgb_layer = Some(index);
            if width == 0 || height == 0 {
                return Err(bad_size(width, height, "empty".to_owned()));
            }
            if pixels > MAX_PIXELS {
                return Err(bad_size(
                    width,
                    height,
                    format!("larger than {MAX_PIXELS} pixels"),
                ));
            }
            for channel in header.channels.list.iter() {
                if channel.sampling.0 != 1 || channel.sampling.1 != 1 {
                    return Err(invalid(format!(
                        "channel {} is subsampled ({}×{}), which Radiant does not read",
                        channel.name, channel.sampling.0, channel.sampling.1
                    )));
                }
            }
        }
        found.extend(names);
    }
    if file_samples > MAX_FILE_SAMPLES {
        return Err(invalid(format!(
            "the file declares {file_samples} samples in all, more than the {MAX_FILE_SAMPLES} \
             Radiant reads"
        )));
    }
    let Some(layer_index) = rgb_layer else {
        return Err(OutputError::MissingChannels {
            path: path.to_path_buf(),
            found: if found.is_empty() {
                "none".to_owned()
            } else {
                found.join(", ")
            },
        });
    };

    // 2. Pixels.
    rewind(&mut reader, path)?;
    let image = guarded(path, || {
        read()
            .no_deep_data()
            .largest_resolution_level()
            .all_channels()
            .all_layers()
            .all_attributes()
            .from_buffered(&mut reader)
    })?;
    let layer = image
        .layer_data
        .get(layer_index)
        .ok_or_else(|| invalid("the RGB layer vanished while decoding".to_owned()))?;
    let (width, height) = (layer.size.0, layer.size.1);
    let pixel_count = width * height;
    let channel = |name: &str| {
        layer
            .channel_data
            .list
            .iter()
            .find(|c| c.name.to_string() == name)
            .map(|c| &c.sample_data)
    };
    let as_f32 = |name: &str| -> Result<Option<Vec<f32>>, OutputError> {
        let Some(samples) = channel(name) else {
            return Ok(None);
        };
        let values: Vec<f32> = match samples {
            FlatSamples::F16(v) => v.iter().map(|h| h.to_f32()).collect(),
            FlatSamples::F32(v) => v.clone(),
            FlatSamples::U32(v) => v.iter().map(|&u| u as f32).collect(),
        };
        if values.len() != pixel_count {
            return Err(invalid(format!(
                "channel {name} holds {} samples for {pixel_count} pixels",
                values.len()
            )));
        }
        Ok(Some(values))
    };
    let columns_to_vec3 = |r: Vec<f32>, g: Vec<f32>, b: Vec<f32>| -> Vec<Vec3> {
        r.into_iter()
            .zip(g)
            .zip(b)
            .map(|((r, g), b)| Vec3::new(r, g, b))
            .collect()
    };
    let missing = || invalid("R, G or B vanished while decoding".to_owned());
    let pixels = columns_to_vec3(
        as_f32("R")?.ok_or_else(missing)?,
        as_f32("G")?.ok_or_else(missing)?,
        as_f32("B")?.ok_or_else(missing)?,
    );
    let variance_of_mean = match (
        as_f32(names::VARIANCE[0])?,
        as_f32(names::VARIANCE[1])?,
        as_f32(names::VARIANCE[2])?,
    ) {
        (Some(r), Some(g), Some(b)) => Some(columns_to_vec3(r, g, b)),
        _ => None,
    };
    let sample_count = match channel(names::SAMPLE_COUNT) {
        None => None,
        Some(FlatSamples::U32(v)) if v.len() == pixel_count => Some(v.clone()),
        Some(_) => {
            return Err(invalid(format!(
                "channel {} is not u32 with one sample per pixel",
                names::SAMPLE_COUNT
            )));
        }
    };

    let u32_channel = |name: &str| match channel(name) {
        Some(FlatSamples::U32(v)) if v.len() == pixel_count => Some(v),
        _ => None,
    };
    let moment = |moment: &str| -> Option<Vec<glam::DVec3>> {
        let mut out = vec![glam::DVec3::ZERO; pixel_count];
        for (c, [high, low]) in moment_channel_names(moment).iter().enumerate() {
            let (high, low) = (u32_channel(high)?, u32_channel(low)?);
            for (value, (&h, &l)) in out.iter_mut().zip(high.iter().zip(low)) {
                value[c] = f64::from_bits(u64::from(h) << 32 | u64::from(l));
            }
        }
        Some(out)
    };
    let moments = moment("sum").zip(moment("sum2"));
    let scalar = |moment: &str| -> Option<Vec<f64>> {
        let [high, low] = scalar_moment_channel_names(moment);
        let (high, low) = (u32_channel(&high)?, u32_channel(&low)?);
        Some(
            high.iter()
                .zip(low)
                .map(|(&h, &l)| f64::from_bits(u64::from(h) << 32 | u64::from(l)))
                .collect(),
        )
    };
    let weight_moments = match (scalar("w"), scalar("w2"), moment("w2l")) {
        (Some(w), Some(w2), Some(w2l)) => Some((w, w2, w2l)),
        _ => None,
    };

    let mut attributes: HashMap<String, &AttributeValue> = HashMap::new();
    for (name, value) in image.attributes.other.iter().chain(&layer.attributes.other) {
        attributes.insert(name.to_string(), value);
    }
    let unpacked = unpack_metadata(attributes.get(names::METADATA).copied());
    for (name, value) in &unpacked {
        attributes.insert(name.clone(), value);
    }
    let metadata = parse_metadata(&attributes, path)?;
    let rejected = attributes
        .get(names::REJECTED)
        .map(|v| parse_u64(v, names::REJECTED, path))
        .transpose()?;

    Ok(ExrContents {
        image: RgbImage {
            width: width as u32,
            height: height as u32,
            pixels,
        },
        variance_of_mean,
        sample_count,
        rejected,
        metadata,
        moments,
        weight_moments,
    })
}

/// The entries of the packed [`names::METADATA`] attribute as separate attributes: each name
/// with its string value, and the extra pairs gathered into one [`names::EXTRA`] string vector.
/// A missing or malformed attribute unpacks to nothing (then no metadata is found).
fn unpack_metadata(packed: Option<&AttributeValue>) -> Vec<(String, AttributeValue)> {
    let Some(AttributeValue::TextVector(items)) = packed else {
        return Vec::new();
    };
    let mut out = Vec::new();
    let mut extra = Vec::new();
    for pair in items.chunks_exact(2) {
        let name = String::from_utf8_lossy(pair[0].as_slice()).into_owned();
        match name.strip_prefix(names::EXTRA_PREFIX) {
            Some(key) => extra.extend([text(key), pair[1].clone()]),
            None => out.push((name, AttributeValue::Text(pair[1].clone()))),
        }
    }
    if !extra.is_empty() {
        out.push((names::EXTRA.to_owned(), AttributeValue::TextVector(extra)));
    }
    out
}

/// The UTF-8 text of a `string` attribute.
fn attribute_string(
    value: &AttributeValue,
    name: &str,
    path: &Path,
) -> Result<String, OutputError> {
    let invalid = |what: &str| OutputError::Invalid {
        path: PathBuf::from(path),
        reason: format!("attribute {name} {what}"),
    };
    match value {
        AttributeValue::Text(t) => {
            String::from_utf8(t.as_slice().to_vec()).map_err(|_| invalid("is not UTF-8"))
        }
        _ => Err(invalid("is not a string")),
    }
}

fn parse_u64(value: &AttributeValue, name: &str, path: &Path) -> Result<u64, OutputError> {
    let s = attribute_string(value, name, path)?;
    s.parse().map_err(|_| OutputError::Invalid {
        path: path.to_path_buf(),
        reason: format!("attribute {name} = {s:?} is not an unsigned integer"),
    })
}

fn parse_metadata(
    attributes: &HashMap<String, &AttributeValue>,
    path: &Path,
) -> Result<Option<RenderMetadata>, OutputError> {
    let invalid = |reason: String| OutputError::Invalid {
        path: path.to_path_buf(),
        reason,
    };
    let Some(format) = attributes.get(names::FORMAT) else {
        return Ok(None);
    };
    let version = parse_u64(format, names::FORMAT, path)?;
    if version != u64::from(METADATA_FORMAT_VERSION) {
        return Err(invalid(format!(
            "Radiant metadata format {version} is not the supported {METADATA_FORMAT_VERSION}"
        )));
    }
    let get = |name: &str| {
        attributes
            .get(name)
            .copied()
            .ok_or_else(|| invalid(format!("Radiant file without the {name} attribute")))
    };
    let extra = match attributes.get(names::EXTRA) {
        None => Vec::new(),
        Some(AttributeValue::TextVector(list)) => {
            if list.len() % 2 != 0 {
                return Err(invalid(format!(
                    "{} has an odd number of entries",
                    names::EXTRA
                )));
            }
            let mut pairs = Vec::with_capacity(list.len() / 2);
            for pair in list.chunks_exact(2) {
                let utf8 = |t: &Text| {
                    String::from_utf8(t.as_slice().to_vec())
                        .map_err(|_| invalid(format!("{} is not UTF-8", names::EXTRA)))
                };
                pairs.push((utf8(&pair[0])?, utf8(&pair[1])?));
            }
            pairs
        }
        Some(_) => return Err(invalid(format!("{} is not a string vector", names::EXTRA))),
    };
    Ok(Some(RenderMetadata {
        spp: parse_u64(get(names::SPP)?, names::SPP, path)?,
        seed: parse_u64(get(names::SEED)?, names::SEED, path)?,
        scene: attribute_string(get(names::SCENE)?, names::SCENE, path)?,
        strategy: attribute_string(get(names::STRATEGY)?, names::STRATEGY, path)?,
        integrator: attribute_string(get(names::INTEGRATOR)?, names::INTEGRATOR, path)?,
        extra,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    const MITSUBA_REFERENCE: &str = "/work/shared/references/cornell-box/mitsuba-256.exr";

    fn metadata() -> RenderMetadata {
        RenderMetadata {
            spp: (1u64 << 40) + 7,
            seed: u64::MAX,
            scene: "scenes/cornell-box/scene.toml — «Ünïcode»".to_owned(),
            strategy: "direction=bsdf direct=mis_balance light_select=power rr=reflectance"
                .to_owned(),
            integrator: "wavefront".to_owned(),
            extra: vec![
                ("merged_seeds".to_owned(), "1,2,3".to_owned()),
                ("empty".to_owned(), String::new()),
                (
                    "a key longer than thirty-one bytes, with spaces".to_owned(),
                    "v".to_owned(),
                ),
            ],
        }
    }

    /// An image whose values exercise f32: subnormals, huge, negative zero, a NaN payload.
    fn awkward_image(width: u32, height: u32) -> RgbImage {
        let mut pixels = Vec::new();
        for i in 0..width * height {
            let f = i as f32;
            pixels.push(Vec3::new(
                f * 0.1 + 1e-40,
                -0.0 + f.sqrt() * 3.3e4,
                1.0 / (f + 1.0),
            ));
        }
        pixels[0] = Vec3::new(f32::MAX, f32::MIN_POSITIVE, -1.5);
        RgbImage {
            width,
            height,
            pixels,
        }
    }

    fn bits(image: &RgbImage) -> Vec<[u32; 3]> {
        image
            .pixels
            .iter()
            .map(|p| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()])
            .collect()
    }

    #[test]
    fn rgb_round_trip_is_exact_with_metadata() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("image.exr");
        let image = awkward_image(13, 7);
        write_rgb_exr(&path, &image, Some(&metadata())).unwrap();
        let (read_back, meta) = read_exr(&path).unwrap();
        assert_eq!((read_back.width, read_back.height), (13, 7));
        assert_eq!(bits(&read_back), bits(&image));
        assert_eq!(meta, Some(metadata()));

        write_rgb_exr(&path, &image, None).unwrap();
        let contents = read_exr_contents(&path).unwrap();
        assert_eq!(contents.metadata, None);
        assert_eq!(contents.variance_of_mean, None);
        assert_eq!(bits(&contents.image), bits(&image));
    }

    #[test]
    fn empty_metadata_strings_round_trip() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("empty.exr");
        let meta = RenderMetadata::default();
        write_rgb_exr(&path, &RgbImage::new(1, 1), Some(&meta)).unwrap();
        assert_eq!(read_exr(&path).unwrap().1, Some(meta));
    }

    #[test]
    fn exact_channels_round_trip_the_moments_bit_for_bit() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("exact.exr");
        let mut film = Film::new(5, 3);
        for i in 0..40u32 {
            let v = Vec3::new(i as f32 * 0.37, 1.0 / (i + 1) as f32, (i % 7) as f32 * 1e3);
            film.add_sample(i % 5, (i / 5) % 3, v);
        }
        film.add_sample(1, 1, Vec3::NAN);
        write_film_exr(&path, &film, &metadata(), FilmChannels::Exact).unwrap();
        let (back, meta) = read_film_exr(&path).unwrap();
        assert_eq!(back, film);
        assert_eq!(meta, metadata());
        // Without the moments the film comes back only approximately: the control.
        write_film_exr(&path, &film, &metadata(), FilmChannels::MeanAndStatistics).unwrap();
        let (lossy, _) = read_film_exr(&path).unwrap();
        assert_ne!(lossy, film);
        assert_eq!(lossy.sample_counts(), film.sample_counts());
    }

    #[test]
    fn film_round_trip_keeps_the_statistics() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("film.exr");
        let mut film = Film::new(9, 4);
        let mut k = 0u32;
        for y in 0..4 {
            for x in 0..9 {
                for s in 0..(x + y) % 4 {
                    k += 1;
                    film.add_sample(x, y, Vec3::new(k as f32 * 0.37 % 5.0, s as f32, 1.0));
                }
            }
        }
        film.add_sample(2, 2, Vec3::NAN);
        write_film_exr(&path, &film, &metadata(), FilmChannels::MeanAndStatistics).unwrap();
        let contents = read_exr_contents(&path).unwrap();
        assert_eq!(contents.sample_count.as_deref(), Some(film.sample_counts()));
        assert_eq!(contents.rejected, Some(1));
        let variance = contents.variance_of_mean.unwrap();
        let expected = film.variance_of_mean_image();
        assert_eq!(
            variance
                .iter()
                .map(|v| v.to_array().map(f32::to_bits))
                .collect::<Vec<_>>(),
            expected
                .iter()
                .map(|v| v.to_array().map(f32::to_bits))
                .collect::<Vec<_>>()
        );
        assert_eq!(bits(&contents.image), bits(&film.mean_image()));

        let (rebuilt, meta) = read_film_exr(&path).unwrap();
        assert_eq!(meta, metadata());
        assert_eq!(rebuilt.sample_counts(), film.sample_counts());
        assert_eq!(rebuilt.total_rejected(), 1);

        write_film_exr(&path, &film, &metadata(), FilmChannels::Mean).unwrap();
        let err = read_film_exr(&path).unwrap_err();
        assert!(err.to_string().contains("sample_count"), "{err}");
        assert_eq!(read_exr_contents(&path).unwrap().sample_count, None);
    }

    #[test]
    fn reads_the_mitsuba_reference() {
        let (image, meta) = read_exr(Path::new(MITSUBA_REFERENCE)).unwrap();
        assert_eq!((image.width, image.height), (256, 256));
        assert_eq!(image.pixels.len(), 256 * 256);
        assert!(
            image
                .pixels
                .iter()
                .all(|p| p.is_finite() && p.min_element() >= 0.0)
        );
        let mean = image
            .pixels
            .iter()
            .map(|p| p.as_dvec3())
            .sum::<glam::DVec3>()
            / 65536.0;
        assert!(
            mean.min_element() > 0.01 && mean.max_element() < 10.0,
            "{mean}"
        );
        assert_eq!(meta, None);
    }

    #[test]
    fn refuses_to_write_empty_or_inconsistent_images() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("x.exr");
        assert!(matches!(
            write_rgb_exr(&path, &RgbImage::new(0, 3), None),
            Err(OutputError::BadSize { .. })
        ));
        let bad = RgbImage {
            width: 2,
            height: 2,
            pixels: vec![Vec3::ZERO; 3],
        };
        assert!(matches!(
            write_rgb_exr(&path, &bad, None),
            Err(OutputError::Invalid { .. })
        ));
        assert!(std::fs::read_dir(dir.path()).unwrap().next().is_none());
    }

    #[test]
    fn a_missing_file_is_an_error_naming_it() {
        let err = read_exr(Path::new("/nonexistent/dir/render.exr")).unwrap_err();
        assert!(matches!(err, OutputError::Io { .. }));
        assert!(
            err.to_string().contains("/nonexistent/dir/render.exr"),
            "{err}"
        );
    }

    fn valid_bytes() -> Vec<u8> {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("v.exr");
        write_rgb_exr(&path, &awkward_image(40, 30), Some(&metadata())).unwrap();
        std::fs::read(path).unwrap()
    }

    #[test]
    fn garbage_and_truncated_bytes_are_errors() {
        let name = Path::new("hostile.exr");
        let valid = valid_bytes();
        assert!(parse_exr_bytes(&valid, name).is_ok());

        let mut cases: Vec<(String, Vec<u8>)> = vec![
            ("empty".into(), Vec::new()),
            ("text".into(), b"this is not an EXR file at all\n".to_vec()),
            ("magic only".into(), vec![0x76, 0x2f, 0x31, 0x01]),
            (
                "magic and version".into(),
                vec![0x76, 0x2f, 0x31, 0x01, 2, 0, 0, 0],
            ),
            (
                "png signature".into(),
                b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR".to_vec(),
            ),
        ];
        for cut in [
            8,
            20,
            100,
            valid.len() / 3,
            valid.len() / 2,
            valid.len() - 40,
            valid.len() - 1,
        ] {
            cases.push((format!("truncated to {cut}"), valid[..cut].to_vec()));
        }
        // Flip bytes in the pixel data (after the header) and in the header.
        let mut corrupt_offsets = valid.clone();
        let n = corrupt_offsets.len();
        for b in &mut corrupt_offsets[n - 2000..n - 1000] {
            *b = 0xFF;
        }
        cases.push(("overwritten chunks".into(), corrupt_offsets));
        let mut seeded = 0x1234_5678u64;
        for trial in 0..64 {
            let mut mutated = valid.clone();
            for _ in 0..8 {
                seeded = seeded.wrapping_mul(6364136223846793005).wrapping_add(1);
                let at = (seeded >> 33) as usize % mutated.len().min(600);
                mutated[at] = (seeded >> 20) as u8;
            }
            cases.push((format!("header mutation {trial}"), mutated));
        }
        let mut failures = Vec::new();
        for (label, bytes) in &cases {
            let result = parse_exr_bytes(bytes, name);
            let must_fail = !label.starts_with("header mutation");
            match result {
                Ok(_) if must_fail => failures.push(label.clone()),
                Ok(_) => {} // a mutation may hit a byte that does not matter
                Err(e) => assert!(e.to_string().contains("hostile.exr"), "{label}: {e}"),
            }
        }
        assert!(failures.is_empty(), "accepted: {failures:?}");
    }

    #[test]
    fn a_truncated_copy_of_the_mitsuba_reference_is_an_error() {
        let bytes = std::fs::read(MITSUBA_REFERENCE).unwrap();
        let name = Path::new("mitsuba-cut.exr");
        assert!(parse_exr_bytes(&bytes, name).is_ok());
        for cut in [bytes.len() / 2, bytes.len() - 100, bytes.len() - 1] {
            let err = parse_exr_bytes(&bytes[..cut], name).unwrap_err();
            assert!(matches!(err, OutputError::NotExr { .. }), "{cut}: {err}");
        }
    }

    #[test]
    fn decoder_panics_become_errors() {
        let err = guarded(Path::new("p.exr"), || -> ::exr::error::Result<()> {
            panic!("deliberate panic inside the decoder guard")
        })
        .unwrap_err();
        assert!(err.to_string().contains("panicked"), "{err}");
        assert!(err.to_string().contains("p.exr"), "{err}");
    }

    #[test]
    fn non_exr_files_say_so() {
        let name = Path::new("q.exr");
        let err = parse_exr_bytes(b"ab", name).unwrap_err();
        assert!(err.to_string().contains("only 2 bytes"), "{err}");
        let err = parse_exr_bytes(b"\x89PNG\r\n\x1a\n", name).unwrap_err();
        assert!(err.to_string().contains("magic number"), "{err}");
        let valid = valid_bytes();
        let err = parse_exr_bytes(&valid[..valid.len() / 2], name).unwrap_err();
        assert!(err.to_string().contains("truncated"), "{err}");
    }

    /// A minimal scan-line EXR header by hand: `channels` of f32, the given data window, no
    /// compression, then an offset table of zeros and no pixel data.
    fn handmade_header(channels: &[&str], max_x: i32, max_y: i32) -> Vec<u8> {
        fn attribute(out: &mut Vec<u8>, name: &str, kind: &str, value: &[u8]) {
            out.extend_from_slice(name.as_bytes());
            out.push(0);
            out.extend_from_slice(kind.as_bytes());
            out.push(0);
            out.extend_from_slice(&(value.len() as i32).to_le_bytes());
            out.extend_from_slice(value);
        }
        let mut out = vec![0x76, 0x2f, 0x31, 0x01, 2, 0, 0, 0];
        let mut chlist = Vec::new();
        for c in channels {
            chlist.extend_from_slice(c.as_bytes());
            chlist.push(0);
            chlist.extend_from_slice(&2i32.to_le_bytes()); // FLOAT
            chlist.extend_from_slice(&[0, 0, 0, 0]); // pLinear + reserved
            chlist.extend_from_slice(&1i32.to_le_bytes());
            chlist.extend_from_slice(&1i32.to_le_bytes());
        }
        chlist.push(0);
        attribute(&mut out, "channels", "chlist", &chlist);
        attribute(&mut out, "compression", "compression", &[0]);
        let mut window = Vec::new();
        for v in [0, 0, max_x, max_y] {
            window.extend_from_slice(&i32::to_le_bytes(v));
        }
        attribute(&mut out, "dataWindow", "box2i", &window);
        attribute(&mut out, "displayWindow", "box2i", &window);
        attribute(&mut out, "lineOrder", "lineOrder", &[0]);
        attribute(&mut out, "pixelAspectRatio", "float", &1f32.to_le_bytes());
        attribute(&mut out, "screenWindowCenter", "v2f", &[0; 8]);
        attribute(&mut out, "screenWindowWidth", "float", &1f32.to_le_bytes());
        out.push(0);
        out.extend_from_slice(&[0; 64]);
        out
    }

    #[test]
    fn absurd_sizes_and_missing_channels_are_refused_before_decoding() {
        let name = Path::new("crafted.exr");
        let huge = handmade_header(&["B", "G", "R"], 1 << 20, 1 << 20);
        let err = parse_exr_bytes(&huge, name).unwrap_err();
        assert!(matches!(err, OutputError::BadSize { .. }), "{err}");
        assert!(err.to_string().contains("crafted.exr"));

        let no_rgb = handmade_header(&["X", "Y", "Z"], 3, 3);
        let err = parse_exr_bytes(&no_rgb, name).unwrap_err();
        assert!(matches!(err, OutputError::MissingChannels { .. }), "{err}");
        assert!(err.to_string().contains("X, Y, Z"), "{err}");

        // A small, well-formed header with no pixel data behind it.
        let hollow = handmade_header(&["B", "G", "R"], 3, 3);
        assert!(parse_exr_bytes(&hollow, name).is_err());
    }

    #[test]
    fn malformed_metadata_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("m.exr");
        // The packed attribute, with one entry changed or left out.
        let packed = |change: &dyn Fn(&str) -> Option<String>| {
            let mut attributes = layer_attributes(Some(&metadata()), None);
            let Some(AttributeValue::TextVector(items)) =
                attributes.other.remove(&text(names::METADATA))
            else {
                panic!("metadata is packed into one attribute");
            };
            let mut out = Vec::new();
            for pair in items.chunks_exact(2) {
                let name = String::from_utf8_lossy(pair[0].as_slice()).into_owned();
                match change(&name) {
                    Some(value) if value == "<drop>" => {}
                    Some(value) => out.extend([pair[0].clone(), text(&value)]),
                    None => out.extend([pair[0].clone(), pair[1].clone()]),
                }
            }
            attributes
                .other
                .insert(text(names::METADATA), AttributeValue::TextVector(out));
            attributes
        };
        let bad_spp = packed(&|n| (n == names::SPP).then(|| "many".to_owned()));
        write_layer(&path, 1, 1, rgb_channels(&[Vec3::ONE]), bad_spp).unwrap();
        let err = read_exr(&path).unwrap_err();
        assert!(err.to_string().contains("radiant.spp"), "{err}");

        let no_seed = packed(&|n| (n == names::SEED).then(|| "<drop>".to_owned()));
        write_layer(&path, 1, 1, rgb_channels(&[Vec3::ONE]), no_seed).unwrap();
        let err = read_exr(&path).unwrap_err();
        assert!(err.to_string().contains("radiant.seed"), "{err}");
    }

    /// Two writes of the same film give the same bytes (the header's attribute order is fixed).
    #[test]
    fn writing_is_deterministic() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a.exr"), dir.path().join("b.exr"));
        let image = RgbImage {
            width: 1,
            height: 1,
            pixels: vec![Vec3::ONE],
        };
        write_rgb_exr(&a, &image, Some(&metadata())).unwrap();
        write_rgb_exr(&b, &image, Some(&metadata())).unwrap();
        assert!(std::fs::read(&a).unwrap() == std::fs::read(&b).unwrap());
    }

    #[test]
    fn merged_metadata_sums_spp_lists_parts_and_refuses_mismatches() {
        let a = RenderMetadata {
            spp: 64,
            seed: 1,
            ..metadata()
        };
        let b = RenderMetadata {
            spp: 32,
            seed: 2,
            ..metadata()
        };
        let ab = RenderMetadata::merged(&[a.clone(), b.clone()]).unwrap();
        assert_eq!((ab.spp, ab.seed), (96, 1));
        assert_eq!(ab.extra_value(MERGED_PARTS_KEY), Some("1:64,2:32"));
        assert_eq!(ab.parts(), vec![(1, 64), (2, 32)]);
        assert_eq!(ab.extra_value("merged_seeds"), Some("1,2,3"));
        let c = RenderMetadata {
            spp: 8,
            seed: 3,
            ..metadata()
        };
        let abc = RenderMetadata::merged(&[ab.clone(), c]).unwrap();
        assert_eq!(abc.spp, 104);
        assert_eq!(abc.parts(), vec![(1, 64), (2, 32), (3, 8)]);
        assert_eq!(
            abc.extra
                .iter()
                .filter(|(k, _)| k == MERGED_PARTS_KEY)
                .count(),
            1
        );

        assert_eq!(
            RenderMetadata::merged(&[ab.clone(), a.clone()]),
            Err(MetadataMismatch::RepeatedSeed { seed: 1 })
        );
        let other_scene = RenderMetadata {
            scene: "veach".to_owned(),
            seed: 9,
            ..a.clone()
        };
        let err = RenderMetadata::merged(&[a, other_scene]).unwrap_err();
        assert!(matches!(
            err,
            MetadataMismatch::Differs {
                index: 1,
                field: "scene",
                ..
            }
        ));
        assert_eq!(RenderMetadata::merged(&[]), Err(MetadataMismatch::NoParts));
    }

    #[test]
    fn same_render_ignores_seed_and_spp_only() {
        let a = metadata();
        let mut b = a.clone();
        b.seed = 3;
        b.spp = 1;
        assert!(a.is_same_render_as(&b));
        b.strategy.push('x');
        assert!(!a.is_same_render_as(&b));
        assert_eq!(a.extra_value("merged_seeds"), Some("1,2,3"));
        assert_eq!(a.extra_value("nope"), None);
    }
}
