//! Rigs built on the DEM engine: soil bin, shoe drag test, patch under a track, bench, and
//! the virtual soil tests (plate sinkage, shear box, shear plate, triaxial) that derive a soil from
//! the sand.

pub mod belt;
pub mod bench;
pub mod bin;
mod grouser;
pub mod patch;
pub mod patch_rig;
pub mod plate_sinkage;
pub mod shear_box;
pub mod shear_plate;
pub mod shoe;
pub mod shoe_drag;
pub mod soil_test;
pub mod triaxial;
