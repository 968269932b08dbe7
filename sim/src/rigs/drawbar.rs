//! The drawbar-pull rig: the vehicle's hull held back by a carriage at a fixed speed below the
//! belts', so the slip is imposed and the pull measured, as a dynamometer car does.

use vehicle_models::TRACKS;

use super::Setup;
use super::window::{TrackMeans, Window};
use crate::drivetrain::TrackCommand;
use crate::error::SimError;
use crate::observer::Observer;
use crate::soil::TrackSoils;

/// One steady point of the rig.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrawbarPoint {
    /// Imposed slip.
    pub slip: f64,
    /// Slip measured from the mean belt and hull speeds.
    pub measured_slip: f64,
    /// Drawbar pull per track (rig force / 4), N.
    pub drawbar_pull_n: f64,
    /// Mean belt sinkage, m.
    pub sinkage_m: f64,
    /// Mean normal load the soil carries per track, N.
    pub normal_n: f64,
    /// Steadiness of the window: [`super::LoadSteadiness::cv`] (dimensionless).
    pub normal_load_cv: f64,
    /// Each track's means (index with a `Track`).
    pub tracks: [TrackMeans; TRACKS],
}

/// Runs the rig with each track on its model in `soils` at slip `slip` with the belts at
/// `belt_speed`, m/s: settles for `settle_s` and averages the drawbar pull over the next
/// `measure_s`, s. At steady speed the rig's pull equals the sum of the terrain forces along
/// x, which is what is averaged.
pub fn drawbar_point(
    setup: &Setup,
    soils: TrackSoils,
    slip: f64,
    belt_speed: f64,
    settle_s: f64,
    measure_s: f64,
    observer: &mut dyn Observer,
) -> Result<DrawbarPoint, SimError> {
    let context = |e: SimError| e.during(&format!("drawbar-pull rig at slip {slip}"));
    let mut sim = setup
        .sim_on(soils, belt_speed * (settle_s + measure_s), 0.0)
        .map_err(context)?;
    sim.command([TrackCommand::Speed(belt_speed); TRACKS]);
    sim.attach_rig((1.0 - slip) * belt_speed);
    let mut w = Window::new(observer, settle_s);
    sim.run(settle_s + measure_s, &mut w).map_err(context)?;
    Ok(DrawbarPoint {
        slip,
        measured_slip: 1.0 - w.speed_x() / w.belt_speed(),
        drawbar_pull_n: w.force_x() / TRACKS as f64,
        sinkage_m: w.sinkage(),
        normal_n: w.normal(),
        normal_load_cv: w.cv(),
        tracks: w.tracks(),
    })
}
