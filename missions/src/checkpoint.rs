//! `results.json` while a mission runs: written when the run starts and replaced by an atomic
//! rename every [`CHECKPOINT_S`] of simulated time, marked `"incomplete": true`, so a run
//! killed outright (SIGKILL, the OOM killer, a cluster's time limit) leaves its progress. The
//! finished run's results replace it.

use std::path::{Path, PathBuf};

use serde::Serialize;
use sim::observer::{Observer, Sample};

use crate::error::Error;

/// Simulated time between two checkpoints, s.
pub const CHECKPOINT_S: f64 = 0.5;

/// The vehicle's state in a checkpoint.
#[derive(Debug, Clone, Serialize)]
struct State {
    position_m: [f64; 3],
    velocity_m_s: [f64; 3],
    slip: [f64; 4],
    sinkage_m: [f64; 4],
    normal_n: [f64; 4],
    hitch_tension_n: f64,
}

/// What a checkpoint file holds.
#[derive(Debug, Clone, Serialize)]
struct Progress<'a> {
    incomplete: bool,
    status: &'static str,
    mission: &'a str,
    kind: &'a str,
    vehicle: &'a str,
    /// Runs begun (the drawbar-pull sweep and the grade climb simulate one run per slip or
    /// slope, each from t = 0).
    run: usize,
    /// Simulated time in the current run, s.
    time_s: f64,
    /// Simulated time over all runs, s.
    total_simulated_s: f64,
    /// Wall-clock time since the start, s.
    wall_s: f64,
    state: Option<State>,
    events: &'a [(f64, String)],
}

/// An observer that keeps `results.json` in `dir` up to date while the mission runs.
pub struct Checkpoint {
    path: PathBuf,
    mission: String,
    kind: String,
    vehicle: String,
    started: std::time::Instant,
    run: usize,
    run_start_total_s: f64,
    time_s: f64,
    next_s: f64,
    state: Option<State>,
    events: Vec<(f64, String)>,
    error: Option<Error>,
}

impl Checkpoint {
    /// Starts the checkpoints of mission `mission` (of `kind`) on `vehicle` in `dir`, writing
    /// the first at once.
    pub fn start(dir: &Path, mission: &str, kind: &str, vehicle: &str) -> Result<Self, Error> {
        let c = Self {
            path: dir.join("results.json"),
            mission: mission.into(),
            kind: kind.into(),
            vehicle: vehicle.into(),
            started: std::time::Instant::now(),
            run: 0,
            run_start_total_s: 0.0,
            time_s: 0.0,
            next_s: CHECKPOINT_S,
            state: None,
            events: Vec::new(),
            error: None,
        };
        c.write()?;
        Ok(c)
    }

    /// The first error writing a checkpoint, if any (the run goes on without checkpoints).
    pub fn into_error(self) -> Option<Error> {
        self.error
    }

    fn write(&self) -> Result<(), Error> {
        let progress = Progress {
            incomplete: true,
            status: "running",
            mission: &self.mission,
            kind: &self.kind,
            vehicle: &self.vehicle,
            run: self.run,
            time_s: self.time_s,
            total_simulated_s: self.run_start_total_s + self.time_s,
            wall_s: self.started.elapsed().as_secs_f64(),
            state: self.state.clone(),
            events: &self.events,
        };
        let json = serde_json::to_string_pretty(&progress)
            .map_err(|e| Error::serialize("results.json", e))?;
        crate::output::write_atomic(&self.path, &(json + "\n"))
    }
}

impl Observer for Checkpoint {
    fn record(&mut self, s: &Sample) {
        if self.run == 0 || s.time_s < self.time_s {
            // A new run starts from t = 0.
            self.run_start_total_s += self.time_s;
            self.run += 1;
            self.next_s = CHECKPOINT_S;
        }
        self.time_s = s.time_s;
        if s.time_s < self.next_s || self.error.is_some() {
            return;
        }
        self.next_s = s.time_s + CHECKPOINT_S;
        self.state = Some(State {
            position_m: s.position_m,
            velocity_m_s: s.velocity_m_s,
            slip: s.slips(),
            sinkage_m: s.tracks.map(|t| t.sinkage_m),
            normal_n: s.tracks.map(|t| t.normal_n),
            hitch_tension_n: s.hitch_tension_n,
        });
        self.error = self.write().err();
    }

    fn event(&mut self, time_s: f64, text: &str) {
        self.events.push((time_s, text.to_string()));
    }
}
