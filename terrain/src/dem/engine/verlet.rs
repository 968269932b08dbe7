//! Velocity-Verlet time integration: the opening half kick and the drift of every particle.
//!
//! As LAMMPS/LIGGGHTS `fix nve/sphere`: half kick, drift, forces at the new positions (with
//! half-step velocities in the dashpots), half kick; second order in Δt for the
//! conservative part. `DemWorld::step` fuses the operations into its particle passes: the
//! first half kick with the drift (here), the second with the force gather.
//!
//! The constant-torque rolling resistance enters the spin kicks as a bound, not as a torque
//! along the spin's direction at the start of the kick (see [`spin_kick`]).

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
    let (force, torque, cap) = (&p.force, &p.torque, &p.rolling_cap);
    let (mass, inertia, radius, held) = (&p.mass, &p.inertia, &p.radius, &p.held);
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
                if !held[i] {
                    *v += force[i] * (h / mass[i]);
                    *w = spin_kick(*w, torque[i], cap[i], inertia[i], h);
                    *x += *v * dt;
                }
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

/// The spin after a kick of `h` s: ω′ = ω + h·(T + T_r)/I, with T (N·m) the contact torques
/// and T_r the constant-torque rolling resistance, bounded by `cap` = Σ μr·Fn·R (N·m): it
/// opposes the spin the kick would give without it, and stops the particle when it can.
/// That is EDEM's torque −μr·Fn·R·ω̂ (Ai et al. 2011, model A) while the particle rolls, and
/// a Coulomb-type bound, solved implicitly over the kick as Moreau's time-stepping solves
/// dry friction, where the spin would reverse within it. Applied explicitly along ω̂ at
/// the start of the kick, the full torque flips a near-still particle's spin every step
/// (the oscillation Ai et al. report for model A in static packings), which at Table 1's
/// μr = 0.27 and G = 11.5 MPa shook the packed sand loose under load: the shear box's
/// peak τ/σ at 50 kPa was 0.37 at a quarter of the Rayleigh step, and 0.93, 0.99, 1.27 and
/// 1.47 at a half, a quarter, an eighth and a sixteenth of that, on its way to the 1.7–1.9
/// this form gives at a quarter of the Rayleigh step and at a sixteenth alike (scale 5).
#[inline(always)]
pub(super) fn spin_kick(omega: V3, torque: V3, cap: f64, inertia: f64, h: f64) -> V3 {
    let free = omega + torque * (h / inertia);
    // The elastic-plastic model (the default) puts no bound here: no square root per kick.
    if cap == 0.0 {
        return free;
    }
    let speed = free.norm();
    let stop = cap * h / inertia;
    if speed <= stop {
        V3::ZERO
    } else {
        free * (1.0 - stop / speed)
    }
}
