//! The DEM world: particles, rigid surfaces, gravity and the time step.

use rayon::prelude::*;
use serde::Serialize;

use super::body::{Placed, RigidBody, surface_geometry};
use super::contact::{ContactLaw, Forces, Geometry, History, Kinematics, unit};
use super::grid::{NeighbourList, renumbering};
#[cfg(target_arch = "x86_64")]
use super::lanes::F64x4;
use super::lanes::{Lane, avx_available};
use super::params::{Interaction, Material, RAYLEIGH_SAFETY, RollingModel, rayleigh_time_step};
use super::particle::Particles;
use super::vec3::{V3, Vec3};
use crate::error::{ParamError, check_range};

/// Verlet skin as a fraction of the particle radius: 0.3 R lets a particle move 0.15 R
/// (tens of steps at soil speeds) between list rebuilds while adding few non-touching pairs.
pub const SKIN_PER_RADIUS: f64 = 0.3;

/// What a world is made of, SI units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DemParams {
    /// Particle material.
    pub material: Material,
    /// Particle–particle coefficients.
    pub interaction: Interaction,
    /// Rolling-resistance law for every contact.
    pub rolling: RollingModel,
    /// Gravity, m/s² (vector).
    pub gravity: [f64; 3],
    /// Time step, s.
    pub time_step_s: f64,
    /// Verlet skin, m.
    pub skin_m: f64,
}

impl DemParams {
    /// Table 1 sand with EDEM's constant-torque rolling friction, standard gravity along −z
    /// and the step `RAYLEIGH_SAFETY`·Δt_R for the smallest radius `min_radius_m`.
    pub fn table1(min_radius_m: f64) -> Result<Self, ParamError> {
        check_range(
            "DEM parameters",
            "min_radius_m",
            min_radius_m,
            1e-5,
            1.0,
            "m",
        )?;
        let material = Material::TABLE1_SAND;
        Ok(Self {
            material,
            interaction: Interaction::TABLE1_PARTICLE_PARTICLE,
            rolling: RollingModel::ConstantTorque,
            gravity: [0.0, 0.0, -crate::GRAVITY],
            time_step_s: RAYLEIGH_SAFETY * rayleigh_time_step(min_radius_m, &material),
            skin_m: SKIN_PER_RADIUS * min_radius_m,
        })
    }
}

/// Force and torques one pair contributes, stored so each particle sums its own in order.
#[derive(Debug, Clone, Copy, Default)]
struct PairOut<T = f64> {
    /// Force on i, N (j receives its negative).
    force_i: Vec3<T>,
    /// Torque on i, N·m.
    torque_i: Vec3<T>,
    /// Torque on j, N·m.
    torque_j: Vec3<T>,
}

/// What the contact kernels read of one particle at the current half step, packed into two
/// cache lines so that a pair reads four lines instead of one in each of twelve arrays.
/// Generic over lanes so that four particles' states can sit side by side in AVX lanes.
#[derive(Debug, Clone, Copy, Default)]
#[repr(C, align(64))]
struct PairState<T = f64> {
    /// Centre, m.
    pos: Vec3<T>,
    /// Velocity, m/s.
    vel: Vec3<T>,
    /// Angular velocity, rad/s.
    omega: Vec3<T>,
    /// Unit vector of ω (zero for ω = 0), for the rolling torques.
    omega_hat: Vec3<T>,
    /// Radius, m.
    radius: T,
    /// Mass, kg.
    mass: T,
    /// Moment of inertia, kg·m².
    inertia: T,
    /// Zero: fills the record to sixteen lanes, four rows of four.
    pad: T,
}

// Sixteen f64 and nothing else, so a record reads as four rows of four.
const _: () = assert!(std::mem::size_of::<PairState>() == 16 * 8);

impl PairState {
    /// A particle at `pos` (m) with velocity `vel` (m/s), angular velocity `omega` (rad/s),
    /// `radius` (m), `mass` (kg) and `inertia` (kg·m²); ω̂ = ω/|ω|.
    fn new(pos: V3, vel: V3, omega: V3, radius: f64, mass: f64, inertia: f64) -> Self {
        Self {
            pos,
            vel,
            omega,
            omega_hat: unit(omega),
            radius,
            mass,
            inertia,
            pad: 0.0,
        }
    }

