//! Velocity-Verlet time integration: the opening half kick and the drift of every particle.
//!
//! As LAMMPS/LIGGGHTS `fix nve/sphere`: half kick, drift, forces at the new positions (with
//! half-step velocities in the dashpots), half kick; second order in Δt for the
//! conservative part. `DemWorld::step` fuses the operations into its particle passes: the
//! first half kick with the drift (here), the second with the force gather.

use rayon::prelude::*;

use super::chunks::{PARTICLE_CHUNK, chunk_len};
use super::pair_kernel::PairState;
use super::particle::Particles;
use super::vec3::V3;

/// The opening half kick and the drift in one pass:
/// v += ½Δt·F/m, ω += ½Δt·T/I, x += Δt·v, and the packed `state` (with ω̂ = ω/|ω| for the
/// rolling torques); returns the largest squared displacement from `ref_pos` (∞ when it
/// does not match), m².
pub(super) fn kick_drift(
    p: &mut Particles,
    state: &mut Vec<PairState>,
    dt: f64,
    ref_pos: &[V3],
) -> f64 {
    let h = 0.5 * dt;
    state.resize(p.len(), PairState::default());
    let matched = ref_pos.len() == p.len();
    let (force, torque) = (&p.force, &p.torque);
    let (mass, inertia, radius) = (&p.mass, &p.inertia, &p.radius);
    let chunk = chunk_len(mass.len(), PARTICLE_CHUNK);
    p.pos
        .par_chunks_mut(chunk)
        .zip(p.vel.par_chunks_mut(chunk))
        .zip(p.omega.par_chunks_mut(chunk))
        .zip(state.par_chunks_mut(chunk))
        .enumerate()
        .map(|(c, (((xs, vs), ws), us))| {
            let base = c * chunk;
            let mut moved = 0.0f64;
            for (o, (((x, v), w), u)) in xs
                .iter_mut()
                .zip(vs.iter_mut())
                .zip(ws.iter_mut())
                .zip(us.iter_mut())
                .enumerate()
            {
                let i = base + o;
                *v += force[i] * (h / mass[i]);
                *w += torque[i] * (h / inertia[i]);
                *x += *v * dt;
                *u = PairState::new(*x, *v, *w, radius[i], mass[i], inertia[i]);
                if matched {
                    moved = moved.max((*x - ref_pos[i]).norm2());
                }
            }
            moved
        })
        .reduce(|| 0.0, f64::max)
        .max(if matched { 0.0 } else { f64::INFINITY })
}
