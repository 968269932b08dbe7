//! Errors for invalid parameters and unreadable soil files.

use std::path::PathBuf;

/// A parameter outside its physically meaningful range (or NaN).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{owner}: field `{field}` = {value} is outside the allowed range {allowed}")]
pub struct ParamError {
    /// What the field belongs to, e.g. `soil 'dry-sand'` or `track geometry`.
    pub owner: String,
    /// The field name as it is spelt in files and on the command line.
    pub field: &'static str,
    /// The rejected value.
    pub value: f64,
    /// The allowed range, human readable with units.
    pub allowed: String,
}

/// Any failure of the terrain crate.
#[derive(Debug, thiserror::Error)]
pub enum TerrainError {
    /// A parameter is out of range.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// A soil or terrain file could not be read.
    #[error("{path}: cannot read file: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A soil file is not valid TOML for a soil (unknown key, wrong type, bad value).
    #[error("{path}: {message}")]
    Parse {
        /// The file (or `<built-in NAME>` for embedded presets).
        path: PathBuf,
        /// The parser's message, which names the key and line.
        message: String,
    },
    /// A soil name that is neither a preset nor a file.
    #[error("unknown soil `{0}`: give a preset name ({presets}) or a path to a .toml file", presets = crate::soil::PRESET_NAMES.join(", "))]
    UnknownSoil(String),
    /// A numerical solve failed.
    #[error("numerical solve failed: {0}")]
    Solver(String),
}

/// Checks `lo <= value <= hi` (false for NaN) and builds the error otherwise.
pub fn check_range(
    owner: &str,
    field: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
    unit: &str,
) -> Result<f64, ParamError> {
    if value >= lo && value <= hi {
        Ok(value)
    } else {
        Err(ParamError {
            owner: owner.to_string(),
            field,
            value,
            allowed: format!("{lo} ..= {hi} {unit}").trim_end().to_string(),
        })
    }
}

/// Reads a text file, naming it in the error.
pub fn read_text(path: &std::path::Path) -> Result<String, TerrainError> {
    std::fs::read_to_string(path).map_err(|source| TerrainError::Io {
        path: path.to_path_buf(),
        source,
    })
}