    /// The record as four rows of four f64: (pos, vel.x), (vel.y, vel.z, ω.x, ω.y),
    /// (ω.z, ω̂), (radius, mass, inertia, pad).
    #[cfg(target_arch = "x86_64")]
    fn rows(&self) -> &[[f64; 4]; 4] {
        // SAFETY: `repr(C)` of sixteen f64 (`Vec3` is `repr(C)`), 128 bytes (asserted
        // above), so the record has no padding and every bit pattern is an f64.
        unsafe { &*(self as *const Self).cast::<[[f64; 4]; 4]>() }
    }
}

#[cfg(target_arch = "x86_64")]
impl PairState<F64x4> {
    /// Four particles' records side by side, one particle per lane.
    #[inline(always)]
    fn lanes(s: [&PairState; 4]) -> Self {
        // No closures around the lanes: a generic helper (`array::from_fn`, `map`) is compiled
        // without AVX and would take the registers through memory, call by call.
        let rows = |q: usize| {
            [
                &s[0].rows()[q],
                &s[1].rows()[q],
                &s[2].rows()[q],
                &s[3].rows()[q],
            ]
        };
        let (r0, r1) = (F64x4::transpose(rows(0)), F64x4::transpose(rows(1)));
        let (r2, r3) = (F64x4::transpose(rows(2)), F64x4::transpose(rows(3)));
        Self {
            pos: Vec3::new(r0[0], r0[1], r0[2]),
            vel: Vec3::new(r0[3], r1[0], r1[1]),
            omega: Vec3::new(r1[2], r1[3], r2[0]),
            omega_hat: Vec3::new(r2[1], r2[2], r2[3]),
            radius: r3[0],
            mass: r3[1],
            inertia: r3[2],
            pad: r3[3],
        }
    }
}

/// A candidate particle–surface contact evaluated this step (`touching` false: apart).
#[derive(Debug, Clone, Copy, Default)]
struct SurfaceHit {
    touching: bool,
    forces: Forces,
    point: V3,
    arm: V3,
}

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
    /// Per body: its placed shapes and candidate keys against one list build.
    body_cache: Vec<BodyCache>,
    /// All candidate (particle, body, shape) keys, sorted, and the build they were merged for.
    keys: Vec<(u32, u32, u32)>,
    keys_build: u64,
    /// The contact history of each key.
    surface_history: Vec<History>,
    /// This evaluation's surface contacts, one per key.
    hits: Vec<SurfaceHit>,
    forces_valid: bool,
    /// Evaluate touching pairs four at a time on AVX lanes (see [`DemWorld::set_simd`]).
    simd: bool,
}

/// One body's surface-candidate list and the placed shapes and list build it was made for.
#[derive(Debug, Clone, Default)]
struct BodyCache {
    build: u64,
    placed: Vec<Placed>,
    keys: Vec<(u32, u32, u32)>,
}

