//! Rigs built on the DEM engine: the soil bin, the single-shoe drag test, the moving patch
//! under a track and the throughput bench.

pub mod belt;
pub mod bench;
pub mod bin;
mod grouser;
pub mod patch;
pub mod shoe;
pub mod shoe_drag;
