//! The DEM world: particles, rigid surfaces, gravity and the time step.

use std::time::Instant;

use rayon::prelude::*;

use super::body::RigidBody;
use super::chunks::{PARTICLE_CHUNK, chunk_len};
use super::contact::ContactLaw;
use super::grid::NeighbourList;
use super::lanes::avx_available;
use super::pair_kernel::{PairOut, PairState, pack, pair_forces};
use super::params::{DemParams, Interaction, Material};
use super::particle::Particles;
use super::surface::SurfaceContacts;
use super::timing::{StepTimes, lap};
use super::vec3::V3;
use super::verlet::{kick_drift, spin_kick};
use crate::error::{ParamError, check_range};

/// Spheres, rigid surfaces and the integrator state.
///
/// Deterministic: every sum over contacts runs in a fixed order (pairs sorted by index,
/// surfaces sorted by key), and the parallel loops only write disjoint slots, so results
/// are bit-identical for any number of threads.
#[derive(Debug, Clone)]
pub struct DemWorld {
    /// The particles.
    pub particles: Particles,
    /// Rigid walls and bodies; index = body id.
    pub bodies: Vec<RigidBody>,
    params: DemParams,
    law: ContactLaw,
    gravity: V3,
    time: f64,
    neighbours: NeighbourList,
    pair_out: Vec<PairOut>,
    /// Each particle's state at the current half step, packed for the contact kernels.
    state: Vec<PairState>,
    /// The particle–surface contacts, their histories and the last evaluation's hits.
    surfaces: SurfaceContacts,
    forces_valid: bool,
    /// Evaluate touching pairs four at a time on AVX lanes (see [`DemWorld::set_simd`]).
    simd: bool,
    /// Wall-clock time of each phase of the steps so far.
    times: StepTimes,
}

impl DemWorld {
    /// An empty world; the parameters are validated.
    pub fn new(params: DemParams) -> Result<Self, ParamError> {
        let o = "DEM parameters";
        check_range(o, "time_step_s", params.time_step_s, 1e-9, 1e-2, "s")?;
        check_range(o, "skin_m", params.skin_m, 0.0, 1.0, "m")?;
        for g in params.gravity {
            check_range(o, "gravity", g, -100.0, 100.0, "m/s²")?;
        }
        let law = ContactLaw::new(
            &params.material,
            Some(&params.material),
            &params.interaction,
            params.rolling,
            "particle–particle contact",
        )?;
        let [gx, gy, gz] = params.gravity;
        Ok(Self {
            particles: Particles::default(),
            bodies: Vec::new(),
            params,
            law,
            gravity: V3::new(gx, gy, gz),
            time: 0.0,
            neighbours: NeighbourList::new(params.skin_m),
            pair_out: Vec::new(),
            state: Vec::new(),
            surfaces: SurfaceContacts::new(),
            forces_valid: false,
            simd: avx_available(),
            times: StepTimes::default(),
        })
    }

    /// Whether touching pairs are evaluated four at a time on AVX lanes (on by default where
    /// the CPU has AVX; off it, or `false`, one at a time). Results are bit-identical either
    /// way: the switch exists so that this can be checked, and to time the two.
    pub fn set_simd(&mut self, on: bool) {
        self.simd = on && avx_available();
    }

    /// Whether the pair kernel runs on AVX lanes (see [`Self::set_simd`]).
    pub fn simd(&self) -> bool {
        self.simd
    }

    /// Wall-clock time of each phase of the steps since the world was made or reset.
    pub fn step_times(&self) -> &StepTimes {
        &self.times
    }

    /// Restarts the step times from zero.
    pub fn reset_step_times(&mut self) {
        self.times = StepTimes::default();
    }

