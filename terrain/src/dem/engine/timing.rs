//! Wall-clock time of each phase of the world's steps, for profiling and the bench.

use std::time::Instant;

use serde::Serialize;

/// Wall-clock seconds spent in each phase of `DemWorld::step` since the world was made (or
/// the times were reset), and how many steps and neighbour-list builds that covers.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct StepTimes {
    /// Steps taken.
    pub steps: u64,
    /// Neighbour-list builds.
    pub rebuilds: u64,
    /// Opening half kick and drift, s.
    pub integrate_s: f64,
    /// Neighbour-list builds (cell grid, pairs, carried histories), s.
    pub rebuild_s: f64,
    /// Particle–particle contact forces, s.
    pub pairs_s: f64,
    /// Particle–surface candidates and contact forces, s.
    pub surfaces_s: f64,
    /// Per-particle force sums and the closing half kick, s.
    pub gather_s: f64,
}

impl StepTimes {
    /// The times from `earlier` (a copy taken before) to these.
    pub fn since(&self, earlier: &StepTimes) -> StepTimes {
        StepTimes {
            steps: self.steps - earlier.steps,
            rebuilds: self.rebuilds - earlier.rebuilds,
            integrate_s: self.integrate_s - earlier.integrate_s,
            rebuild_s: self.rebuild_s - earlier.rebuild_s,
            pairs_s: self.pairs_s - earlier.pairs_s,
            surfaces_s: self.surfaces_s - earlier.surfaces_s,
            gather_s: self.gather_s - earlier.gather_s,
        }
    }

    /// Total of the phases, s.
    pub fn total_s(&self) -> f64 {
        self.integrate_s + self.rebuild_s + self.pairs_s + self.surfaces_s + self.gather_s
    }
}

/// Adds the time since `*t` to `acc` (s) and restarts `*t`.
pub(super) fn lap(t: &mut Instant, acc: &mut f64) {
    let now = Instant::now();
    *acc += now.duration_since(*t).as_secs_f64();
    *t = now;
}
