//! Why a run stopped early.

use vehicle_models::Track;

/// Why a run stopped early.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// The state became non-finite or ran away.
    #[error("simulation diverged at t = {time_s:.3} s: {what}")]
    Diverged {
        /// Simulated time, s.
        time_s: f64,
        /// What went wrong.
        what: String,
    },
    /// A track's soil model could not give its load (`crate::soil::SoilModel::step`), or
    /// could not be set up (at t = 0).
    #[error("the {model} under track {track} failed at t = {time_s:.3} s: {reason}")]
    Soil {
        /// Simulated time, s.
        time_s: f64,
        /// The track.
        track: Track,
        /// The model (`SoilModel::name`).
        model: &'static str,
        /// The model's reason.
        reason: String,
    },
    /// The observer asked the run to stop (a user interrupt): the state is valid up to here.
    #[error("run stopped at t = {time_s:.3} s: {reason}")]
    Stopped {
        /// Simulated time, s.
        time_s: f64,
        /// Why.
        reason: String,
    },
}

impl SimError {
    /// The error inside a named experiment: `context` (such as "drawbar-pull rig at slip 0.3")
    /// heads a divergence's description; a soil model's failure (which names its track and
    /// model) and a stop pass unchanged.
    pub fn during(self, context: &str) -> Self {
        match self {
            SimError::Diverged { time_s, what } => SimError::Diverged {
                time_s,
                what: format!("{context}: {what}"),
            },
            other => other,
        }
    }
}
