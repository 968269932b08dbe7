//! The recordings a simulating run writes (a Rerun `.rrd` and a Foxglove `.mcap`): their files,
//! checked before anything runs, and opened and closed around each run.

use std::path::{Path, PathBuf};

use recording::dem_sink::DemRecorders;
use recording::{Rates, Recorders, Targets};
use vehicle_models::Vehicle;

use crate::error::Error;

/// Which recordings to write and stream (the `--rrd`, `--mcap`, `--spawn`, `--connect` and
/// `--foxglove` flags): the targets as asked, before each run's file names are derived from them.
#[derive(Debug, Clone, Default)]
pub struct Recordings {
    /// The files and live streams asked for; a command that records several runs writes each
    /// to its own file named from these (see [`run_path`]).
    pub asked: Targets,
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
    let run = crate::output::file_part(run);
    let name = match path.extension() {
        Some(ext) => format!("{stem}.{run}.{}", ext.to_string_lossy()),
        None => format!("{stem}.{run}"),
    };
    path.with_file_name(name)
}

impl Recordings {
    /// Opens the requested files for one run of `vehicle` called `title`; `run` names the run
    /// when a command records several (see [`run_path`]). Also arms Ctrl-C, so an interrupted
    /// run ends cleanly with its files closed.
    pub fn open(
        &self,
        run: Option<&str>,
        vehicle: &Vehicle,
        title: &str,
    ) -> Result<Recorders, Error> {
        let targets = self.targets(run)?;
        Recorders::open(&targets, vehicle, title, Rates::default())
            // Opening is before anything runs: a file that cannot be created (or a server
            // port taken) is bad output.
            .map_err(Error::RecordingPath)
    }

    /// The files of run `run` (see [`run_path`]), their folders created, and the live streams;
    /// also arms Ctrl-C.
    fn targets(&self, run: Option<&str>) -> Result<Targets, Error> {
        recording::interrupt::install();
        self.check()?;
        let rrd = self.asked.rrd.as_deref().map(|p| run_path(p, run));
        let mcap = self.asked.mcap.as_deref().map(|p| run_path(p, run));
        if let (Some(r), Some(m)) = (&rrd, &mcap) {
            crate::output::check_distinct(&[("--rrd", r), ("--mcap", m)])?;
        }
        for (flag, p) in [("--rrd", &rrd), ("--mcap", &mcap)] {
            if let Some(dir) = p
                .as_deref()
                .and_then(Path::parent)
                .filter(|d| !d.as_os_str().is_empty())
            {
                crate::output::prepare_dir(flag, dir)?;
            }
        }
        Ok(Targets {
            rrd,
            mcap,
            ..self.asked.clone()
        })
    }

    /// Refuses recordings that cannot be files before anything runs: a folder, or both flags
    /// naming one file.
    pub fn check(&self) -> Result<(), Error> {
        let asked = &self.asked;
        for (flag, p) in [("--rrd", &asked.rrd), ("--mcap", &asked.mcap)] {
            if let Some(p) = p.as_deref().filter(|p| p.is_dir()) {
                return Err(Error::Usage(format!(
                    "{flag} {}: is a folder; give a file",
                    p.display()
                )));
            }
        }
        if let (Some(r), Some(m)) = (&asked.rrd, &asked.mcap) {
            crate::output::check_distinct(&[("--rrd", r), ("--mcap", m)])?;
        }
        Ok(())
    }

    /// Whether any file or live stream is asked for.
    pub fn any(&self) -> bool {
        self.asked.rerun() || self.asked.foxglove_any()
    }

    /// Opens the requested files for one soil-bin drag test called `title` (`run` as in
    /// [`Self::open`]) in a bin of `bin_m` (length, width, depth, m) with `shoe`'s boxes.
    pub fn open_dem(
        &self,
        run: Option<&str>,
        title: &str,
        bin_m: [f64; 3],
        shoe: &[terrain::dem::Shape],
    ) -> Result<DemRecorders, Error> {
        let targets = self.targets(run)?;
        DemRecorders::open(&targets, title, bin_m, shoe, Rates::default())
            // Opening is before anything runs: a file that cannot be created is a bad output path.
            .map_err(Error::RecordingPath)
    }
}

/// Closes `recorders`; returns the files written.
pub fn finish(recorders: Recorders) -> Result<Vec<PathBuf>, Error> {
    recorders.finish().map_err(Error::Recording)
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
