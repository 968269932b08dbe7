//! Where the terramechanics model stops applying: a soil that sinks the track beyond the
//! hull's belly clearance leaves the vehicle immobilised, bellied on its hull, where Bekker's
//! pressure–sinkage (eq 1) and the resistances that follow from it (eqs 26–27) no longer
//! describe it. Such a soil is refused with the reason rather than turned into numbers.

use terrain::{Soil, TrackGeometry};

use crate::error::Error;

/// Belly clearance of the shipped vehicles (pre, mid and post share one hull), m.
pub fn shipped_clearance_m() -> f64 {
    vehicle_models::Vehicle::shipped("post")
        .and_then(Result::ok)
        .map_or(0.2, |v| v.belly_clearance_m())
}

/// Refuses `soil` (given as `named`) when a track of `geometry` carrying `weight_n` sinks
/// statically (eq 1 at the mean pressure W/(bL), eq 19) deeper than `clearance_m`.
pub fn check_soil_carries(
    soil: &Soil,
    named: &str,
    geometry: &TrackGeometry,
    weight_n: f64,
    clearance_m: f64,
) -> Result<(), Error> {
    let pressure = weight_n / (geometry.width_m * geometry.length_m);
    soil.check_sinkage_modulus(geometry.width_m, pressure, clearance_m)
        .map(drop)
        .map_err(|source| Error::Immobilised {
            soil: named.into(),
            clearance_m,
            source,
        })
}