/// Positions, radii and speeds of all particles in f32, for recorders (SI units).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ParticleSnapshot {
    /// Centre positions, m (world frame).
    pub positions_m: Vec<[f32; 3]>,
    /// Radii, m.
    pub radii_m: Vec<f32>,
    /// Speeds |v|, m/s.
    pub speeds_m_s: Vec<f32>,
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
            body_cache: Vec::new(),
            keys: Vec::new(),
            keys_build: u64::MAX,
            surface_history: Vec::new(),
            hits: Vec::new(),
            forces_valid: false,
            simd: avx_available(),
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

    /// Keeps the particles with `keep[i]`, with their contact histories.
    pub fn retain_particles(&mut self, keep: &[bool]) {
        self.particles.retain(keep);
        self.neighbours.retain(keep);
        let (new_id, _) = renumbering(keep);
        // Surface histories survive with renumbered keys; the candidates are searched
        // again after the list rebuild this forces.
        let mut w = 0;
        for k in 0..self.keys.len() {
            let key = self.keys[k];
            if keep[key.0 as usize] {
                self.keys[w] = (new_id[key.0 as usize], key.1, key.2);
                self.surface_history[w] = self.surface_history[k];
                w += 1;
            }
        }
        self.keys.truncate(w);
        self.surface_history.truncate(w);
        self.keys_build = u64::MAX;
        self.body_cache.clear();
        self.forces_valid = false;
    }

    /// Advances one time step (velocity Verlet, see `integrate`).
    pub fn step(&mut self) {
        if !self.forces_valid {
            pack(&self.particles, &mut self.state);
            self.compute_forces(None, None);
        }
        let dt = self.dt();
        let moved2 = kick_drift(
            &mut self.particles,
            &mut self.state,
            dt,
            self.neighbours.ref_pos(),
        );
        self.compute_forces(Some(moved2), Some(0.5 * dt));
        self.time += dt;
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
        if stale {
            self.neighbours.rebuild(&p.pos, &p.radius);
        }
        self.pair_forces();
        self.surface_forces();
        self.gather(kick);
        self.forces_valid = true;
    }

    /// Positions (m), radii (m) and speeds (m/s) of every particle, in f32 for recorders,
    /// written into `out` (its buffers are reused, so a recorder allocates once).
    pub fn snapshot_into(&self, out: &mut ParticleSnapshot) {
        let p = &self.particles;
        out.positions_m.clear();
        out.radii_m.clear();
        out.speeds_m_s.clear();
        out.positions_m
            .extend(p.pos.iter().map(|q| [q.x as f32, q.y as f32, q.z as f32]));
        out.radii_m.extend(p.radius.iter().map(|&r| r as f32));
        out.speeds_m_s.extend(p.vel.iter().map(|v| v.norm() as f32));
    }

    /// [`Self::snapshot_into`] into fresh buffers.
    pub fn snapshot(&self) -> ParticleSnapshot {
        let mut s = ParticleSnapshot::default();
        self.snapshot_into(&mut s);
        s
    }

    /// Each listed pair's force and torques, in parallel over chunks of pairs (disjoint writes).
    fn pair_forces(&mut self) {
        let pairs = PairInputs {
            state: &self.state,
            law: &self.law,
            dt: self.params.time_step_s,
            elastic_rolling: matches!(self.law.rolling, RollingModel::ElasticPlastic { .. }),
            avx: self.simd,
        };
        let nl = &mut self.neighbours;
        self.pair_out.resize(nl.first.len(), PairOut::default());
        let (first, second) = (&nl.first, &nl.second);
        let chunk = chunk_len(first.len(), PAIR_CHUNK);
        nl.history
            .par_chunks_mut(chunk)
            .zip(self.pair_out.par_chunks_mut(chunk))
            .zip(first.par_chunks(chunk).zip(second.par_chunks(chunk)))
            .for_each(|((hs, outs), (is, js))| pairs.chunk(is, js, hs, outs));
    }

    /// Per particle: gravity, its pair contributions in pair order and its surface contacts
    /// in key order; then, with `kick` = ½Δt, the closing half kick.
    fn gather(&mut self, kick: Option<f64>) {
        let nl = &self.neighbours;
        let out = &self.pair_out;
        let hits = &self.hits;
        let keys = &self.keys;
        let g = self.gravity;
        let p = &mut self.particles;
        let (mass, inertia) = (&p.mass, &p.inertia);
        let chunk = chunk_len(mass.len(), PARTICLE_CHUNK);
        p.force
            .par_chunks_mut(chunk)
            .zip(p.torque.par_chunks_mut(chunk))
            .zip(p.vel.par_chunks_mut(chunk))
            .zip(p.omega.par_chunks_mut(chunk))
            .enumerate()
            .for_each(|(c, (((fs, ts), vs), ws))| {
                let base = c * chunk;
                let mut hit = keys.partition_point(|k| (k.0 as usize) < base);
                for (o, (((f, t), v), w)) in fs
                    .iter_mut()
                    .zip(ts.iter_mut())
                    .zip(vs.iter_mut())
                    .zip(ws.iter_mut())
                    .enumerate()
                {
                    let i = base + o;
                    let m = mass[i];
                    let mut fsum = g * m;
                    let mut tsum = V3::ZERO;
                    for k in nl.row(i) {
                        fsum += out[k].force_i;
                        tsum += out[k].torque_i;
                    }
                    for &k in nl.column(i) {
                        fsum -= out[k as usize].force_i;
                        tsum += out[k as usize].torque_j;
                    }
                    while hit < keys.len() && keys[hit].0 as usize == i {
                        let h = &hits[hit];
                        if h.touching {
                            fsum += h.forces.force_i;
                            tsum += h.arm.cross(h.forces.force_i) + h.forces.rolling_i;
                        }
                        hit += 1;
                    }
                    *f = fsum;
                    *t = tsum;
                    if let Some(half) = kick {
                        *v += fsum * (half / m);
                        *w += tsum * (half / inertia[i]);
                    }
                }
            });
    }

    /// The candidate (particle, body, shape) keys of this step, sorted: particles that may
    /// touch a shape, from the positions of the last list build (each particle is within
    /// skin/2 of it). A body whose placed shapes have not changed since its list was made
    /// against the current build keeps that list; others are searched again (boxes through
    /// the cell grid, planes by a scan). When the keys change, each surviving key keeps
    /// its contact history.
    fn surface_candidates(&mut self) {
        let p = &self.particles;
        let nl = &self.neighbours;
        let half_skin = 0.5 * nl.skin;
        let rmax = p.max_radius();
        let ref_pos = nl.ref_pos();
        self.body_cache
            .resize_with(self.bodies.len(), BodyCache::default);
        let mut changed = self.keys_build != nl.builds;
        for (b, (body, cache)) in self.bodies.iter().zip(&mut self.body_cache).enumerate() {
            let placed = body.placed();
            if cache.build == nl.builds && cache.placed == placed {
                continue;
            }
            changed = true;
            cache.keys.clear();
            for (s, shape) in placed.iter().enumerate() {
                let key = (b as u32, s as u32);
                let near = |i: u32| {
                    let iu = i as usize;
                    shape.within(ref_pos[iu], p.radius[iu] + half_skin)
                };
                match shape.bounds(rmax + half_skin) {
                    Some((lo, hi)) => nl.grid.for_each_in_box(lo, hi, |i| {
                        if near(i) {
                            cache.keys.push((i, key.0, key.1));
                        }
                    }),
                    None => cache.keys.par_extend(
                        (0..ref_pos.len() as u32)
                            .into_par_iter()
                            .with_min_len(PARTICLE_CHUNK)
                            .filter(|&i| near(i))
                            .map(|i| (i, key.0, key.1)),
                    ),
                }
            }
            cache.build = nl.builds;
            cache.placed = placed;
        }
        if !changed {
            return;
        }
        let old_keys = std::mem::take(&mut self.keys);
        let old_hist = std::mem::take(&mut self.surface_history);
        for c in &self.body_cache {
            self.keys.extend_from_slice(&c.keys);
        }
        self.keys.sort_unstable();
        self.surface_history = self
            .keys
            .par_iter()
            .with_min_len(PARTICLE_CHUNK)
            .map(|k| {
                old_keys
                    .binary_search(k)
                    .map_or(History::default(), |o| old_hist[o])
            })
            .collect();
        self.keys_build = nl.builds;
    }

    /// Particle–surface contacts: every candidate key evaluated in parallel (one slot per
    /// key, so histories stay in place while the keys do); the bodies' totals are summed
    /// in key order, the particles' in `gather`.
    fn surface_forces(&mut self) {
        self.surface_candidates();
        let p = &self.particles;
        let state = &self.state;
        let placed: Vec<&[Placed]> = self.body_cache.iter().map(|c| &c.placed[..]).collect();
        let dt = self.params.time_step_s;
        let bodies = &self.bodies;
        let keys = &self.keys;
        self.hits.resize(keys.len(), SurfaceHit::default());
        let chunk = chunk_len(keys.len(), PARTICLE_CHUNK);
        self.hits
            .par_chunks_mut(chunk)
            .zip(self.surface_history.par_chunks_mut(chunk))
            .enumerate()
            .for_each(|(c, (hits, hist))| {
                let base = c * chunk;
                for (o, (hit, history)) in hits.iter_mut().zip(hist.iter_mut()).enumerate() {
                    let key = keys[base + o];
                    let (i, b) = (key.0 as usize, &bodies[key.1 as usize]);
                    let (c, r) = (p.pos[i], p.radius[i]);
                    let Some(t) = placed[key.1 as usize][key.2 as usize].touch(c, r) else {
                        *history = History::default();
                        hit.touching = false;
                        continue;
                    };
                    let g = surface_geometry(&t, r, p.mass[i], p.inertia[i]);
                    let arm = t.normal * -g.arm_i;
                    let kin = Kinematics {
                        v_rel: p.vel[i] + p.omega[i].cross(arm)
                            - b.point_velocity(t.point, t.normal),
                        omega_i: p.omega[i],
                        omega_j: b.angular_velocity,
                    };
                    let forces = b.law.evaluate_with_units(
                        &g,
                        &kin,
                        state[i].omega_hat,
                        unit(b.angular_velocity),
                        history,
                        dt,
                    );
                    *hit = SurfaceHit {
                        touching: true,
                        forces,
                        point: t.point,
                        arm,
                    };
                }
            });
        for b in &mut self.bodies {
            b.force = V3::ZERO;
            b.torque = V3::ZERO;
        }
        for (h, key) in self.hits.iter().zip(keys) {
            if !h.touching {
                continue;
            }
            let f = h.forces.force_i;
            let b = &mut self.bodies[key.1 as usize];
            b.force -= f;
            b.torque += (h.point - b.position).cross(-f) + h.forces.rolling_j;
        }
    }
}

