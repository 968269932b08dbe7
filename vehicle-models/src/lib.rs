//! UATV vehicle descriptions: the paper's track designs (pre, mid, post), the design space,
//! the four tracks by name, and URDF vehicles with their track and drivetrain sidecar.

pub mod design_space;
pub mod designs;
pub mod sidecar;
pub mod track;
pub mod urdf;
pub mod urdf_ranges;

pub use designs::{TRACK_WEIGHT_N, TrackDesign};
pub use track::{Side, TRACKS, Track};
pub use urdf::{Vehicle, VehicleError};
