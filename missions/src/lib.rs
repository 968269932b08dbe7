//! UATV missions and the `uatv` program: calibration, the Table 6 comparison, the analytic
//! model commands, reports and plots.

pub mod calibration;
pub mod checkpoint;
pub mod commands;
pub mod error;
pub mod fit;
pub mod mission;
pub mod optimize;
pub mod output;
pub mod plot;
pub mod progress;
pub mod record;
pub mod shoe_targets;
pub mod sweep;
pub mod table2;
pub mod table6;
pub mod validity;
pub mod whole;

pub use error::Error;
