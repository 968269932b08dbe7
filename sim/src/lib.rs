//! Full-vehicle simulation of the UATV (rapier3d world, track contact stations, drivetrain,
//! loads, recording). Empty until the full-vehicle issue lands; the analytic model lives in
//! `terrain` and the track designs in `vehicle-models`.