    /// The parameters.
    pub fn params(&self) -> &DemParams {
        &self.params
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The time step, s.
    pub fn dt(&self) -> f64 {
        self.params.time_step_s
    }

    /// Replaces the particle–particle coefficients (contact histories are kept: a spring
    /// above a lowered Coulomb limit is capped at the next step).
    pub fn set_interaction(&mut self, interaction: Interaction) -> Result<(), ParamError> {
        self.law = ContactLaw::new(
            &self.params.material,
            Some(&self.params.material),
            &interaction,
            self.params.rolling,
            "particle–particle contact",
        )?;
        self.params.interaction = interaction;
        self.forces_valid = false;
        Ok(())
    }

    /// The contact law between the particles and a surface of material `surface`
    /// (`None`: rigid) with coefficients `interaction`.
    pub fn surface_law(
        &self,
        surface: Option<&Material>,
        interaction: &Interaction,
    ) -> Result<ContactLaw, ParamError> {
        ContactLaw::new(
            &self.params.material,
            surface,
            interaction,
            self.params.rolling,
            "particle–surface contact",
        )
    }

    /// Adds a particle of radius `radius` m at `pos` with velocity `vel`.
    pub fn add_particle(&mut self, pos: V3, vel: V3, radius: f64) -> Result<(), ParamError> {
        check_range("particle", "radius", radius, 1e-6, 1.0, "m")?;
        for c in [pos.x, pos.y, pos.z, vel.x, vel.y, vel.z] {
            check_range(
                "particle",
                "position/velocity component",
                c,
                -1e6,
                1e6,
                "m or m/s",
            )?;
        }
        self.particles
            .push(pos, vel, radius, self.params.material.density_kg_m3);
        self.forces_valid = false;
        Ok(())
    }

    /// Adds a rigid body and returns its id.
    pub fn add_body(&mut self, body: RigidBody) -> usize {
        self.bodies.push(body);
        self.forces_valid = false;
        self.bodies.len() - 1
    }

    /// Holds still the particles at whose position `hold` is true and frees the others;
    /// returns how many are held. A held particle is not moved, its velocity and spin are
    /// zero, its pairs with other held particles are not evaluated (their histories are kept,
    /// as neither moves) and it feels no force, while its contacts with free particles and
    /// surfaces act on them as a rigid grain's would: a far field that costs little. A
    /// particle freed starts from rest with no force of its last evaluation (it is
    /// evaluated at the end of the next step), so it loses one half kick, ½Δt·F/m.
    pub fn hold(&mut self, hold: impl Fn(V3) -> bool + Sync) -> usize {
        let p = &mut self.particles;
        p.held
            .par_iter_mut()
            .zip(p.pos.par_iter())
            .zip(p.vel.par_iter_mut())
            .zip(p.omega.par_iter_mut())
            .zip(p.force.par_iter_mut().zip(p.torque.par_iter_mut()))
            .zip(p.rolling_cap.par_iter_mut())
            .with_min_len(PARTICLE_CHUNK)
            .map(|(((((h, &x), v), w), (f, t)), cap)| {
                let now = hold(x);
                if now && !*h {
                    (*v, *w) = (V3::ZERO, V3::ZERO);
                } else if !now && *h {
                    (*f, *t, *cap) = (V3::ZERO, V3::ZERO, 0.0);
                }
                *h = now;
                usize::from(now)
            })
            .sum()
    }

    /// Keeps the particles with `keep[i]`, with their contact histories.
    pub fn retain_particles(&mut self, keep: &[bool]) {
        self.particles.retain(keep);
        self.neighbours.retain(keep);
        self.surfaces.retain(keep);
        self.forces_valid = false;
    }

    /// Advances one time step (velocity Verlet, see `verlet`).
    pub fn step(&mut self) {
        if !self.forces_valid {
            pack(&self.particles, &mut self.state);
            self.compute_forces(None, None);
        }
        let dt = self.dt();
        let mut t = Instant::now();
        let moved2 = kick_drift(
            &mut self.particles,
            &mut self.state,
            dt,
            self.neighbours.ref_pos(),
        );
        lap(&mut t, &mut self.times.integrate_s);
        self.compute_forces(Some(moved2), Some(0.5 * dt));
        self.time += dt;
        self.times.steps += 1;
    }

    /// Advances `n` steps.
    pub fn run(&mut self, n: usize) {
        (0..n).for_each(|_| self.step());
    }

    /// Evaluates all contact forces and gravity at the current state; with `kick` (½Δt, s)
    /// also applies the closing half kick. `moved2` is the largest squared displacement
    /// since the last list build when the caller already knows it, m².
    fn compute_forces(&mut self, moved2: Option<f64>, kick: Option<f64>) {
        let p = &self.particles;
        let stale = match moved2 {
            Some(d2) => {
                self.neighbours.ref_pos().len() != p.len()
                    || d2 > 0.25 * self.neighbours.skin * self.neighbours.skin
            }
            None => self.neighbours.needs_rebuild(&p.pos),
        };
        let mut t = Instant::now();
        if stale {
            self.neighbours.rebuild(&p.pos, &p.radius);
            self.times.rebuilds += 1;
            lap(&mut t, &mut self.times.rebuild_s);
        }
        self.pair_forces();
        lap(&mut t, &mut self.times.pairs_s);
        self.surfaces.evaluate(
            &mut self.bodies,
            &self.particles,
            &self.neighbours,
            self.params.time_step_s,
        );
        lap(&mut t, &mut self.times.surfaces_s);
        self.gather(kick);
        lap(&mut t, &mut self.times.gather_s);
        self.forces_valid = true;
    }

    /// Each listed pair's force and torques (see [`pair_forces`]).
    fn pair_forces(&mut self) {
        pair_forces(
            &self.state,
            &self.particles.held,
            &self.law,
            self.params.time_step_s,
            self.simd,
            &mut self.neighbours,
            &mut self.pair_out,
        );
    }

    /// Per particle: gravity, its pair contributions in pair order and its surface contacts
    /// in key order; then, with `kick` = ½Δt, the closing half kick.
    fn gather(&mut self, kick: Option<f64>) {
        let nl = &self.neighbours;
        let out = &self.pair_out;
        let surfaces = &self.surfaces;
        let g = self.gravity;
        let p = &mut self.particles;
        let (mass, inertia, held) = (&p.mass, &p.inertia, &p.held);
        let chunk = chunk_len(mass.len(), PARTICLE_CHUNK);
        p.force
            .par_chunks_mut(chunk)
            .zip(p.torque.par_chunks_mut(chunk))
            .zip(p.rolling_cap.par_chunks_mut(chunk))
            .zip(p.vel.par_chunks_mut(chunk))
            .zip(p.omega.par_chunks_mut(chunk))
            .enumerate()
            .for_each(|(c, ((((fs, ts), caps), vs), ws))| {
                let base = c * chunk;
                let mut hit = surfaces.first_key(base);
                for (o, ((((f, t), cap), v), w)) in fs
                    .iter_mut()
                    .zip(ts.iter_mut())
                    .zip(caps.iter_mut())
                    .zip(vs.iter_mut())
                    .zip(ws.iter_mut())
                    .enumerate()
                {
                    let i = base + o;
                    if held[i] {
                        // Its surface contacts are evaluated (a wall's load stays whole) but
                        // move nothing.
                        surfaces.skip_particle(i, &mut hit);
                        continue;
                    }
                    let m = mass[i];
                    let mut fsum = g * m;
                    let mut tsum = V3::ZERO;
                    let mut csum = 0.0;
                    for k in nl.row(i) {
                        fsum += out[k].force_i;
                        tsum += out[k].torque_i;
                        csum += out[k].cap_i;
                    }
                    for &k in nl.column(i) {
                        fsum -= out[k as usize].force_i;
                        tsum += out[k as usize].torque_j;
                        csum += out[k as usize].cap_j;
                    }
                    surfaces.add_to_particle(i, &mut hit, &mut fsum, &mut tsum, &mut csum);
                    *f = fsum;
                    *t = tsum;
                    *cap = csum;
                    if let Some(half) = kick {
                        *v += fsum * (half / m);
                        *w = spin_kick(*w, tsum, csum, inertia[i], half);
                    }
                }
            });
    }
}