/// What every pair of a step reads: the packed states and the contact law.
struct PairInputs<'a> {
    state: &'a [PairState],
    law: &'a ContactLaw,
    /// Time step, s.
    dt: f64,
    elastic_rolling: bool,
    /// Evaluate touching pairs four at a time on AVX lanes (same bits as one at a time).
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    avx: bool,
}

impl PairInputs<'_> {
    /// One chunk of pairs (particles `is[k]`, `js[k]`): pairs apart get a cleared history
    /// and no force; the touching ones, gathered first so that no lane is wasted on a pair
    /// apart, are evaluated four at a time on AVX lanes where the CPU has them, the rest
    /// one at a time.
    fn chunk(&self, is: &[u32], js: &[u32], hs: &mut [History], outs: &mut [PairOut]) {
        let mut touching = [0u32; PAIR_CHUNK];
        let mut n = 0;
        for (k, ((&i, &j), (h, out))) in is
            .iter()
            .zip(js)
            .zip(hs.iter_mut().zip(outs.iter_mut()))
            .enumerate()
        {
            let (a, b) = (&self.state[i as usize], &self.state[j as usize]);
            let sum = a.radius + b.radius;
            if (a.pos - b.pos).norm2() >= sum * sum {
                *h = History::default();
                *out = PairOut::default();
            } else {
                touching[n] = k as u32;
                n += 1;
            }
        }
        let rest = &touching[..n];
        // SAFETY: `avx` is set only when the CPU reports AVX.
        #[cfg(target_arch = "x86_64")]
        let rest = if self.avx {
            unsafe { self.fours_avx(rest, is, js, hs, outs) }
        } else {
            rest
        };
        for &k in rest {
            let k = k as usize;
            let (a, b) = (&self.state[is[k] as usize], &self.state[js[k] as usize]);
            outs[k] = pair_contact(self.law, a, b, &mut hs[k], self.dt, self.elastic_rolling);
        }
    }

    /// The touching pairs `touching` (indices into the chunk) four at a time on AVX lanes;
    /// returns the last one to three, left for the scalar loop.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    fn fours_avx<'t>(
        &self,
        touching: &'t [u32],
        is: &[u32],
        js: &[u32],
        hs: &mut [History],
        outs: &mut [PairOut],
    ) -> &'t [u32] {
        let mut fours = touching.chunks_exact(4);
        for four in &mut fours {
            let k: [usize; 4] = std::array::from_fn(|l| four[l] as usize);
            let side = |ids: &[u32]| {
                PairState::lanes(std::array::from_fn(|l| &self.state[ids[k[l]] as usize]))
            };
            let (a, b) = (side(is), side(js));
            let hist = |f: &dyn Fn(&History) -> V3| {
                let v = k.map(|k| f(&hs[k]));
                Vec3::new(
                    F64x4::from_array(v.map(|v| v.x)),
                    F64x4::from_array(v.map(|v| v.y)),
                    F64x4::from_array(v.map(|v| v.z)),
                )
            };
            // The constant-torque model keeps no rolling history (it stays zero): not loaded.
            let mut h = History {
                tangential: hist(&|h| h.tangential),
                rolling: if self.elastic_rolling {
                    hist(&|h| h.rolling)
                } else {
                    Vec3::zero()
                },
            };
            let o = pair_contact(self.law, &a, &b, &mut h, self.dt, self.elastic_rolling);
            let split = |v: Vec3<F64x4>| {
                let (x, y, z) = (v.x.to_array(), v.y.to_array(), v.z.to_array());
                std::array::from_fn::<V3, 4, _>(|l| V3::new(x[l], y[l], z[l]))
            };
            let tangential = split(h.tangential);
            // A plain `if`: a closure handed to a generic helper would run without AVX.
            let rolling = if self.elastic_rolling {
                Some(split(h.rolling))
            } else {
                None
            };
            let (force_i, torque_i, torque_j) =
                (split(o.force_i), split(o.torque_i), split(o.torque_j));
            for l in 0..4 {
                hs[k[l]].tangential = tangential[l];
                if let Some(rolling) = &rolling {
                    hs[k[l]].rolling = rolling[l];
                }
                outs[k[l]] = PairOut {
                    force_i: force_i[l],
                    torque_i: torque_i[l],
                    torque_j: torque_j[l],
                };
            }
        }
        fours.remainder()
    }
}

