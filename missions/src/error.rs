//! The error type of the `uatv` commands.

use std::path::PathBuf;

/// Anything a `uatv` command can fail with; messages name the file and the field.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// Terramechanics parameters or soil files.
    #[error(transparent)]
    Terrain(#[from] terrain::TerrainError),
    /// An out-of-range parameter.
    #[error(transparent)]
    Param(#[from] terrain::ParamError),
    /// Reading or writing a file.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A malformed input file (unknown key, wrong type, bad value).
    #[error("{path}: {message}")]
    Input {
        /// The file.
        path: PathBuf,
        /// What is wrong, naming the key.
        message: String,
    },
    /// Invalid command-line usage not caught by the parser.
    #[error("{0}")]
    Usage(String),
    /// A recording (.rrd, .mcap) could not be written; the message names the file.
    #[error("{0}")]
    Recording(String),
    /// Plot rendering failed.
    #[error("plot {path}: {message}")]
    Plot {
        /// The image file.
        path: PathBuf,
        /// The backend's message.
        message: String,
    },
}

impl CliError {
    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Self::Io {
            path: path.into(),
            source,
        }
    }
}
