//! Particle–surface contacts: which particles touch which body, and the forces between them.
//!
//! The candidate (particle, body, shape) keys with their contact histories, each step's
//! contacts, and the force and torque they put on each body.

use rayon::prelude::*;

use super::body::{FACES, Placed, RigidBody, surface_geometry};
use super::chunks::{PARTICLE_CHUNK, chunk_len};
use super::contact::{Forces, History, Kinematics};
use super::grid::{NeighbourList, renumbering};
use super::particle::Particles;
use super::vec3::V3;

/// A candidate particle–surface contact evaluated this step (`touching` false: apart).
#[derive(Debug, Clone, Copy, Default)]
struct SurfaceHit {
    touching: bool,
    forces: Forces,
    point: V3,
    arm: V3,
    face: usize,
}

/// One body's surface-candidate list, the list build and placed shapes it was searched for,
/// and the shapes' current placement.
#[derive(Debug, Clone, Default)]
struct BodyCache {
    build: u64,
    searched: Vec<Placed>,
    placed: Vec<Placed>,
    keys: Vec<(u32, u32, u32)>,
}

/// The particle–surface contacts of a world: candidate keys, their histories and the hits
/// of the last evaluation.
#[derive(Debug, Clone)]
pub(super) struct SurfaceContacts {
    /// Per body: its placed shapes and candidate keys against one list build.
    body_cache: Vec<BodyCache>,
    /// All candidate (particle, body, shape) keys, sorted, and the build they were merged for.
    keys: Vec<(u32, u32, u32)>,
    keys_build: u64,
    /// The contact history of each key.
    history: Vec<History>,
    /// This evaluation's surface contacts, one per key.
    hits: Vec<SurfaceHit>,
}

impl SurfaceContacts {
    /// No contacts; the candidates are searched at the first evaluation.
    pub(super) fn new() -> Self {
        Self {
            body_cache: Vec::new(),
            keys: Vec::new(),
            keys_build: u64::MAX,
            history: Vec::new(),
            hits: Vec::new(),
        }
    }

    /// Keeps the keys of the particles with `keep[i]`, renumbered, with their histories.
    pub(super) fn retain(&mut self, keep: &[bool]) {
        let (new_id, _) = renumbering(keep);
        // Surface histories survive with renumbered keys; the candidates are searched
        // again after the list rebuild this forces.
        let mut w = 0;
        for k in 0..self.keys.len() {
            let key = self.keys[k];
            if keep[key.0 as usize] {
                self.keys[w] = (new_id[key.0 as usize], key.1, key.2);
                self.history[w] = self.history[k];
                w += 1;
            }
        }
        self.keys.truncate(w);
        self.history.truncate(w);
        self.keys_build = u64::MAX;
        self.body_cache.clear();
    }

    /// The first key of particle `i` or of a later one (the keys are sorted by particle).
    pub(super) fn first_key(&self, i: usize) -> usize {
        self.keys.partition_point(|k| (k.0 as usize) < i)
    }

    /// Moves `*k` past the contacts of particle `i` (see [`Self::add_to_particle`]).
    #[inline]
    pub(super) fn skip_particle(&self, i: usize, k: &mut usize) {
        while *k < self.keys.len() && self.keys[*k].0 as usize == i {
            *k += 1;
        }
    }

    /// Adds the contacts of particle `i`, from key `*k` on, to its `force` (N), `torque`
    /// (N·m) and constant-torque rolling bound `cap` (N·m) in key order, and moves `*k` past
    /// them.
    #[inline]
    pub(super) fn add_to_particle(
        &self,
        i: usize,
        k: &mut usize,
        force: &mut V3,
        torque: &mut V3,
        cap: &mut f64,
    ) {
        let keys = &self.keys;
        while *k < keys.len() && keys[*k].0 as usize == i {
            let h = &self.hits[*k];
            if h.touching {
                *force += h.forces.force_i;
                *torque += h.arm.cross(h.forces.force_i) + h.forces.rolling_i;
                *cap += h.forces.rolling_cap_i;
            }
            *k += 1;
        }
    }

