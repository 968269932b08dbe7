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
    /// A simulation stopped before its end: it diverged, or was interrupted (`SimError::Stopped`).
    /// The results up to the stop are kept in `kept`.
    #[error("{}: run stopped: {source}; partial results kept in {}", path.display(), kept.display())]
    Simulation {
        /// The mission file.
        path: PathBuf,
        /// Why the run stopped.
        source: sim::SimError,
        /// The folder holding the partial results.
        kept: PathBuf,
    },
    /// A mission that ran to its end without reaching its goal (stalled, timed out), refused
    /// as a failure by `--fail-on-stall`.
    #[error("{0}")]
    MissionFailed(String),
    /// Some cases of a sweep failed, or it was interrupted; what finished is written.
    #[error("{0}")]
    Incomplete(String),
    /// Standard output was closed by its reader (`uatv … | head`): the command ends quietly.
    #[error("standard output closed")]
    BrokenPipe,
    /// Plot rendering failed.
    #[error("plot {path}: {message}")]
    Plot {
        /// The image file.
        path: PathBuf,
        /// The backend's message.
        message: String,
    },
}

/// Exit statuses of `uatv` (documented in `uatv --help` and the README).
pub mod exit {
    /// The command did what was asked.
    pub const SUCCESS: u8 = 0;
    /// A simulation diverged, a mission failed with `--fail-on-stall`, a sweep had failed
    /// cases, or an output could not be written during the run.
    pub const FAILURE: u8 = 1;
    /// Bad input: a file, field, flag or output path refused before anything ran.
    pub const BAD_INPUT: u8 = 2;
    /// Interrupted by SIGINT or SIGTERM; what ran is written and closed (128 + SIGINT).
    pub const INTERRUPTED: u8 = 130;
    /// Standard output closed by its reader (128 + SIGPIPE, as a shell reports a SIGPIPE death).
    pub const BROKEN_PIPE: u8 = 141;
}

impl CliError {
    /// The exit status this error ends `uatv` with (see [`exit`]).
    pub fn exit_status(&self) -> u8 {
        match self {
            Self::Terrain(_)
            | Self::Param(_)
            | Self::Io { .. }
            | Self::Input { .. }
            | Self::Usage(_) => exit::BAD_INPUT,
            Self::Simulation {
                source: sim::SimError::Stopped { .. },
                ..
            } => exit::INTERRUPTED,
            Self::Incomplete(_) if recording::interrupt::requested() => exit::INTERRUPTED,
            Self::BrokenPipe => exit::BROKEN_PIPE,
            Self::Simulation { .. }
            | Self::MissionFailed(_)
            | Self::Incomplete(_)
            | Self::Recording(_)
            | Self::Plot { .. } => exit::FAILURE,
        }
    }

    /// A failed write to standard output: [`Self::BrokenPipe`] when the reader has gone.
    pub fn stdout(e: std::io::Error) -> Self {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            Self::BrokenPipe
        } else {
            Self::io("<standard output>", e)
        }
    }

    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Self::Io {
            path: path.into(),
            source,
        }
    }
}
