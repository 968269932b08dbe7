//! The dead-load rig of the DEM patch: a belt carrying a fixed load, free to sink, driven at
//! a set slip, as the vehicle model drives a track's ground run.
//!
//! The belt has the shoe rig's vertical degree of freedom (mass W/g under a dead load W, no
//! pitch or roll; semi-implicit Euler at the vehicle step) and is carried forward at
//! v = (1 − i)·u with its surface running backward at u, so the slip is i = 1 − v/u (Wong,
//! *Theory of Ground Vehicles*, §2.4). It rests for `settle_s` (lowered onto the sand by
//! its own weight), then moves.

use std::time::Instant;

use serde::Serialize;

use super::patch::{BeltState, DemPatch};
use crate::dem::engine::timing::StepTimes;
use crate::dem::{Rot3, V3};
use crate::error::{ParamError, check_range};

/// The rig's load, speeds and timeline, SI units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DeadLoadRig {
    /// Dead load W, N.
    pub load_n: f64,
    /// Belt speed u once moving, m/s.
    pub belt_speed_m_s: f64,
    /// Slip i, dimensionless (forward speed (1 − i)·u).
    pub slip: f64,
    /// Rest before moving, s.
    pub settle_s: f64,
    /// Travel after the rest, s.
    pub travel_s: f64,
    /// Averaging window at the end of the travel, s.
    pub window_s: f64,
    /// Vehicle step, s.
    pub dt_s: f64,
}

/// What a rig run measured: means over the window unless said otherwise, SI units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RigRun {
    /// Net tractive force (along the belt's forward axis), N.
    pub tractive_n: f64,
    /// Vertical force of the sand on the belt, N (equals the load when it is carried).
    pub vertical_n: f64,
    /// Sinkage of the belt surface below the undisturbed sand surface at the end, m.
    pub sinkage_m: f64,
    /// The belt's centre at the end, m (world).
    pub end_m: [f64; 3],
    /// Sinkage rate over the window (end minus start over the window), m/s.
    pub sinkage_rate_m_s: f64,
    /// Particles at the start and at the end.
    pub particles: (usize, usize),
    /// Particles added and removed by recycling.
    pub recycled: (usize, usize),
    /// DEM sub-steps per vehicle step (the last step's).
    pub substeps: usize,
    /// Wall clock of the stepping (fills excluded), s.
    pub wall_s: f64,
    /// Simulated time stepped, s.
    pub sim_s: f64,
    /// Wall clock of the recycling (appending slabs, dropping sand behind), s.
    pub recycle_s: f64,
    /// Wall clock of each phase of the DEM steps of the run.
    pub step_times: StepTimes,
}

impl RigRun {
    /// Wall clock per simulated second, s/s.
    pub fn wall_s_per_sim_s(&self) -> f64 {
        self.wall_s / self.sim_s
    }
}

impl DeadLoadRig {
    /// Checks every field; the error names it and its allowed range.
    pub fn validate(&self) -> Result<(), ParamError> {
        let o = "DEM patch rig";
        check_range(o, "load_n", self.load_n, 1.0, 1e6, "N")?;
        check_range(o, "belt_speed_m_s", self.belt_speed_m_s, 0.0, 20.0, "m/s")?;
        check_range(o, "slip", self.slip, -1.0, 0.99, "")?;
        check_range(o, "settle_s", self.settle_s, 0.0, 100.0, "s")?;
        check_range(o, "travel_s", self.travel_s, 0.0, 1e4, "s")?;
        check_range(
            o,
            "window_s",
            self.window_s,
            self.dt_s,
            self.travel_s.max(self.dt_s),
            "s (one step up to the travel)",
        )?;
        check_range(o, "dt_s", self.dt_s, 1e-5, 0.1, "s")?;
        Ok(())
    }

    /// Runs the rig on `patch` (its belt starting at rest at `start`, world, m, heading +x).
    pub fn run(&self, patch: &mut DemPatch, start: V3) -> Result<RigRun, ParamError> {
        self.validate()?;
        let begin = patch.world().particles.len();
        let mass = self.load_n / crate::GRAVITY;
        let mut state = BeltState {
            centre: start,
            rotation: Rot3::IDENTITY,
            velocity: V3::ZERO,
            angular_velocity: V3::ZERO,
            belt_speed_m_s: 0.0,
        };
        let dt = self.dt_s;
        let steps = ((self.settle_s + self.travel_s) / dt).round() as usize;
        let from = steps - ((self.window_s / dt).round() as usize).min(steps);
        let (mut fx, mut fz, mut n) = (0.0, 0.0, 0);
        let (mut sink_from, mut substeps) = (0.0, 0);
        let times_before = *patch.world().step_times();
        let recycle_before = patch.recycle_s();
        let t0 = Instant::now();
        for k in 0..steps {
            let moving = k as f64 * dt >= self.settle_s;
            let u = if moving { self.belt_speed_m_s } else { 0.0 };
            state.velocity.x = (1.0 - self.slip) * u;
            state.belt_speed_m_s = u;
            if k == from {
                sink_from = patch.surface_z() - state.centre.z;
            }
            let load = patch.step(&state, dt)?;
            substeps = load.substeps;
            state.velocity.z += dt * (load.force_n[2] - self.load_n) / mass;
            state.centre += state.velocity * dt;
            if k >= from {
                fx += load.tractive_n;
                fz += load.force_n[2];
                n += 1;
            }
        }
        let wall_s = t0.elapsed().as_secs_f64();
        let sinkage_m = patch.surface_z() - state.centre.z;
        let window = n as f64 * dt;
        Ok(RigRun {
            tractive_n: fx / n.max(1) as f64,
            vertical_n: fz / n.max(1) as f64,
            sinkage_m,
            end_m: state.centre.to_array(),
            sinkage_rate_m_s: (sinkage_m - sink_from) / window.max(dt),
            particles: (begin, patch.world().particles.len()),
            recycled: patch.recycled(),
            substeps,
            wall_s,
            sim_s: steps as f64 * dt,
            recycle_s: patch.recycle_s() - recycle_before,
            step_times: patch.world().step_times().since(&times_before),
        })
    }
}
