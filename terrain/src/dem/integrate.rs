//! Velocity-Verlet time integration of translation and rotation, as LAMMPS/LIGGGHTS
//! `fix nve/sphere`: half kick, drift, forces at the new positions (with half-step
//! velocities in the dashpots), half kick. Second order in Δt for the conservative part.
//! `DemWorld::step` fuses the same operations into its particle passes (the first half kick
//! with the drift, the second with the force gather); these are the plain reference versions.

use rayon::prelude::*;

use super::particle::Particles;

/// v += ½Δt·F/m and ω += ½Δt·T/I for every particle.
pub fn half_kick(p: &mut Particles, dt: f64) {
    let h = 0.5 * dt;
    p.vel
        .par_iter_mut()
        .zip(p.omega.par_iter_mut())
        .zip(p.force.par_iter().zip(p.torque.par_iter()))
        .zip(p.mass.par_iter().zip(p.inertia.par_iter()))
        .for_each(|(((v, w), (f, t)), (m, i))| {
            *v += *f * (h / m);
            *w += *t * (h / i);
        });
}

/// x += Δt·v for every particle (spheres need no orientation).
pub fn drift(p: &mut Particles, dt: f64) {
    p.pos
        .par_iter_mut()
        .zip(p.vel.par_iter())
        .for_each(|(x, v)| *x += *v * dt);
}
