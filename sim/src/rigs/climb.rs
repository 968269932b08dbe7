//! The grade-climb rig: the free vehicle driven up a uniform ramp (gravity tilted, `Sim::new`)
//! until its slip is steady; the steepest it climbs is its gradability.

use vehicle_models::TRACKS;

use super::Setup;
use super::window::{TrackMeans, Window};
use crate::drivetrain::TrackCommand;
use crate::error::SimError;
use crate::observer::Observer;
use crate::soil::TrackSoils;

/// One steady climb.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClimbPoint {
    /// Ramp slope, degrees.
    pub slope_deg: f64,
    /// Steady slip 1 − v/u_t (≥ 1 when the vehicle slides back).
    pub slip: f64,
    /// Steady speed up the ramp, m/s.
    pub speed_m_s: f64,
    /// Steadiness of the window: [`super::LoadSteadiness::cv`] (dimensionless).
    pub normal_load_cv: f64,
    /// Each track's means (index with a `Track`).
    pub tracks: [TrackMeans; TRACKS],
}

/// Drives the free vehicle, each track on its model in `soils`, up a ramp of `slope_deg` with
/// the belts at `belt_speed`, m/s, and measures its steady slip over `measure_s` after
/// `settle_s`, s.
pub fn climb_point(
    setup: &Setup,
    soils: TrackSoils,
    slope_deg: f64,
    belt_speed: f64,
    settle_s: f64,
    measure_s: f64,
    observer: &mut dyn Observer,
) -> Result<ClimbPoint, SimError> {
    let context = |e: SimError| e.during(&format!("grade climb of {slope_deg} deg"));
    let mut sim = setup
        .sim_on(
            soils,
            belt_speed * (settle_s + measure_s),
            slope_deg.to_radians(),
        )
        .map_err(context)?;
    sim.command([TrackCommand::Speed(belt_speed); TRACKS]);
    sim.launch(belt_speed);
    let mut w = Window::new(observer, settle_s);
    sim.run(settle_s + measure_s, &mut w).map_err(context)?;
    let speed = w.speed_x();
    Ok(ClimbPoint {
        slope_deg,
        slip: 1.0 - speed / w.belt_speed(),
        speed_m_s: speed,
        normal_load_cv: w.cv(),
        tracks: w.tracks(),
    })
}
