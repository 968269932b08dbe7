//! `--rrd FILE` and `--mcap FILE`, shared by every command that simulates.

use std::path::{Path, PathBuf};

use clap::Args;
use recording::{Rates, Recorders};
use vehicle_models::Vehicle;

use crate::error::CliError;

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

/// `tow.rrd` with run `pre` → `tow.pre.rrd` (commands that simulate several runs write one
/// file per run).
pub fn run_path(path: &Path, run: Option<&str>) -> PathBuf {
    let Some(run) = run else {
        return path.to_path_buf();
    };
    let stem = path
        .file_stem()
        .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
    let name = match path.extension() {
        Some(ext) => format!("{stem}.{run}.{}", ext.to_string_lossy()),
        None => format!("{stem}.{run}"),
    };
    path.with_file_name(name)
}

impl RecordArgs {
    /// Opens the requested files for one run of `vehicle` called `title`; `run` names the run
    /// when a command records several (see [`run_path`]). Also arms Ctrl-C, so an interrupted
    /// run ends cleanly with its files closed.
    pub fn open(
        &self,
        run: Option<&str>,
        vehicle: &Vehicle,
        title: &str,
    ) -> Result<Recorders, CliError> {
        recording::interrupt::install();
        let rrd = self.rrd.as_deref().map(|p| run_path(p, run));
        let mcap = self.mcap.as_deref().map(|p| run_path(p, run));
        for p in rrd.iter().chain(&mcap) {
            if let Some(dir) = p.parent().filter(|d| !d.as_os_str().is_empty()) {
                crate::commands::create_dir(dir)?;
            }
        }
        Recorders::open(
            rrd.as_deref(),
            mcap.as_deref(),
            vehicle,
            title,
            Rates::default(),
        )
        .map_err(|e| CliError::Recording(e.to_string()))
    }
}

/// Closes `recorders` and prints where the files are.
pub fn finish(recorders: Recorders) -> Result<(), CliError> {
    let files = recorders
        .finish()
        .map_err(|e| CliError::Recording(e.to_string()))?;
    for f in files {
        println!("wrote recording {}", f.display());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn several_runs_get_one_file_each() {
        let p = Path::new("out/tow.rrd");
        assert_eq!(run_path(p, None), PathBuf::from("out/tow.rrd"));
        assert_eq!(run_path(p, Some("pre")), PathBuf::from("out/tow.pre.rrd"));
        assert_eq!(
            run_path(Path::new("x"), Some("post")),
            PathBuf::from("x.post")
        );
    }
}
