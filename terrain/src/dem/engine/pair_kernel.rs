//! The pair kernel: the force and torques of every listed particle–particle pair.
//!
//! Touching pairs are evaluated four at a time on AVX lanes where the CPU has them and one
//! at a time otherwise, with the same bits (see `lanes`).

use rayon::prelude::*;

use super::chunks::{PARTICLE_CHUNK, chunk_len};
use super::contact::{ContactLaw, Geometry, History, Kinematics};
use super::grid::NeighbourList;
#[cfg(target_arch = "x86_64")]
use super::lanes::F64x4;
use super::lanes::Lane;
use super::params::RollingModel;
use super::particle::Particles;
use super::vec3::{V3, Vec3};

/// Pairs per parallel work item at most (also the size of a chunk's touching-pair list).
const PAIR_CHUNK: usize = 2048;

/// Force and torques one pair contributes, stored so each particle sums its own in order.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct PairOut<T = f64> {
    /// Force on i, N (j receives its negative).
    pub(super) force_i: Vec3<T>,
    /// Torque on i, N·m.
    pub(super) torque_i: Vec3<T>,
    /// Torque on j, N·m.
    pub(super) torque_j: Vec3<T>,
    /// Constant-torque rolling bound on i, N·m (see `Forces::rolling_cap_i`).
    pub(super) cap_i: T,
    /// Constant-torque rolling bound on j, N·m.
    pub(super) cap_j: T,
}

/// What the contact kernels read of one particle at the current half step, packed into two
/// cache lines so that a pair reads four lines instead of one in each of twelve arrays.
/// Generic over lanes so that four particles' states can sit side by side in AVX lanes.
#[derive(Debug, Clone, Copy, Default)]
#[repr(C, align(64))]
pub(super) struct PairState<T = f64> {
    /// Centre, m.
    pos: Vec3<T>,
    /// Velocity, m/s.
    vel: Vec3<T>,
    /// Angular velocity, rad/s.
    omega: Vec3<T>,
    /// Radius, m.
    radius: T,
    /// Mass, kg.
    mass: T,
    /// Moment of inertia, kg·m².
    inertia: T,
}

// Twelve f64 and nothing else, so a record reads as three rows of four (the cache-line
// alignment pads it to 128 bytes).
const _: () = assert!(std::mem::size_of::<PairState>() == 16 * 8);
const _: () = assert!(std::mem::offset_of!(PairState, inertia) == 11 * 8);

impl PairState {
    /// A particle at `pos` (m) with velocity `vel` (m/s), angular velocity `omega` (rad/s),
    /// `radius` (m), `mass` (kg) and `inertia` (kg·m²).
    pub(super) fn new(pos: V3, vel: V3, omega: V3, radius: f64, mass: f64, inertia: f64) -> Self {
        Self {
            pos,
            vel,
            omega,
            radius,
            mass,
            inertia,
        }
    }

    /// The record's fields as three rows of four f64: (pos, vel.x), (vel.y, vel.z, ω.x, ω.y),
    /// (ω.z, radius, mass, inertia).
    #[cfg(target_arch = "x86_64")]
    fn rows(&self) -> &[[f64; 4]; 3] {
        // SAFETY: `repr(C)` of twelve f64 from offset 0 (`Vec3` is `repr(C)`; the last at
        // offset 88, asserted above), so the first 96 bytes hold no padding and every bit
        // pattern is an f64.
        unsafe { &*(self as *const Self).cast::<[[f64; 4]; 3]>() }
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
        let r2 = F64x4::transpose(rows(2));
        Self {
            pos: Vec3::new(r0[0], r0[1], r0[2]),
            vel: Vec3::new(r0[3], r1[0], r1[1]),
            omega: Vec3::new(r1[2], r1[3], r2[0]),
            radius: r2[1],
            mass: r2[2],
            inertia: r2[3],
        }
    }
}

/// Each listed pair's force and torques into `out` (one slot per pair of `nl`, whose
/// histories advance over `dt` s; pairs of two `held` particles are skipped), in parallel
/// over chunks of pairs (disjoint writes), from the particles packed in `state`; `simd`
/// evaluates touching pairs on AVX lanes.
pub(super) fn pair_forces(
    state: &[PairState],
    held: &[bool],
    law: &ContactLaw,
    dt: f64,
    simd: bool,
    nl: &mut NeighbourList,
    out: &mut Vec<PairOut>,
) {
    let pairs = PairInputs {
        state,
        held,
        law,
        dt,
        elastic_rolling: matches!(law.rolling, RollingModel::ElasticPlastic { .. }),
        avx: simd,
    };
    out.resize(nl.first.len(), PairOut::default());
    let (first, second) = (&nl.first, &nl.second);
    let chunk = chunk_len(first.len(), PAIR_CHUNK);
    nl.history
        .par_chunks_mut(chunk)
        .zip(out.par_chunks_mut(chunk))
        .zip(first.par_chunks(chunk).zip(second.par_chunks(chunk)))
        .for_each(|((hs, outs), (is, js))| pairs.chunk(is, js, hs, outs));
}

/// What every pair of a step reads: the packed states and the contact law.
struct PairInputs<'a> {
    state: &'a [PairState],
    /// Held particles (see `DemWorld::hold`): a pair of two is skipped.
    held: &'a [bool],
    law: &'a ContactLaw,
    /// Time step, s.
    dt: f64,
    elastic_rolling: bool,
    /// Evaluate touching pairs four at a time on AVX lanes (same bits as one at a time).
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    avx: bool,
}

impl PairInputs<'_> {
    /// One chunk of pairs (particles `is[k]`, `js[k]`): a pair of two held particles keeps
    /// its history and its last output (neither moves, and no one sums it); pairs apart get
    /// a cleared history and no force; the touching ones, gathered first so that no lane is
    /// wasted on a pair apart, are evaluated four at a time on AVX lanes where the CPU has
    /// them, the rest one at a time.
    fn chunk(&self, is: &[u32], js: &[u32], hs: &mut [History], outs: &mut [PairOut]) {
        let mut touching = [0u32; PAIR_CHUNK];
        let mut n = 0;
        for (k, ((&i, &j), (h, out))) in is
            .iter()
            .zip(js)
            .zip(hs.iter_mut().zip(outs.iter_mut()))
            .enumerate()
        {
            if self.held[i as usize] && self.held[j as usize] {
                continue;
            }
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
            let (cap_i, cap_j) = (o.cap_i.to_array(), o.cap_j.to_array());
            for l in 0..4 {
                hs[k[l]].tangential = tangential[l];
                if let Some(rolling) = &rolling {
                    hs[k[l]].rolling = rolling[l];
                }
                outs[k[l]] = PairOut {
                    force_i: force_i[l],
                    torque_i: torque_i[l],
                    torque_j: torque_j[l],
                    cap_i: cap_i[l],
                    cap_j: cap_j[l],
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
    let f = law.evaluate_lanes(&g, &kin, h, dt);
    PairOut {
        force_i: f.force_i,
        torque_i: ai.cross(f.force_i) + f.rolling_i,
        torque_j: aj.cross(-f.force_i) + f.rolling_j,
        cap_i: f.rolling_cap_i,
        cap_j: f.rolling_cap_j,
    }
}

/// Packs every particle's state for the contact kernels (see [`PairState`]).
pub(super) fn pack(p: &Particles, out: &mut Vec<PairState>) {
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