/// The force on `a` and the torques on `a` and `b` of a touching pair (lanes `T`: one pair or
/// four side by side), advancing its history `h` over `dt` s.
#[inline(always)]
fn pair_contact<T: Lane>(
    law: &ContactLaw,
    a: &PairState<T>,
    b: &PairState<T>,
    h: &mut History<T>,
    dt: f64,
    elastic_rolling: bool,
) -> PairOut<T> {
    let c = T::splat;
    let d = a.pos - b.pos;
    let (ri, rj) = (a.radius, b.radius);
    let sum = ri + rj;
    let dist = d.norm2().sqrt();
    let n = d * (c(1.0) / dist);
    let overlap = sum - dist;
    let (arm_i, arm_j) = (ri - c(0.5) * overlap, rj - c(0.5) * overlap);
    let (ai, aj) = (n * -arm_i, n * arm_j);
    let (mi, mj) = (a.mass, b.mass);
    let rolling_inertia = if elastic_rolling {
        c(1.0) / (c(1.0) / (a.inertia + mi * ri * ri) + c(1.0) / (b.inertia + mj * rj * rj))
    } else {
        c(0.0)
    };
    let g = Geometry {
        normal: n,
        overlap,
        r_star: ri * rj / sum,
        m_star: mi * mj / (mi + mj),
        arm_i,
        arm_j,
        rolling_inertia,
    };
    let kin = Kinematics {
        v_rel: (a.vel + a.omega.cross(ai)) - (b.vel + b.omega.cross(aj)),
        omega_i: a.omega,
        omega_j: b.omega,
    };
    let f = law.evaluate_with_units(&g, &kin, a.omega_hat, b.omega_hat, h, dt);
    PairOut {
        force_i: f.force_i,
        torque_i: ai.cross(f.force_i) + f.rolling_i,
        torque_j: aj.cross(-f.force_i) + f.rolling_j,
    }
}

