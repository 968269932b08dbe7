//! A track on its analytic soil that runs on a DEM patch over a stretch of its route (the
//! beach tow's `[beach_tow.dem_patch]`): the patch is laid under the track when its ground-run
//! centre enters the stretch and dropped once it has left.
//!
//! The hand-over, both ways, is a linear blend over [`HANDOVER_S`]: the load is
//! (1 − a)·analytic + a·patch with a going 0 → 1 after entry and 1 → 0 after the exit, both
//! models stepping meanwhile, so the track's load never jumps. The patch is one freshly filled
//! slab (settled 0.2 s in its own bin, `PatchSpec::for_belt`) laid in a lane frame
//! ([`super::lane`]) with its sand surface a quarter particle radius below the grouser tips of
//! the track as it stands, sunk into the analytic bed: the vehicle's pose is continuous, and
//! the DEM's own sinkage is counted from that surface, as the analytic sinkage is from the
//! undisturbed one (the patch sits lower in the world by the analytic sinkage at entry, the
//! reported `laid_depth_m`). The track's reported sinkage stays the world one (below the
//! undisturbed terrain), continuous at both hand-overs.

use std::collections::VecDeque;
use std::sync::{Arc, Mutex, PoisonError};
use std::time::Instant;

use serde::Serialize;
use terrain::dem::ParticleSnapshot;
use terrain::dem::rigs::patch::LaneSize;
use terrain::heightfield::Heightfield;
use vehicle_models::Track;

use super::dem_patch::DemPatchSoil;
use super::lane::LaneFrame;
use super::{SoilError, SoilModel, TrackLoad, TrackState};
use crate::scene::StationForce;

/// Duration of each hand-over blend, s.
pub const HANDOVER_S: f64 = 0.25;
/// Window of the analytic track's load before the entry compared with the patch's, s.
pub const BEFORE_S: f64 = 2.0;

/// Where and how a track runs on a patch, SI units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StretchSpec {
    /// The track.
    pub track: Track,
    /// The stretch: world x of the ground-run centre from, to, m.
    pub x_m: [f64; 2],
    /// Particle radius over Table 1's 3 mm.
    pub scale: f64,
    /// Fill seed of each patch laid.
    pub seed: u64,
    /// Size of each patch's lane.
    pub lane: LaneSize,
    /// Radius of the belt's idlers, m (the sidecar's sprocket radius).
    pub idler_radius_m: f64,
}

/// Means of a track's load over a stretch of time.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct LoadMeans {
    /// Net tractive force along the track, N.
    pub tractive_n: f64,
    /// Normal load, N.
    pub normal_n: f64,
    /// Sinkage, m (analytic: below the undisturbed surface; patch: below its own sand surface).
    pub sinkage_m: f64,
    /// Time averaged over, s.
    pub seconds: f64,
}

/// Time integrals of a track's load, for [`LoadMeans`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct LoadSums(LoadMeans);

impl LoadSums {
    fn add(&mut self, l: &TrackLoad, dt: f64) {
        let m = &mut self.0;
        m.tractive_n += l.tractive_n * dt;
        m.normal_n += l.normal_n * dt;
        m.sinkage_m += l.sinkage_m * dt;
        m.seconds += dt;
    }

    fn means(&self) -> LoadMeans {
        let m = self.0;
        let k = if m.seconds > 0.0 {
            1.0 / m.seconds
        } else {
            0.0
        };
        LoadMeans {
            tractive_n: m.tractive_n * k,
            normal_n: m.normal_n * k,
            sinkage_m: m.sinkage_m * k,
            seconds: m.seconds,
        }
    }
}

/// The visits of a [`PatchStretch`], shared with whoever reads them during or after the run
/// (the one under way as measured so far); cloning shares the same log.
#[derive(Debug, Clone, Default)]
pub struct VisitLog(Arc<Mutex<Vec<PatchVisit>>>);

impl VisitLog {
    /// Every visit so far.
    pub fn visits(&self) -> Vec<PatchVisit> {
        self.with(|v| v.clone())
    }

    // A poisoned lock is recovered: a log has no invariant a panic elsewhere could break.
    fn with<R>(&self, f: impl FnOnce(&mut Vec<PatchVisit>) -> R) -> R {
        f(&mut self.0.lock().unwrap_or_else(PoisonError::into_inner))
    }
}

