//! The DEM engine: the world that steps the particles and the surfaces they touch.
//!
//! Spheres with Hertz–Mindlin contacts and rolling friction ([`contact`], [`params`]), found
//! through a cell grid and Verlet list ([`grid`]), evaluated by the pair kernel on SIMD
//! lanes ([`lanes`]) and against rigid bodies of prescribed motion ([`body`]), integrated
//! with velocity Verlet by the [`world`].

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
pub mod timing;
pub mod vec3;
mod verlet;
pub mod world;
