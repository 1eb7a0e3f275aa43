//! Errors of loading and saving ([`LoadError`]).

use std::path::PathBuf;

use strahl_scene::SceneError;
use thiserror::Error;

/// A scene or image file that could not be loaded or saved.
///
/// The variants are arranged by who is at fault (as in the `image` crate): the environment
/// (the file cannot be read or written), the file (it is malformed or says something invalid),
/// or strahl (it does not support what the file uses). Every message names the file, and where
/// it can the table or object and the key.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum LoadError {
    /// The file could not be read or written (missing, unreadable, a directory, …).
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// The file is not well-formed (TOML, OBJ, MTL or glTF syntax; truncated data).
    #[error("{}: {message}", path.display())]
    Syntax {
        /// The file.
        path: PathBuf,
        /// What is wrong, with a line or offset where the parser gives one.
        message: String,
    },
    /// The file is well-formed but a value is wrong: an unknown key, a wrong type, a missing
    /// key, a NaN or infinite number, a coefficient out of range.
    #[error("{}: [{table}] {key}: {message}", path.display())]
    Invalid {
        /// The file.
        path: PathBuf,
        /// The table (or object) the key is in, e.g. `material.white` or `object "floor"`.
        table: String,
        /// The key.
        key: String,
        /// What is wrong with it.
        message: String,
    },
    /// The file describes a scene that fails validation (see [`SceneError`]).
    #[error("{}: {source}", path.display())]
    Scene {
        /// The file.
        path: PathBuf,
        /// What is wrong with the scene.
        source: SceneError,
    },
    /// The file uses something strahl does not support.
    #[error("{}: unsupported: {what}", path.display())]
    Unsupported {
        /// The file.
        path: PathBuf,
        /// What.
        what: String,
    },
    /// A size beyond the limits (a file, a mesh or an image too large to be sane).
    #[error("{}: {what} = {value} exceeds the limit {limit}", path.display())]
    Limits {
        /// The file.
        path: PathBuf,
        /// What is too large.
        what: String,
        /// Its size.
        value: u64,
        /// The limit.
        limit: u64,
    },
}

impl LoadError {
    /// The file the error is about.
    #[must_use]
    pub fn path(&self) -> &std::path::Path {
        match self {
            Self::Io { path, .. }
            | Self::Syntax { path, .. }
            | Self::Invalid { path, .. }
            | Self::Scene { path, .. }
            | Self::Unsupported { path, .. }
            | Self::Limits { path, .. } => path,
        }
    }
}

/// The largest scene or mesh file read (1 GiB): beyond it a path is taken to point at
/// something that is not a scene.
pub const MAX_FILE_BYTES: u64 = 1 << 30;

/// Reads a whole file, with the size limit and the path in the error.
///
/// Only regular files are read: a directory, a device (`/dev/zero`, `/dev/random`), a FIFO or
/// a socket is an [`LoadError::Io`] error (`InvalidInput`), so that no path can make a loader
/// hang or read without end. A file over [`MAX_FILE_BYTES`] is a [`LoadError::Limits`] error;
/// the read itself is bounded too (a file that grows while it is read cannot exceed the limit).
pub(crate) fn read_file(path: &std::path::Path) -> Result<Vec<u8>, LoadError> {
    use std::io::Read;
    let io = |source| LoadError::Io {
        path: path.to_path_buf(),
        source,
    };
    let invalid = |what: &str| LoadError::Io {
        path: path.to_path_buf(),
        source: std::io::Error::new(std::io::ErrorKind::InvalidInput, what.to_string()),
    };
    let too_large = |value: u64| LoadError::Limits {
        path: path.to_path_buf(),
        what: "file size".into(),
        value,
        limit: MAX_FILE_BYTES,
    };
    let meta = std::fs::metadata(path).map_err(io)?;
    if meta.is_dir() {
        return Err(invalid("is a directory, not a file"));
    }
    if !meta.is_file() {
        return Err(invalid("is not a regular file (a device, FIFO or socket)"));
    }
    if meta.len() > MAX_FILE_BYTES {
        return Err(too_large(meta.len()));
    }
    let file = std::fs::File::open(path).map_err(io)?;
    let mut bytes = Vec::with_capacity(usize::try_from(meta.len()).unwrap_or(0));
    file.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(too_large(bytes.len() as u64));
    }
    Ok(bytes)
}
