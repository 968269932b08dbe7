//! UATV vehicle descriptions: the paper's track designs (pre, mid, post) and the design space.

pub mod designs;

pub use designs::{TRACK_WEIGHT_N, TrackDesign};
