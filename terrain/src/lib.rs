//! Terramechanics for tracked vehicles on soft soil.
//!
//! The analytic model follows Chen et al., "Optimization of Grouser-Track Structural
//! Parameters for Enhanced Tractive Performance in Unmanned Amphibious Tracked Vehicles"
//! (the *paper*, `shared/reference/grouser-track-paper.txt`); equation numbers in doc comments
//! refer to it. Classical relations (Bekker, Janosi–Hanamoto, Rankine, Terzaghi) cite
//! J. Y. Wong, *Theory of Ground Vehicles*, 4th ed., Wiley 2008 ("Wong").
//!
//! All quantities are SI: metres, newtons, pascals, radians (field names ending in `_deg`
//! are the only exception and say so).

pub mod beach;
pub mod bekker;
pub mod constraints;
pub mod dem;
pub mod earth_pressure;
pub mod error;
pub mod fit;
pub mod geometry;
pub mod grouser;
pub mod heightfield;
pub mod performance;
pub mod resistance;
pub mod shear;
pub mod shoe_plate;
pub mod soil;
pub mod track;

pub use error::{ParamError, TerrainError};
pub use geometry::{GrouserGeometry, TrackGeometry};
pub use performance::{Operating, TractionBreakdown};
pub use soil::Soil;

/// Standard gravity, m/s².
pub const GRAVITY: f64 = 9.80665;
