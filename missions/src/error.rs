//! The error type of the missions library: what a mission, calibration, fit, optimisation or
//! sweep can fail with. Messages name the file or flag and the field; the error a failure came
//! from is kept as the source. The command layer maps each to an exit status
//! (`commands::exit`).

use std::path::PathBuf;

/// Any error of another layer kept as a source.
pub type Source = Box<dyn std::error::Error + Send + Sync>;

/// Anything the missions library can fail with.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Terramechanics parameters or soil files.
    #[error(transparent)]
    Terrain(#[from] terrain::TerrainError),
    /// An out-of-range parameter.
    #[error(transparent)]
    Param(#[from] terrain::ParamError),
    /// A vehicle (URDF and sidecar) that cannot be read, naming the file and element.
    #[error(transparent)]
    Vehicle(#[from] vehicle_models::VehicleError),
    /// Reading or writing a file.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A file that is not valid TOML or does not match its schema (unknown key, wrong type).
    #[error("{path}: {source}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// The parser's error, naming the line and key.
        source: toml::de::Error,
    },
    /// A value of an input file outside its range (the error names the field and the range).
    #[error("{path}: {source}")]
    Value {
        /// The file.
        path: PathBuf,
        /// The range check that refused it.
        source: terrain::ParamError,
    },
    /// A malformed input file: a value out of range or inconsistent with another.
    #[error("{path}: {message}")]
    Input {
        /// The file.
        path: PathBuf,
        /// What is wrong, naming the key and the allowed range.
        message: String,
    },
    /// A field of an input file whose value another part refused (a soil, beach or vehicle
    /// file it names, a pipeline it describes).
    #[error("{path}: {field}: {source}")]
    Field {
        /// The file.
        path: PathBuf,
        /// The field, with its value where that helps.
        field: String,
        /// Why it was refused.
        source: Source,
    },
    /// A flag whose value another part refused (a soil, vehicle or calibration it names).
    #[error("{flag}: {source}")]
    Flag {
        /// The flag and its value (`--soil x`).
        flag: String,
        /// Why it was refused.
        source: Source,
    },
    /// A soil the vehicle would sink into beyond its belly, where the model does not apply.
    #[error(
        "{soil}: {source}: the vehicle would be immobilised (the hull's belly is {clearance_m:.3} m \
         above the belts), where the terramechanics model does not apply"
    )]
    Immobilised {
        /// The soil, with the file or flag that named it.
        soil: String,
        /// The hull's belly clearance above the belts, m.
        clearance_m: f64,
        /// The sinkage check that refused it.
        source: terrain::ParamError,
    },
    /// A request refused before anything ran (flags that do not go together, a count of zero).
    #[error("{0}")]
    Usage(String),
    /// A recording (.rrd, .mcap) that could not be created: a bad output path.
    #[error(transparent)]
    RecordingPath(recording::RecordingError),
    /// A recording that failed while it was written or closed.
    #[error(transparent)]
    Recording(recording::RecordingError),
    /// Results that could not be serialized (JSON, TOML).
    #[error("{what}: {source}")]
    Serialize {
        /// What was being written.
        what: String,
        /// The serializer's error.
        source: Source,
    },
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
    /// A simulated run inside a larger job (a Table 6 run, a design check, a benchmark) that
    /// stopped early.
    #[error("{run}: {source}")]
    Run {
        /// Which run.
        run: String,
        /// Why it stopped.
        source: sim::SimError,
    },
    /// A run that ended without the figure it was for (an unsteady window, a buried vehicle).
    #[error("{0}")]
    NoFigure(String),
    /// A mission that ran to its end without reaching its goal (stalled, timed out), refused
    /// as a failure by `--fail-on-stall`.
    #[error("{0}")]
    MissionFailed(String),
    /// Some cases of a sweep failed, or it was interrupted; what finished is written.
    #[error("{0}")]
    Incomplete(String),
    /// A fit that ended on parameters the model cannot evaluate.
    #[error("{0}")]
    Fit(String),
    /// Standard output was closed by its reader (`uatv … | head`): the command ends quietly.
    #[error("standard output closed")]
    BrokenPipe,
    /// Plot rendering failed.
    #[error("plot {path}: {message}")]
    Plot {
        /// The image file.
        path: PathBuf,
        /// The backend's message (its error types are generic over the backend).
        message: String,
    },
}

impl Error {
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

    /// `field` of the file at `path`, refused by `source`.
    pub fn field(
        path: impl Into<PathBuf>,
        field: impl Into<String>,
        source: impl Into<Source>,
    ) -> Self {
        Self::Field {
            path: path.into(),
            field: field.into(),
            source: source.into(),
        }
    }

    /// The flag (with its value) refused by `source`.
    pub fn flag(flag: impl Into<String>, source: impl Into<Source>) -> Self {
        Self::Flag {
            flag: flag.into(),
            source: source.into(),
        }
    }

    /// A value of the file at `path` refused by its range check.
    pub fn value(path: impl Into<PathBuf>, source: terrain::ParamError) -> Self {
        Self::Value {
            path: path.into(),
            source,
        }
    }

    /// `what` could not be serialized.
    pub fn serialize(what: impl Into<String>, source: impl Into<Source>) -> Self {
        Self::Serialize {
            what: what.into(),
            source: source.into(),
        }
    }
}
