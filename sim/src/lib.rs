//! Full-vehicle simulation of the UATV: a rapier3d world of hull and four pitching track
//! bodies, each belt a continuum of contact stations on a deformable soil bed, one motor per
//! track, and an observer trait for recording. The analytic model it must reproduce in steady
//! state lives in `terrain`; the vehicle description in `vehicle-models`.

pub mod belt;
pub mod config;
pub mod drivetrain;
pub mod error;
pub mod experiment;
pub mod observer;
pub mod pipeline;
pub mod scene;
pub mod station_soil;
pub mod track_soil;
pub mod water;
pub mod world;

pub use belt::ContactParams;
pub use config::SimConfig;
pub use drivetrain::TrackCommand;
pub use error::SimError;
pub use observer::{Discard, Observer, Recorder, Sample, Tee};
pub use scene::Scene;
pub use world::Sim;
