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
