//! Scene errors: every one names the file, the line or key, and what is wrong.

use std::fmt;
use std::path::PathBuf;

/// Where in a file an error is.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Location {
    /// The whole file (it is missing, unreadable, or the problem spans it).
    File,
    /// A 1-based line number.
    Line(usize),
    /// A dotted key path, as in `materials.light.emission`.
    Key(String),
}

/// A scene that cannot be loaded or built.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SceneError {
    /// The file the problem is in.
    pub file: PathBuf,
    /// Where in that file.
    pub location: Location,
    /// What is wrong, for a person to read.
    pub message: String,
}

impl SceneError {
    /// An error about the whole of `file`.
    pub fn file(file: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        Self {
            file: file.into(),
            location: Location::File,
            message: message.into(),
        }
    }

    /// An error at `line` (1-based) of `file`.
    pub fn line(file: impl Into<PathBuf>, line: usize, message: impl Into<String>) -> Self {
        Self {
            file: file.into(),
            location: Location::Line(line),
            message: message.into(),
        }
    }

    /// An error at the dotted `key` of `file`.
    pub fn key(
        file: impl Into<PathBuf>,
        key: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        Self {
            file: file.into(),
            location: Location::Key(key.into()),
            message: message.into(),
        }
    }
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let file = self.file.display();
        match &self.location {
            Location::File => write!(f, "{file}: {}", self.message),
            Location::Line(line) => write!(f, "{file}:{line}: {}", self.message),
            Location::Key(key) => write!(f, "{file}: key `{key}`: {}", self.message),
        }
    }
}

impl std::error::Error for SceneError {}
