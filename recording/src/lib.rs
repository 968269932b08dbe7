//! Recording sinks for the UATV simulation: Rerun (`.rrd`, and live to a viewer) and Foxglove
//! MCAP (`.mcap`, and live over WebSocket), to any of their [`Targets`].
//!
//! Both implement the simulation's [`sim::Observer`] through [`Recorders`], so the physics
//! does not depend on them and runs the same without them; with neither file requested a
//! [`Recorders`] asks for no scene and does nothing per step. Rates ([`Rates`]) keep files
//! small: the physics steps at 250 Hz, the recording samples it. A [`Recorders`] also ends a
//! run cleanly on Ctrl-C ([`interrupt`]), so the files it holds are closed valid.

pub mod columns;
pub mod dem_sink;
pub mod foxglove;
pub mod foxglove_client;
pub mod foxglove_live;
pub mod interrupt;
pub mod mcap_sink;
pub mod mcap_thread;
pub mod recover;
pub mod rerun_live;
pub mod rerun_sink;
pub mod terrain_mesh;

use std::path::{Path, PathBuf};

use sim::observer::{Observer, Sample};
use sim::scene::Scene;
use vehicle_models::Vehicle;

pub use mcap_sink::McapSink;
pub use rerun_live::{LiveLog, LiveReport, RerunLive};
pub use rerun_sink::RerunSink;

/// Where a run's recordings go: files, live viewers, any of them or none.
#[derive(Debug, Clone, Default)]
pub struct Targets {
    /// The Rerun `.rrd` file.
    pub rrd: Option<PathBuf>,
    /// The live Rerun viewer.
    pub rerun_live: Option<RerunLive>,
    /// The Foxglove `.mcap` file.
    pub mcap: Option<PathBuf>,
    /// The live Foxglove WebSocket server's `HOST:PORT`.
    pub foxglove: Option<String>,
    /// Where the live streams report when they close.
    pub log: LiveLog,
}

impl Targets {
    /// Files only: `rrd` and `mcap` as given, no live stream.
    pub fn files(rrd: Option<&Path>, mcap: Option<&Path>) -> Self {
        Self {
            rrd: rrd.map(Path::to_path_buf),
            mcap: mcap.map(Path::to_path_buf),
            ..Self::default()
        }
    }

    /// Whether anything Rerun is asked for (a file or a viewer).
    pub fn rerun(&self) -> bool {
        self.rrd.is_some() || self.rerun_live.is_some()
    }

    /// Whether anything Foxglove is asked for (a file or a server).
    pub fn foxglove_any(&self) -> bool {
        self.mcap.is_some() || self.foxglove.is_some()
    }
}

/// Gives a temporary file (created owner-only) the usual rw-r--r-- of an output file, before
/// it is renamed into place.
pub fn make_readable(file: &std::fs::File) -> std::io::Result<()> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        file.set_permissions(std::fs::Permissions::from_mode(0o644))?;
    }
    #[cfg(not(unix))]
    let _ = file;
    Ok(())
}

/// A recording that could not be written.
#[derive(Debug, thiserror::Error)]
pub enum RecordingError {
    /// The file could not be created.
    #[error("cannot create recording {path}: {message}")]
    Open {
        /// The file.
        path: PathBuf,
        /// Why.
        message: String,
    },
    /// Writing failed part-way.
    #[error("cannot write recording {path}: {message}")]
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        message: String,
    },
    /// The last data could not be flushed to disk.
    #[error("cannot flush recording {path}: {message}")]
    Flush {
        /// The file.
        path: PathBuf,
        /// Why.
        message: String,
    },
}

impl RecordingError {
    fn open(path: &Path, e: impl std::fmt::Display) -> Self {
        Self::Open {
            path: path.to_path_buf(),
            message: e.to_string(),
        }
    }

    fn write(path: &Path, e: impl std::fmt::Display) -> Self {
        Self::Write {
            path: path.to_path_buf(),
            message: e.to_string(),
        }
    }
}

/// How often each kind of data is recorded, Hz of simulated time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rates {
    /// Body poses, contact force arrows and the load.
    pub scene_hz: f64,
    /// Scalar time series (forces, speed, per-track slip, sinkage, torque, power).
    pub series_hz: f64,
    /// Re-meshing of rutted terrain tiles near the tracks.
    pub terrain_hz: f64,
    /// Body poses, arrows and the load in the MCAP file.
    pub mcap_scene_hz: f64,
    /// Vehicle and track state messages in the MCAP file.
    pub mcap_series_hz: f64,
    /// DEM patch particles (and the terrain cut out under them), both files.
    pub particles_hz: f64,
}

