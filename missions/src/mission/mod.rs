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

use vehicle_models::{Vehicle, VehicleError};

use crate::error::CliError;

/// The vehicle of a run: `--vehicle` when given (it overrides the file), else the mission's
/// `vehicle`; errors name the flag, or the mission file and its field.
pub fn vehicle_for(flag: Option<&str>, mission: &spec::MissionFile) -> Result<Vehicle, CliError> {
    match flag {
        Some(v) => vehicle(v).map_err(|e| {
            CliError::Usage(format!(
                "--vehicle {v:?}: {e}; allowed pre, mid, post or a URDF file"
            ))
        }),
        None => vehicle(&mission.vehicle).map_err(|e| CliError::Input {
            path: mission.path.clone(),
            message: format!(
                "field `vehicle` = {:?}: {e}; allowed pre, mid, post or a URDF file (relative to \
                 the mission file)",
                mission.vehicle
            ),
        }),
    }
}

/// A shipped vehicle (`pre`, `mid`, `post`) or a URDF path, with errors naming file and element.
pub fn vehicle(name_or_path: &str) -> Result<Vehicle, CliError> {
    vehicle_models::urdf::resolve(name_or_path).map_err(|e| match e {
        VehicleError::Io { path, source } => CliError::io(path, source),
        VehicleError::Invalid {
            path,
            element,
            message,
        } => CliError::Input {
            path,
            message: format!("{element}: {message}"),
        },
    })
}
