//! Discrete-element (DEM) sand: the engine and the rigs built on it.
//!
//! Spheres with Hertz–Mindlin (no slip) contacts and rolling friction, the soil bin and the
//! paper's single-shoe drag test (§3.1–3.3, Tables 1–2).
//!
//! SI units and f64 throughout. The engine is deterministic and parallel (rayon): results
//! do not depend on the number of threads. Rigid bodies have prescribed motion — the caller
//! sets pose and velocity each step and reads back the contact force and torque — so a soil
//! patch can be coupled to any multibody model by exchanging those each step.
//!
//! [`engine`] is the simulation itself (world, contact law, pair kernel, neighbour grid,
//! bodies, parameters); [`rigs`] are the experiments and couplings built on it (soil bin,
//! shoe drag, track patch, bench).

pub mod engine;
pub mod rigs;

pub use engine::body::{FACES, Face, RigidBody, Shape};
pub use engine::contact::ContactLaw;
pub use engine::params::{CoarseGraining, DemParams, Interaction, Material, RollingModel};
pub use engine::snapshot::ParticleSnapshot;
pub use engine::vec3::{Rot3, V3};
pub use engine::world::DemWorld;