/// One pass of a track over its patch: where, what the patch measured against the analytic
/// track just before, how the track moved in its lane and what it cost, SI units.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PatchVisit {
    /// The track.
    pub track: Track,
    /// The stretch (ground-run centre x from, to), m.
    pub stretch_x_m: [f64; 2],
    /// Particle radius over Table 1's 3 mm.
    pub scale: f64,
    /// Fill seed of the patch.
    pub seed: u64,
    /// Particle radius, m.
    pub particle_radius_m: f64,
    /// Ground-run centre x at entry, m.
    pub entry_x_m: f64,
    /// Ground-run centre x where the patch was dropped (`None`: still on it at the end), m.
    pub exit_x_m: Option<f64>,
    /// Depth of the patch's sand surface below the undisturbed terrain, m.
    pub laid_depth_m: f64,
    /// Sand depth of the patch's lane, m.
    pub lane_depth_m: f64,
    /// Width of the patch's lane, wall to wall, m.
    pub lane_width_m: f64,
    /// Sand behind and ahead of the ground run's centre (`DemPatch::reach_m`), m.
    pub lane_reach_m: [f64; 2],
    /// The analytic track's load over the last [`BEFORE_S`] before the entry.
    pub analytic_before: LoadMeans,
    /// The patch's load after the entry blend until the exit (sinkage below its own surface).
    pub patch: LoadMeans,
    /// Sinkage below the patch's sand surface as the ground run left the stretch (or at the
    /// end), m.
    pub final_patch_sinkage_m: f64,
    /// Particles: most at once.
    pub particles_max: usize,
    /// Particles added and removed by recycling.
    pub recycled: (usize, usize),
    /// DEM sub-steps per vehicle step (the last step's).
    pub substeps: usize,
    /// Largest |yaw rate| of the track on the patch, rad/s.
    pub max_abs_yaw_rate_rad_s: f64,
    /// Mean |yaw rate| of the track on the patch, rad/s.
    pub mean_abs_yaw_rate_rad_s: f64,
    /// Largest sideways drift of the ground run in its lane, m.
    pub max_lateral_drift_m: f64,
    /// Steepest terrain slope under the track on the patch, degrees.
    pub max_slope_deg: f64,
    /// Simulated time on the patch, blends included, s.
    pub sim_s: f64,
    /// Wall clock of the fill, s.
    pub fill_wall_s: f64,
    /// Wall clock of the patch's steps, s.
    pub step_wall_s: f64,
    /// Step wall clock per simulated second on the patch, s/s.
    pub wall_s_per_sim_s: f64,
}

/// The patch under the track and its lane while it is on it.
#[derive(Debug)]
struct OnPatch {
    soil: DemPatchSoil,
    lane: LaneFrame,
    /// Half the lane's room beside the belt: the largest sideways drift allowed, m.
    drift_limit_m: f64,
    /// Time since entry, s.
    on_s: f64,
    /// Time since the ground run left the stretch, s.
    out_s: Option<f64>,
    /// Loads with the patch carrying all (after the entry blend, before the exit).
    loads: LoadSums,
    /// Sum of |yaw rate|·dt, rad.
    yaw_sum: f64,
    visit: PatchVisit,
}

impl OnPatch {
    /// The patch's share of the load this step.
    fn share(&self, dt: f64) -> f64 {
        match self.out_s {
            Some(out) => (1.0 - (out + dt) / HANDOVER_S).max(0.0),
            None => ((self.on_s + dt) / HANDOVER_S).min(1.0),
        }
    }

    /// The patch's load on the track in `state`, world frame with the world sinkage (below
    /// the undisturbed terrain), and the sinkage below the patch's own sand surface, m.
    fn step(
        &mut self,
        state: &TrackState,
        bed: &mut Heightfield,
        dt: f64,
    ) -> Result<(TrackLoad, f64), SoilError> {
        let t0 = Instant::now();
        let lane_state = self.lane.to_lane(state, bed)?;
        let drift = self.lane.centre_lane()[1].abs();
        if drift > self.drift_limit_m {
            return Err(SoilError(format!(
                "the track drifted {drift:.3} m sideways in its lane, more than half the \
                 {:.3} m of sand beside its belt",
                2.0 * self.drift_limit_m
            )));
        }
        let load = self.soil.step(&lane_state, bed, dt)?;
        let v = &mut self.visit;
        v.step_wall_s += t0.elapsed().as_secs_f64();
        v.sim_s += dt;
        v.substeps = self.soil.substeps;
        v.particles_max = v.particles_max.max(self.soil.patch.world().particles.len());
        v.recycled = self.soil.patch.recycled();
        let yaw = state.angular_velocity_rad_s[2].abs();
        v.max_abs_yaw_rate_rad_s = v.max_abs_yaw_rate_rad_s.max(yaw);
        self.yaw_sum += yaw * dt;
        v.max_lateral_drift_m = v.max_lateral_drift_m.max(drift);
        v.max_slope_deg = v.max_slope_deg.max(self.lane.slope_deg());
        if self.out_s.is_none() {
            v.final_patch_sinkage_m = load.sinkage_m;
        }
        let height = self.lane.centre_lane()[2] + self.lane.entry_height_m();
        let world = TrackLoad {
            force_n: self.lane.vector_to_world(load.force_n),
            torque_nm: self.lane.vector_to_world(load.torque_nm),
            sinkage_m: -height,
            ..load
        };
        Ok((world, load.sinkage_m))
    }

