//! Image output: atomic file writes, linear f32 EXR with render metadata, and 8-bit sRGB PNG.
//!
//! - [`atomic`]: write to a temporary file beside the target, fsync, rename;
//! - [`exr`]: linear RGB f32 OpenEXR, optional variance and sample-count channels, and the
//!   [`RenderMetadata`](exr::RenderMetadata) that resume and merge need;
//! - [`png`]: 8-bit sRGB PNG after exposure and clamping;
//! - [`RgbImage`]: the plain linear RGB image that is read, written and compared.

pub mod atomic;
pub mod exr;
pub mod png;
mod rgb_image;

pub use rgb_image::RgbImage;

use std::path::PathBuf;

/// Why reading or writing an image file failed. Every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The operating system refused an operation on the file.
    #[error("cannot {action} {}: {source}", path.display())]
    Io {
        /// The file (or, for the temporary file, the directory) concerned.
        path: PathBuf,
        /// What was being done, e.g. "create a temporary file beside", "read".
        action: &'static str,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The file could not be decoded as OpenEXR (not an EXR, truncated, corrupt).
    #[error("{}: not a readable OpenEXR file: {reason}", path.display())]
    NotExr {
        /// The file.
        path: PathBuf,
        /// The decoder's complaint.
        reason: String,
    },
    /// The EXR decodes but holds no layer with R, G and B channels.
    #[error("{}: no layer with R, G and B channels (channels found: {found})", path.display())]
    MissingChannels {
        /// The file.
        path: PathBuf,
        /// The channel names present, comma-separated.
        found: String,
    },
    /// The image is empty or larger than Radiant accepts.
    #[error("{}: image size {width}×{height} is {reason}", path.display())]
    BadSize {
        /// The file.
        path: PathBuf,
        /// Width claimed by the file or given by the caller.
        width: u64,
        /// Height claimed by the file or given by the caller.
        height: u64,
        /// What is wrong with it, e.g. "empty", "larger than 2^25 pixels".
        reason: String,
    },
    /// The file is well-formed but its content is not what Radiant needs (malformed metadata,
    /// subsampled channels, missing statistics channels, pixel data of the wrong length).
    #[error("{}: {reason}", path.display())]
    Invalid {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// The encoder failed while writing (nothing is left at the target path).
    #[error("{}: cannot encode: {reason}", path.display())]
    Encode {
        /// The file.
        path: PathBuf,
        /// The encoder's complaint.
        reason: String,
    },
}