/// Particles per parallel work item at most.
const PARTICLE_CHUNK: usize = 512;
/// Pairs per parallel work item at most (also the size of a chunk's touching-pair list).
const PAIR_CHUNK: usize = 2048;
/// Items per parallel work item at least, so that rayon's scheduling stays a small fraction.
const MIN_CHUNK: usize = 128;

/// Items per parallel work item for `len` items: about four items per thread so that the
/// threads balance on a small world, within `MIN_CHUNK..=max`. Every item is computed on
/// its own and sums run in item order, so the split does not change any result.
fn chunk_len(len: usize, max: usize) -> usize {
    len.div_ceil(4 * rayon::current_num_threads())
        .clamp(MIN_CHUNK, max)
}

/// Packs every particle's state for the contact kernels (see [`PairState`]).
fn pack(p: &Particles, out: &mut Vec<PairState>) {
    out.clear();
    out.par_extend(
        (0..p.len())
            .into_par_iter()
            .with_min_len(PARTICLE_CHUNK)
            .map(|i| {
                PairState::new(
                    p.pos[i],
                    p.vel[i],
                    p.omega[i],
                    p.radius[i],
                    p.mass[i],
                    p.inertia[i],
                )
            }),
    );
}

/// The opening half kick and the drift of velocity Verlet in one pass (see `integrate`):
/// v += ½Δt·F/m, ω += ½Δt·T/I, x += Δt·v, and the packed `state` (with ω̂ = ω/|ω| for the
/// rolling torques); returns the largest squared displacement from `ref_pos` (∞ when it
/// does not match), m².
fn kick_drift(p: &mut Particles, state: &mut Vec<PairState>, dt: f64, ref_pos: &[V3]) -> f64 {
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
