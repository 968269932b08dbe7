//! `--rrd FILE` and `--mcap FILE`, shared by every command that simulates, and the report of
//! the files written.

use std::path::PathBuf;

use clap::Args;

use crate::error::Error;
use crate::record::Recordings;

/// Recording flags.
#[derive(Debug, Clone, Default, Args)]
pub struct RecordArgs {
    /// Write a Rerun recording here (open it with `rerun FILE.rrd`).
    #[arg(long, value_name = "FILE.rrd")]
    pub rrd: Option<PathBuf>,
    /// Write a Foxglove MCAP recording here (open it in Foxglove).
    #[arg(long, value_name = "FILE.mcap")]
    pub mcap: Option<PathBuf>,
}

impl RecordArgs {
    /// The recordings the flags ask for.
    pub fn recordings(&self) -> Recordings {
        Recordings {
            rrd: self.rrd.clone(),
            mcap: self.mcap.clone(),
        }
    }
}

/// Prints where the files of finished recordings are.
pub fn print_written(files: &[PathBuf]) -> Result<(), Error> {
    for f in files {
        crate::say!("wrote recording {}", f.display());
    }
    Ok(())
}