    /// The visit as measured so far.
    fn report(&self) -> PatchVisit {
        let mut v = self.visit.clone();
        v.patch = self.loads.means();
        v.mean_abs_yaw_rate_rad_s = self.yaw_sum / v.sim_s.max(f64::MIN_POSITIVE);
        v.wall_s_per_sim_s = v.step_wall_s / v.sim_s.max(f64::MIN_POSITIVE);
        v
    }
}

/// [`SoilModel`] of a track on `analytic` soil that runs on a DEM patch over a stretch.
pub struct PatchStretch {
    analytic: Box<dyn SoilModel + Send>,
    spec: StretchSpec,
    on: Option<OnPatch>,
    /// The analytic loads of the last [`BEFORE_S`] off the patch, with their steps.
    before: VecDeque<(TrackLoad, f64)>,
    log: VisitLog,
}

impl PatchStretch {
    /// The track of `spec` on `analytic` soil, on a patch over `spec.x_m`.
    pub fn new(analytic: Box<dyn SoilModel + Send>, spec: StretchSpec) -> Self {
        Self {
            analytic,
            spec,
            on: None,
            before: VecDeque::new(),
            log: VisitLog::default(),
        }
    }

    /// The log of its passes over the patch (shared: read it after the model has gone into
    /// the simulation).
    pub fn log(&self) -> VisitLog {
        self.log.clone()
    }

    fn inside(&self, state: &TrackState) -> bool {
        let x = state.ground_run_centre()[0];
        (self.spec.x_m[0]..=self.spec.x_m[1]).contains(&x)
    }

    /// Lays a patch under the track in `state`.
    fn enter(&self, state: &TrackState, bed: &Heightfield) -> Result<OnPatch, SoilError> {
        let t0 = Instant::now();
        let lane = LaneFrame::at_entry(state, bed);
        let geometry = &state.geometry;
        let soil = DemPatchSoil::new(
            geometry,
            self.spec.idler_radius_m,
            self.spec.scale,
            self.spec.seed,
            self.spec.lane,
            lane.centre_lane(),
        )?;
        let spec = soil.patch.spec();
        let width = spec.width_m;
        let visit = PatchVisit {
            track: self.spec.track,
            stretch_x_m: self.spec.x_m,
            scale: self.spec.scale,
            seed: self.spec.seed,
            particle_radius_m: terrain::dem::CoarseGraining::table1(self.spec.scale)?.radius(),
            entry_x_m: state.ground_run_centre()[0],
            exit_x_m: None,
            laid_depth_m: -(lane.entry_height_m() + soil.patch.surface_z()),
            lane_depth_m: spec.depth_m,
            lane_width_m: width,
            lane_reach_m: soil.patch.reach_m(),
            analytic_before: self
                .before
                .iter()
                .fold(LoadSums::default(), |mut m, (l, dt)| {
                    m.add(l, *dt);
                    m
                })
                .means(),
            patch: LoadMeans::default(),
            final_patch_sinkage_m: 0.0,
            particles_max: soil.patch.world().particles.len(),
            recycled: (0, 0),
            substeps: 0,
            max_abs_yaw_rate_rad_s: 0.0,
            mean_abs_yaw_rate_rad_s: 0.0,
            max_lateral_drift_m: 0.0,
            max_slope_deg: lane.slope_deg(),
            sim_s: 0.0,
            fill_wall_s: t0.elapsed().as_secs_f64(),
            step_wall_s: 0.0,
            wall_s_per_sim_s: 0.0,
        };
        Ok(OnPatch {
            soil,
            lane,
            drift_limit_m: 0.25 * (width - geometry.width_m),
            on_s: 0.0,
            out_s: None,
            loads: LoadSums::default(),
            yaw_sum: 0.0,
            visit,
        })
    }
}

