//! Simulated missions: mission files, the drawbar-pull rig, the grade climb and the beach tow on the
//! full-vehicle simulation, their results (JSON, CSV, plots), Table 6 from the simulation and
//! the real-time-factor benchmark.

pub mod beach_tow;
pub mod bench;
pub mod compare;
pub mod results;
pub mod runner;
pub mod spec;
pub mod table6;

use vehicle_models::Vehicle;

use crate::error::Error;

/// The vehicle of a run: `--vehicle` when given (it overrides the file), else the mission's
/// `vehicle`; errors name the flag, or the mission file and its field.
pub fn vehicle_for(flag: Option<&str>, mission: &spec::MissionFile) -> Result<Vehicle, Error> {
    match flag {
        Some(v) => vehicle(v).map_err(|e| {
            Error::flag(
                format!("--vehicle {v:?} (allowed pre, mid, post or a URDF file)"),
                e,
            )
        }),
        None => vehicle(&mission.vehicle).map_err(|e| {
            Error::field(
                &mission.path,
                format!(
                    "field `vehicle` = {:?} (allowed pre, mid, post or a URDF file, relative to \
                     the mission file)",
                    mission.vehicle
                ),
                e,
            )
        }),
    }
}

/// A shipped vehicle (`pre`, `mid`, `post`) or a URDF path, with errors naming file and element.
pub fn vehicle(name_or_path: &str) -> Result<Vehicle, Error> {
    Ok(vehicle_models::urdf::resolve(name_or_path)?)
}
