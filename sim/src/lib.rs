//! Full-vehicle simulation of the UATV: a rapier3d world of hull and four pitching track
//! bodies, each on its soil model (`soil`: the analytic station bed, a continuum of contact
//! stations on a deformable soil bed, or a DEM sand patch), one motor per track, the test rigs
//! that run it (`rigs`), and an observer trait for recording. The analytic model it must
//! reproduce in steady state lives in `terrain`; the vehicle description in `vehicle-models`.

pub mod belt;
pub mod config;
pub mod drivetrain;
pub mod error;
pub mod observer;
pub mod pipeline;
pub mod rigs;
pub mod scene;
pub mod soil;
pub mod water;
pub mod world;

pub use belt::ContactParams;
pub use config::SimConfig;
pub use drivetrain::TrackCommand;
pub use error::SimError;
pub use observer::{Discard, Observer, Recorder, Sample, Tee};
pub use scene::Scene;
pub use soil::{SoilError, SoilModel, TrackSoils};
pub use world::Sim;