    /// The candidate (particle, body, shape) keys of this step, sorted: particles that may
    /// touch a shape, from the positions of the last list build (each particle is within
    /// skin/2 of it), searched within a further skin/2 of the shapes so that a moving body
    /// keeps its list while no point of its shapes has moved farther than that (the
    /// triangle inequality: a particle touching a shape now was within r + skin of it as
    /// placed for the search). Bodies with a list against an older build, or moved farther,
    /// are searched again (boxes and idlers through the cell grid, planes by a scan). Extra
    /// candidates change nothing: a key apart gets no force and a cleared history. When the
    /// keys change, each surviving key keeps its contact history.
    fn candidates(&mut self, bodies: &[RigidBody], p: &Particles, nl: &NeighbourList) {
        let half_skin = 0.5 * nl.skin;
        let reach = 2.0 * half_skin;
        let rmax = p.max_radius();
        let ref_pos = nl.ref_pos();
        self.body_cache
            .resize_with(bodies.len(), BodyCache::default);
        let mut changed = self.keys_build != nl.builds;
        for (b, (body, cache)) in bodies.iter().zip(&mut self.body_cache).enumerate() {
            cache.placed = body.placed();
            let moved = cache.placed.len() != cache.searched.len()
                || cache
                    .placed
                    .iter()
                    .zip(&cache.searched)
                    .any(|(now, then)| now.displacement(then) > half_skin);
            if cache.build == nl.builds && !moved {
                continue;
            }
            changed = true;
            cache.keys.clear();
            for (s, shape) in cache.placed.iter().enumerate() {
                let key = (b as u32, s as u32);
                let near = |i: u32| {
                    let iu = i as usize;
                    shape.within(ref_pos[iu], p.radius[iu] + reach)
                };
                match shape.bounds(rmax + reach) {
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
            cache.searched.clone_from(&cache.placed);
        }
        if !changed {
            return;
        }
        let old_keys = std::mem::take(&mut self.keys);
        let old_hist = std::mem::take(&mut self.history);
        for c in &self.body_cache {
            self.keys.extend_from_slice(&c.keys);
        }
        self.keys.sort_unstable();
        self.history = self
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

    /// Evaluates every candidate contact of `bodies` with the particles `p` (against the
    /// list `nl`) over the step `dt` s, in parallel (one slot
    /// per key, so histories stay in place while the keys do), and sets each body's force (N)
    /// and torque (N·m), summed in key order; the particles' shares are summed by
    /// [`Self::add_to_particle`].
    pub(super) fn evaluate(
        &mut self,
        bodies: &mut [RigidBody],
        p: &Particles,
        nl: &NeighbourList,
        dt: f64,
    ) {
        self.candidates(bodies, p, nl);
        let placed: Vec<&[Placed]> = self.body_cache.iter().map(|c| &c.placed[..]).collect();
        let shared: &[RigidBody] = bodies;
        let keys = &self.keys;
        self.hits.resize(keys.len(), SurfaceHit::default());
        let chunk = chunk_len(keys.len(), PARTICLE_CHUNK);
        self.hits
            .par_chunks_mut(chunk)
            .zip(self.history.par_chunks_mut(chunk))
            .enumerate()
            .for_each(|(c, (hits, hist))| {
                let base = c * chunk;
                for (o, (hit, history)) in hits.iter_mut().zip(hist.iter_mut()).enumerate() {
                    let key = keys[base + o];
                    let (i, b) = (key.0 as usize, &shared[key.1 as usize]);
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
                    let forces = b.law.evaluate_lanes(&g, &kin, history, dt);
                    *hit = SurfaceHit {
                        touching: true,
                        forces,
                        point: t.point,
                        arm,
                        face: t.face as usize,
                    };
                }
            });
        for b in bodies.iter_mut() {
            b.force = V3::ZERO;
            b.torque = V3::ZERO;
            b.face_force.clear();
            b.face_force.resize(b.shapes.len(), [V3::ZERO; FACES]);
        }
        for (h, key) in self.hits.iter().zip(keys) {
            if !h.touching {
                continue;
            }
            let f = h.forces.force_i;
            let b = &mut bodies[key.1 as usize];
            b.force -= f;
            b.face_force[key.2 as usize][h.face] -= f;
            b.torque += (h.point - b.position).cross(-f) + h.forces.rolling_j;
        }
    }
}
