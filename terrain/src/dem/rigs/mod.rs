//! Rigs built on the DEM engine: soil bin, shoe drag test, patch under a track, bench.

pub mod belt;
pub mod bench;
pub mod bin;
mod grouser;
pub mod patch;
pub mod patch_rig;
pub mod shoe;
pub mod shoe_drag;
