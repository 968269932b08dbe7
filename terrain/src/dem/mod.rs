//! Discrete-element (DEM) sand: spheres with Hertz–Mindlin (no slip) contacts and rolling
//! friction, the soil bin and the paper's single-shoe drag test (§3.1–3.3, Tables 1–2).
//!
//! SI units and f64 throughout. The engine is deterministic and parallel (rayon): results
//! do not depend on the number of threads. Rigid bodies have prescribed motion — the caller
//! sets pose and velocity each step and reads back the contact force and torque — so a soil
//! patch can be coupled to any multibody model by exchanging those each step.

pub mod bench;
pub mod bin;
pub mod body;
pub mod contact;
pub mod grid;
pub mod integrate;
pub mod lanes;
pub mod params;
pub mod particle;
pub mod patch;
pub mod shoe_drag;
pub mod vec3;
pub mod world;

pub use body::{RigidBody, Shape};
pub use contact::ContactLaw;
pub use params::{CoarseGraining, Interaction, Material, RollingModel};
pub use vec3::{Rot3, V3};
pub use world::{DemParams, DemWorld, ParticleSnapshot};