/// `a`·`p` + (1 − `a`)·`q`, component-wise.
fn blend3(a: f64, p: [f64; 3], q: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|k| a * p[k] + (1.0 - a) * q[k])
}

fn blend(a: f64, p: &TrackLoad, q: &TrackLoad) -> TrackLoad {
    let mix = |x: f64, y: f64| a * x + (1.0 - a) * y;
    TrackLoad {
        force_n: blend3(a, p.force_n, q.force_n),
        torque_nm: blend3(a, p.torque_nm, q.torque_nm),
        tractive_n: mix(p.tractive_n, q.tractive_n),
        belt_force_n: mix(p.belt_force_n, q.belt_force_n),
        normal_n: mix(p.normal_n, q.normal_n),
        sinkage_m: mix(p.sinkage_m, q.sinkage_m),
    }
}

impl SoilModel for PatchStretch {
    fn name(&self) -> &'static str {
        if self.on.is_some() {
            "DEM patch"
        } else {
            self.analytic.name()
        }
    }

    fn step(
        &mut self,
        state: &TrackState,
        bed: &mut Heightfield,
        dt_s: f64,
    ) -> Result<TrackLoad, SoilError> {
        let inside = self.inside(state);
        match &mut self.on {
            None if inside => {
                let on = self.enter(state, bed)?;
                self.log.with(|v| v.push(on.report()));
                self.on = Some(on);
            }
            Some(o) if !inside && o.out_s.is_none() => {
                o.out_s = Some(0.0);
                o.visit.exit_x_m = Some(state.ground_run_centre()[0]);
            }
            _ => {}
        }
        let load = match &mut self.on {
            None => {
                let load = self.analytic.step(state, bed, dt_s)?;
                self.before.push_back((load, dt_s));
                while self.before.len() as f64 * dt_s > BEFORE_S {
                    self.before.pop_front();
                }
                load
            }
            Some(o) => {
                let a = o.share(dt_s);
                let (p, own_sinkage) = o.step(state, bed, dt_s)?;
                let load = if a < 1.0 {
                    blend(a, &p, &self.analytic.step(state, bed, dt_s)?)
                } else {
                    // The patch's means with its own sinkage (below its sand surface).
                    let own = TrackLoad {
                        sinkage_m: own_sinkage,
                        ..p
                    };
                    o.loads.add(&own, dt_s);
                    p
                };
                o.on_s += dt_s;
                let report = o.report();
                self.log.with(|v| v.last_mut().map(|last| *last = report));
                if let Some(out) = &mut o.out_s {
                    *out += dt_s;
                    if *out >= HANDOVER_S {
                        self.on = None;
                        self.before.clear();
                    }
                }
                load
            }
        };
        Ok(load)
    }

    fn stations(&self) -> &[StationForce] {
        match self.on {
            None => self.analytic.stations(),
            Some(_) => &[],
        }
    }

    fn surface_normal(&self) -> [f64; 3] {
        match &self.on {
            None => self.analytic.surface_normal(),
            Some(o) => o.lane.normal(),
        }
    }

    /// The patch's particles in the world, drawn along the track's present heading.
    fn particles(&self) -> Option<ParticleSnapshot> {
        let o = self.on.as_ref()?;
        let mut s = o.soil.particles()?;
        for p in &mut s.positions_m {
            *p = o.lane.point_to_world(p.map(f64::from)).map(|c| c as f32);
        }
        Some(s)
    }

    /// The patch's sand in the world: the corners (x, y) of the lane's particles' extent.
    fn footprint(&self) -> Option<[[f64; 2]; 4]> {
        let o = self.on.as_ref()?;
        let pos = &o.soil.patch.world().particles.pos;
        let (mut lo, mut hi) = ([f64::MAX; 2], [f64::MIN; 2]);
        for p in pos {
            for (k, c) in [p.x, p.y].into_iter().enumerate() {
                lo[k] = lo[k].min(c);
                hi[k] = hi[k].max(c);
            }
        }
        if pos.is_empty() {
            return None;
        }
        let z = o.lane.centre_lane()[2];
        let corner = |x: f64, y: f64| {
            let w = o.lane.point_to_world([x, y, z]);
            [w[0], w[1]]
        };
        Some([
            corner(lo[0], lo[1]),
            corner(hi[0], lo[1]),
            corner(hi[0], hi[1]),
            corner(lo[0], hi[1]),
        ])
    }
}
