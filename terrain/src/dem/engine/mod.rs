//! The DEM engine: spheres with Hertz–Mindlin contacts and rolling friction, stepped with
//! rigid surfaces whose motion the caller prescribes.

pub mod body;
mod chunks;
pub mod contact;
pub mod grid;
pub mod lanes;
mod pair_kernel;
pub mod params;
pub mod particle;
pub mod snapshot;
mod surface;
pub mod vec3;
mod verlet;
pub mod world;
