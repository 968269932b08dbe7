//! The beach tow: the vehicle starts afloat off a beach (or anywhere on it), follows a path of
//! waypoints inland by skid steering at a commanded belt speed, thrusting with its propulsor
//! while afloat, and tows a pipeline hitched at its rear until it arrives, stalls or runs out
//! of time.
//!
//! [`schema`] is the `[beach_tow]` section and its validation, [`dem_patch`] its
//! `[beach_tow.dem_patch]` (a track on DEM sand over a stretch), [`guidance`] the path
//! follower and skid-steer mixing, [`run`] the run loop, and [`statistics`] the observer that
//! gathers the results from each step.

pub mod dem_patch;
pub mod guidance;
pub mod run;
pub mod schema;
pub mod statistics;

pub use run::{End, RunOptions, run};
pub use schema::BeachTowSection;
pub use statistics::{ground_speed, mean_slip, mean_slip_aground};
