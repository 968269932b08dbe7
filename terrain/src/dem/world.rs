//! The DEM world: particles, rigid surfaces, gravity and the time step.

use rayon::prelude::*;
use serde::Serialize;

use super::body::{Placed, RigidBody, surface_geometry};
use super::contact::{ContactLaw, Forces, Geometry, History, Kinematics};
use super::grid::NeighbourList;
use super::integrate::{drift, half_kick};
use super::params::{Interaction, Material, RAYLEIGH_SAFETY, RollingModel, rayleigh_time_step};
use super::particle::Particles;
use super::vec3::V3;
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
struct PairOut {
    force_i: V3,
    torque_i: V3,
    torque_j: V3,
}

/// A particle–surface contact and its history, keyed (particle, body, shape).
#[derive(Debug, Clone, Copy)]
struct SurfaceContact {
    key: (u32, u32, u32),
    history: History,
}

/// A particle–surface contact evaluated this step.
struct SurfaceHit {
    key: (u32, u32, u32),
    history: History,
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
    surface: Vec<SurfaceContact>,
    forces_valid: bool,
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
            surface: Vec::new(),
            forces_valid: false,
        })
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
        let mut new_id = Vec::with_capacity(keep.len());
        let mut next = 0u32;
        for &k in keep {
            new_id.push(next);
            next += u32::from(k);
        }
        self.surface.retain(|c| keep[c.key.0 as usize]);
        for c in &mut self.surface {
            c.key.0 = new_id[c.key.0 as usize];
        }
        self.forces_valid = false;
    }

    /// Advances one time step.
    pub fn step(&mut self) {
        if !self.forces_valid {
            self.compute_forces();
        }
        let dt = self.dt();
        half_kick(&mut self.particles, dt);
        drift(&mut self.particles, dt);
        self.compute_forces();
        half_kick(&mut self.particles, dt);
        self.time += dt;
    }

    /// Advances `n` steps.
    pub fn run(&mut self, n: usize) {
        (0..n).for_each(|_| self.step());
    }

    /// Evaluates all contact forces and gravity at the current state.
    fn compute_forces(&mut self) {
        let p = &self.particles;
        if self.neighbours.needs_rebuild(&p.pos) {
            self.neighbours.rebuild(&p.pos, &p.radius);
        }
        self.pair_forces();
        self.gather();
        self.surface_forces();
        self.forces_valid = true;
    }

    /// Each listed pair's force and torques, in parallel over pairs (disjoint writes).
    fn pair_forces(&mut self) {
        let p = &self.particles;
        let nl = &mut self.neighbours;
        let law = &self.law;
        let dt = self.params.time_step_s;
        self.pair_out.resize(nl.first.len(), PairOut::default());
        let (first, second) = (&nl.first, &nl.second);
        nl.history
            .par_iter_mut()
            .zip(self.pair_out.par_iter_mut())
            .enumerate()
            .for_each(|(k, (h, out))| {
                let (i, j) = (first[k] as usize, second[k] as usize);
                let d = p.pos[i] - p.pos[j];
                let (ri, rj) = (p.radius[i], p.radius[j]);
                let dist2 = d.norm2();
                if dist2 >= (ri + rj) * (ri + rj) {
                    *h = History::default();
                    *out = PairOut::default();
                    return;
                }
                let dist = dist2.sqrt();
                let n = d * (1.0 / dist);
                let overlap = ri + rj - dist;
                let (arm_i, arm_j) = (ri - 0.5 * overlap, rj - 0.5 * overlap);
                let (ai, aj) = (n * -arm_i, n * arm_j);
                let (mi, mj) = (p.mass[i], p.mass[j]);
                let g = Geometry {
                    normal: n,
                    overlap,
                    r_star: ri * rj / (ri + rj),
                    m_star: mi * mj / (mi + mj),
                    arm_i,
                    arm_j,
                    rolling_inertia: 1.0
                        / (1.0 / (p.inertia[i] + mi * ri * ri)
                            + 1.0 / (p.inertia[j] + mj * rj * rj)),
                };
                let kin = Kinematics {
                    v_rel: (p.vel[i] + p.omega[i].cross(ai)) - (p.vel[j] + p.omega[j].cross(aj)),
                    omega_i: p.omega[i],
                    omega_j: p.omega[j],
                };
                let f = law.evaluate(&g, &kin, h, dt);
                *out = PairOut {
                    force_i: f.force_i,
                    torque_i: ai.cross(f.force_i) + f.rolling_i,
                    torque_j: aj.cross(-f.force_i) + f.rolling_j,
                };
            });
    }

    /// Per particle: gravity plus its pair contributions, summed in pair order.
    fn gather(&mut self) {
        let nl = &self.neighbours;
        let out = &self.pair_out;
        let g = self.gravity;
        let p = &mut self.particles;
        p.force
            .par_iter_mut()
            .zip(p.torque.par_iter_mut())
            .zip(p.mass.par_iter())
            .enumerate()
            .for_each(|(i, ((f, t), &m))| {
                let mut fs = g * m;
                let mut ts = V3::ZERO;
                for k in nl.row(i) {
                    fs += out[k].force_i;
                    ts += out[k].torque_i;
                }
                for &k in nl.column(i) {
                    fs -= out[k as usize].force_i;
                    ts += out[k as usize].torque_j;
                }
                *f = fs;
                *t = ts;
            });
    }

    /// Particle–surface contacts: candidates from the cell grid (boxes) or a scan (planes),
    /// evaluated in parallel, applied in key order.
    fn surface_forces(&mut self) {
        let p = &self.particles;
        let rmax = p.max_radius();
        let margin = rmax + 0.5 * self.neighbours.skin;
        let placed: Vec<Vec<Placed>> = self.bodies.iter().map(RigidBody::placed).collect();
        let mut planes = Vec::new();
        let mut keys: Vec<(u32, u32, u32)> = Vec::new();
        for (b, shapes) in placed.iter().enumerate() {
            for (s, shape) in shapes.iter().enumerate() {
                let key = (b as u32, s as u32);
                match shape.bounds(margin) {
                    Some((lo, hi)) => self
                        .neighbours
                        .grid
                        .for_each_in_box(lo, hi, |i| keys.push((i, key.0, key.1))),
                    None => planes.push((key, *shape)),
                }
            }
        }
        // Unbounded planes: one parallel scan of all particles against all of them.
        keys.par_extend(
            (0..p.len() as u32)
                .into_par_iter()
                .fold_chunks(256, Vec::new, |mut v, i| {
                    let (c, r) = (p.pos[i as usize], p.radius[i as usize]);
                    for &((b, s), shape) in &planes {
                        if shape.touch(c, r).is_some() {
                            v.push((i, b, s));
                        }
                    }
                    v
                })
                .flatten_iter(),
        );
        keys.sort_unstable();
        let old = &self.surface;
        let dt = self.params.time_step_s;
        let bodies = &self.bodies;
        let hits: Vec<SurfaceHit> = keys
            .par_iter()
            .filter_map(|&key| {
                let (i, b) = (key.0 as usize, &bodies[key.1 as usize]);
                let (c, r) = (p.pos[i], p.radius[i]);
                let t = placed[key.1 as usize][key.2 as usize].touch(c, r)?;
                let g = surface_geometry(&t, r, p.mass[i], p.inertia[i]);
                let arm = t.normal * -g.arm_i;
                let kin = Kinematics {
                    v_rel: p.vel[i] + p.omega[i].cross(arm) - b.point_velocity(t.point),
                    omega_i: p.omega[i],
                    omega_j: b.angular_velocity,
                };
                let mut history = old
                    .binary_search_by(|c| c.key.cmp(&key))
                    .map_or(History::default(), |k| old[k].history);
                let forces = b.law.evaluate(&g, &kin, &mut history, dt);
                Some(SurfaceHit {
                    key,
                    history,
                    forces,
                    point: t.point,
                    arm,
                })
            })
            .collect();
        for b in &mut self.bodies {
            b.force = V3::ZERO;
            b.torque = V3::ZERO;
        }
        let p = &mut self.particles;
        for h in &hits {
            let i = h.key.0 as usize;
            let f = h.forces.force_i;
            p.force[i] += f;
            p.torque[i] += h.arm.cross(f) + h.forces.rolling_i;
            let b = &mut self.bodies[h.key.1 as usize];
            b.force -= f;
            b.torque += (h.point - b.position).cross(-f) + h.forces.rolling_j;
        }
        self.surface = hits
            .into_iter()
            .map(|h| SurfaceContact {
                key: h.key,
                history: h.history,
            })
            .collect();
    }
}
