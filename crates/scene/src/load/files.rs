//! Where a loader reads files from: the disk, or memory (for fuzzing and tests).

use std::collections::HashMap;
use std::io;
use std::path::{Path, PathBuf};

/// The largest file a loader reads (1 GiB): larger inputs are refused rather than exhausting
/// memory.
pub const MAX_FILE_BYTES: u64 = 1 << 30;

/// A source of file contents by path.
pub trait FileSource {
    /// The bytes of the file at `path`.
    fn read(&self, path: &Path) -> io::Result<Vec<u8>>;
}

/// Files on disk.
#[derive(Clone, Copy, Debug, Default)]
pub struct DiskFiles;

impl FileSource for DiskFiles {
    fn read(&self, path: &Path) -> io::Result<Vec<u8>> {
        let size = std::fs::metadata(path)?.len();
        if size > MAX_FILE_BYTES {
            return Err(io::Error::new(
                io::ErrorKind::InvalidData,
                format!("{size} bytes is over the {MAX_FILE_BYTES}-byte limit"),
            ));
        }
        std::fs::read(path)
    }
}

/// Files held in memory, by path.
#[derive(Clone, Debug, Default)]
pub struct MemoryFiles {
    /// Contents by path.
    pub files: HashMap<PathBuf, Vec<u8>>,
}

impl MemoryFiles {
    /// Add (or replace) a file.
    pub fn insert(&mut self, path: impl Into<PathBuf>, bytes: impl Into<Vec<u8>>) -> &mut Self {
        self.files.insert(path.into(), bytes.into());
        self
    }
}

impl FileSource for MemoryFiles {
    fn read(&self, path: &Path) -> io::Result<Vec<u8>> {
        self.files
            .get(path)
            .cloned()
            .ok_or_else(|| io::Error::new(io::ErrorKind::NotFound, "no such file"))
    }
}