impl Default for Rates {
    /// Rerun: 25 Hz scenes (smooth playback), 50 Hz series (resolves the ~5 Hz pitch and
    /// tow-line dynamics); 1 Hz ruts (a track advances ~1 m per second). MCAP: 10 Hz scenes
    /// and 25 Hz state, because its JSON messages are bulkier than Rerun's Arrow columns
    /// (2.1 against 5.3 MB per simulated minute at these rates). DEM particles at 5 Hz: a
    /// patch of 4.5 k particles is about 90 kB a frame in the `.rrd`, 2.2 MB per simulated
    /// second at the scene rate.
    fn default() -> Self {
        Self {
            scene_hz: 25.0,
            series_hz: 50.0,
            terrain_hz: 1.0,
            mcap_scene_hz: 10.0,
            mcap_series_hz: 25.0,
            particles_hz: 5.0,
        }
    }
}

/// A fixed-rate schedule on simulated time.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Every {
    period_s: f64,
    next_s: f64,
}

impl Every {
    fn new(hz: f64) -> Self {
        Self {
            period_s: if hz > 0.0 { 1.0 / hz } else { f64::INFINITY },
            next_s: 0.0,
        }
    }

    /// When the next event is due, s.
    fn next_s(&self) -> f64 {
        self.next_s
    }

    /// True once `t` reaches the next due time, which then advances by whole periods past `t`
    /// (so the schedule does not drift with the step size).
    fn due(&mut self, t: f64) -> bool {
        // Half a microsecond of slack absorbs the rounding of t = k·dt.
        if t + 5e-7 < self.next_s {
            return false;
        }
        while self.next_s <= t + 5e-7 {
            self.next_s += self.period_s;
        }
        true
    }
}

/// The files a run records to: either, both or none.
#[derive(Default)]
pub struct Recorders {
    rerun: Option<RerunSink>,
    mcap: Option<McapSink>,
}

impl Recorders {
    /// Opens the requested recordings of `vehicle` called `title`.
    pub fn open(
        targets: &Targets,
        vehicle: &Vehicle,
        title: &str,
        rates: Rates,
    ) -> Result<Self, RecordingError> {
        let rerun = targets
            .rerun()
            .then(|| {
                RerunSink::create(
                    targets.rrd.as_deref(),
                    targets.rerun_live.as_ref(),
                    &targets.log,
                    vehicle,
                    title,
                    rates,
                )
            })
            .transpose()?;
        let mcap = targets
            .foxglove_any()
            .then(|| McapSink::create(targets, vehicle, rates))
            .transpose()?;
        Ok(Self { rerun, mcap })
    }

    /// True when no file is being recorded.
    pub fn is_empty(&self) -> bool {
        self.rerun.is_none() && self.mcap.is_none()
    }

    /// Closes every file and stream (flushing what is buffered), returning the paths written
    /// (live streams report to the [`Targets`]' log); every one is closed even when one fails,
    /// and the first failure is returned.
    pub fn finish(self) -> Result<Vec<PathBuf>, RecordingError> {
        let results = [
            self.rerun.map(RerunSink::finish),
            self.mcap.map(McapSink::finish),
        ];
        let closed: Vec<Option<PathBuf>> =
            results.into_iter().flatten().collect::<Result<_, _>>()?;
        Ok(closed.into_iter().flatten().collect())
    }
}

impl Observer for Recorders {
    fn record(&mut self, sample: &Sample) {
        if let Some(r) = &mut self.rerun {
            r.record(sample);
        }
        if let Some(m) = &mut self.mcap {
            m.record(sample);
        }
    }

    fn scene_due(&self) -> Option<f64> {
        let r = self.rerun.as_ref().map(RerunSink::scene_due);
        let m = self.mcap.as_ref().map(McapSink::scene_due);
        match (r, m) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }

    fn record_scene(&mut self, scene: &Scene<'_>) {
        if let Some(r) = &mut self.rerun {
            r.record_scene(scene);
        }
        if let Some(m) = &mut self.mcap {
            m.record_scene(scene);
        }
    }

    fn event(&mut self, time_s: f64, text: &str) {
        if let Some(r) = &mut self.rerun {
            r.event(time_s, text);
        }
        if let Some(m) = &mut self.mcap {
            m.event(time_s, text);
        }
    }

    /// Stops the run on Ctrl-C ([`interrupt::install`]), with or without files to close.
    fn stop_requested(&self) -> Option<String> {
        interrupt::requested().then(|| "interrupted (Ctrl-C)".to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn schedule_fires_once_per_period_without_drift() {
        let mut e = Every::new(25.0);
        let fired = (1..=2500).filter(|k| e.due(f64::from(*k) * 0.004)).count();
        // The first sample (t = 4 ms), then every 40 ms mark up to 10 s.
        assert_eq!(fired, 251);
        let mut never = Every::new(0.0);
        assert!(never.due(0.0));
        assert!(!never.due(1e9));
    }
}
