//! Replacing one track's analytic terramechanics with another soil model, such as a moving
//! DEM sand patch (`terrain::dem::rigs::patch`), the rest of the vehicle unchanged.
//!
//! Each vehicle step the track's module hands its state ([`TrackState`]) to the soil, which
//! returns the load ([`TrackLoad`]) that rapier applies to the module instead of the station
//! model's; the belt's motor is loaded by the load's tractive part, as with the analytic
//! model. Set up with [`crate::Sim::with_track_soil`]; [`dem_drawbar_point`] runs the
//! drawbar-pull rig with one track on a DEM patch.

use std::sync::{Arc, Mutex};

use glam::{Mat3, Vec3};
use rapier3d::prelude::RigidBody;
use terrain::dem::rigs::belt::BeltSpec;
use terrain::dem::rigs::patch::{BeltState, DemPatch, PatchSpec};
use terrain::dem::{Rot3, V3};
use terrain::{ParamError, TrackGeometry};
use vehicle_models::{TRACKS, Track};

use crate::drivetrain::TrackCommand;
use crate::error::SimError;
use crate::experiment::{DrawbarPoint, LoadSteadiness, Setup};
use crate::observer::{Observer, Sample, TrackSample};
use crate::scene::{Scene, v64};
use crate::world::Sim;

/// One track module's state at the start of a vehicle step, world frame, SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackState {
    /// Module origin, m.
    pub position_m: [f64; 3],
    /// Module orientation, unit quaternion (x, y, z, w).
    pub rotation_xyzw: [f64; 4],
    /// Module centre of mass, m.
    pub com_m: [f64; 3],
    /// Velocity of the centre of mass, m/s.
    pub velocity_m_s: [f64; 3],
    /// Angular velocity, rad/s.
    pub angular_velocity_rad_s: [f64; 3],
    /// Belt speed u (the ground run moves backward along the module at u), m/s.
    pub belt_speed_m_s: f64,
    /// Depth of the belt's ground run below the module origin, m.
    pub belt_depth_m: f64,
    /// Belt geometry (width, contact length, grousers).
    pub geometry: TrackGeometry,
}

impl TrackState {
    /// The state of module `rb` with its belt of `geometry` running at `belt_speed_m_s`, m/s,
    /// its ground run `belt_depth_m` m below the module origin.
    pub(crate) fn of(
        rb: &RigidBody,
        belt_speed_m_s: f64,
        geometry: &TrackGeometry,
        belt_depth_m: f32,
    ) -> Self {
        let p = rb.position();
        let q = p.rotation;
        Self {
            position_m: v64(p.translation),
            rotation_xyzw: [q.x, q.y, q.z, q.w].map(f64::from),
            com_m: v64(rb.center_of_mass()),
            velocity_m_s: v64(rb.linvel()),
            angular_velocity_rad_s: v64(rb.angvel()),
            belt_speed_m_s,
            belt_depth_m: f64::from(belt_depth_m),
            geometry: *geometry,
        }
    }

    /// The module's forward axis, world frame.
    pub fn forward(&self) -> [f64; 3] {
        let m = self.matrix();
        [m.x_axis.x, m.x_axis.y, m.x_axis.z].map(f64::from)
    }

    fn matrix(&self) -> Mat3 {
        let [x, y, z, w] = self.rotation_xyzw.map(|v| v as f32);
        Mat3::from_quat(glam::Quat::from_xyzw(x, y, z, w))
    }

    /// The middle of the ground run on the belt surface, m.
    pub fn ground_run_centre(&self) -> [f64; 3] {
        let m = self.matrix();
        let down = m * Vec3::new(0.0, 0.0, -(self.belt_depth_m as f32));
        [0, 1, 2].map(|k| self.position_m[k] + f64::from(down[k]))
    }
}

/// The soil's load on one track for one vehicle step, world frame, SI units.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrackLoad {
    /// Force on the module, N.
    pub force_n: [f64; 3],
    /// Torque about the module's centre of mass, N·m.
    pub torque_nm: [f64; 3],
    /// Force along the module's forward axis, N: loads the belt motor and is reported as
    /// the track's tractive force.
    pub tractive_n: f64,
    /// Normal load the soil carries, N.
    pub normal_n: f64,
    /// Sinkage of the belt below the undisturbed surface, m.
    pub sinkage_m: f64,
}

/// A soil model for one track.
pub trait TrackSoil {
    /// Advances the soil over `dt_s` s with the track moving as `state` says and returns its
    /// mean load over the step.
    fn step(&mut self, state: &TrackState, dt_s: f64) -> TrackLoad;

    /// Particle positions (m), radii (m) and speeds (m/s) for recorders, if the model has any.
    fn particles(&self) -> Option<terrain::dem::ParticleSnapshot> {
        None
    }
}

fn v3(a: [f64; 3]) -> V3 {
    V3::new(a[0], a[1], a[2])
}

/// [`TrackSoil`] on a [`DemPatch`]: the module's ground run as the patch's belt.
#[derive(Debug, Clone)]
pub struct DemTrackSoil {
    /// The patch.
    pub patch: DemPatch,
    /// The last load's DEM sub-step count (0 before the first step).
    pub substeps: usize,
}

impl DemTrackSoil {
    /// A patch of `scale` × 3 mm particles (Table 1 sand) under a track of `geometry` whose
    /// ground-run centre starts at `centre_m`, m (world, heading +x).
    pub fn new(
        geometry: &TrackGeometry,
        scale: f64,
        centre_m: [f64; 3],
    ) -> Result<Self, ParamError> {
        let belt = belt_of(geometry);
        let spec = PatchSpec::for_belt(&belt, scale)?;
        Ok(Self {
            patch: DemPatch::new(&spec, belt, v3(centre_m))?,
            substeps: 0,
        })
    }
}

/// The belt of a track: its contact length and width, its grousers (the grouser base d as
/// their thickness), and a 50 mm plate.
pub fn belt_of(g: &TrackGeometry) -> BeltSpec {
    BeltSpec {
        length_m: g.length_m,
        width_m: g.width_m,
        grouser_height_m: g.grouser.height_m,
        grouser_spacing_m: g.grouser.spacing_m.min(g.length_m),
        grouser_thickness_m: g.grouser.base_m.clamp(1e-3, g.grouser.spacing_m),
        v_angle_rad: g.grouser.v_angle_rad.min(80f64.to_radians()),
        plate_thickness_m: 0.05,
    }
}

impl TrackSoil for DemTrackSoil {
    fn step(&mut self, state: &TrackState, dt_s: f64) -> TrackLoad {
        let m = state.matrix();
        let col = |c: Vec3| V3::new(f64::from(c.x), f64::from(c.y), f64::from(c.z));
        let (cx, cy, cz) = (col(m.x_axis), col(m.y_axis), col(m.z_axis));
        // Rot3 holds rows; the module's axes are the matrix columns.
        let rotation = Rot3 {
            rows: [
                V3::new(cx.x, cy.x, cz.x),
                V3::new(cx.y, cy.y, cz.y),
                V3::new(cx.z, cy.z, cz.z),
            ],
        };
        let centre = v3(state.ground_run_centre());
        let com = v3(state.com_m);
        let w = v3(state.angular_velocity_rad_s);
        let belt = BeltState {
            centre,
            rotation,
            velocity: v3(state.velocity_m_s) + w.cross(centre - com),
            angular_velocity: w,
            belt_speed_m_s: state.belt_speed_m_s,
        };
        let Ok(load) = self.patch.step(&belt, dt_s) else {
            return TrackLoad::default();
        };
        self.substeps = load.substeps;
        let f = v3(load.force_n);
        let torque = v3(load.torque_nm) + (centre - com).cross(f);
        TrackLoad {
            force_n: load.force_n,
            torque_nm: torque.to_array(),
            tractive_n: load.tractive_n,
            normal_n: load.normal_n,
            sinkage_m: load.sinkage_m,
        }
    }

    fn particles(&self) -> Option<terrain::dem::ParticleSnapshot> {
        Some(self.patch.world().snapshot())
    }
}

/// A soil model shared between the simulation and its owner (who reads it between steps,
/// e.g. a recorder drawing the particles); cloning shares the same model.
#[derive(Debug, Clone)]
pub struct SharedTrackSoil<S>(Arc<Mutex<S>>);

impl<S> SharedTrackSoil<S> {
    /// Shares `soil`.
    pub fn new(soil: S) -> Self {
        Self(Arc::new(Mutex::new(soil)))
    }

    /// Calls `f` with the model (a poisoned lock is recovered: the model has no invariant a
    /// panic elsewhere could break).
    pub fn with<R>(&self, f: impl FnOnce(&mut S) -> R) -> R {
        let mut g = self
            .0
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        f(&mut g)
    }
}

impl<S: TrackSoil> TrackSoil for SharedTrackSoil<S> {
    fn step(&mut self, state: &TrackState, dt_s: f64) -> TrackLoad {
        self.with(|s| s.step(state, dt_s))
    }

    fn particles(&self) -> Option<terrain::dem::ParticleSnapshot> {
        self.with(|s| s.particles())
    }
}

/// A DEM patch under one track of the drawbar-pull rig (mission files'
/// `[drawbar_pull.dem_patch]`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DemPatchOptions {
    /// The patched track: `"fl"` (default), `"fr"`, `"rl"` or `"rr"` (or its vehicle-order
    /// index 0–3).
    #[serde(default = "default_track")]
    pub track: Track,
    /// Particle radius over Table 1's 3 mm (coarse graining), ≥ 1.
    #[serde(default = "default_scale")]
    pub scale: f64,
}

fn default_track() -> Track {
    Track::Fl
}

fn default_scale() -> f64 {
    5.0
}

/// `sim::experiment::drawbar_point`, or with `patch` [`dem_drawbar_point`], which also
/// returns the patched against the analytic track and reports it to `observer` as an event.
pub fn drawbar_point_with(
    setup: &Setup,
    slip: f64,
    belt_speed: f64,
    settle_s: f64,
    measure_s: f64,
    patch: Option<&DemPatchOptions>,
    observer: &mut dyn Observer,
) -> Result<(DrawbarPoint, Option<PatchedDrawbarPoint>), SimError> {
    let Some(o) = patch else {
        let point = crate::experiment::drawbar_point(
            setup, slip, belt_speed, settle_s, measure_s, observer,
        )?;
        return Ok((point, None));
    };
    let t0 = std::time::Instant::now();
    let p = dem_drawbar_point(
        setup, slip, belt_speed, settle_s, measure_s, o.track, o.scale, observer,
    )?;
    let text = format!(
        "slip {slip}: DEM-patched track {} tractive {:.0} N (normal {:.0} N, sinkage {:.1} mm), \
         analytic track {} tractive {:.0} N (normal {:.0} N); {} particles, {} DEM sub-steps \
         per step, {:.1} s wall",
        o.track,
        p.patch_tractive_n,
        p.patch_normal_n,
        p.patch_sinkage_m * 1e3,
        p.analytic_track,
        p.analytic_tractive_n,
        p.analytic_normal_n,
        p.particles,
        p.substeps,
        t0.elapsed().as_secs_f64()
    );
    observer.event(settle_s + measure_s, &text);
    Ok((p.point, Some(p)))
}

/// The gravity ramp and hold of the vehicle's initial settling, s (as `Setup::sim`).
const SETTLE_RAMP_S: f64 = 0.5;
const SETTLE_HOLD_S: f64 = 0.25;

/// One drawbar-pull point with one track on a DEM patch, and the comparison it is for (means
/// over the measuring window; serialised without the rig's point).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PatchedDrawbarPoint {
    /// The rig's point (whole vehicle, per-track mean), as `drawbar_point` reports it.
    #[serde(skip)]
    pub point: DrawbarPoint,
    /// Commanded slip.
    pub slip: f64,
    /// The track on the patch.
    pub track: Track,
    /// Mean tractive force of the patched track, N.
    pub patch_tractive_n: f64,
    /// The analytic track compared: its side partner ([`Track::side_partner`]).
    pub analytic_track: Track,
    /// Mean tractive force of the analytic track, N.
    pub analytic_tractive_n: f64,
    /// Mean normal load of the patched track, N.
    pub patch_normal_n: f64,
    /// Mean normal load of the compared analytic track, N.
    pub analytic_normal_n: f64,
    /// Mean sinkage of the patched track, m.
    pub patch_sinkage_m: f64,
    /// Particles in the patch at the end.
    pub particles: usize,
    /// DEM sub-steps per vehicle step.
    pub substeps: usize,
}

/// Averages the rig's force and the two compared tracks over a window.
struct PatchWindow<'a> {
    inner: &'a mut dyn Observer,
    from_s: f64,
    patched: Track,
    analytic: Track,
    n: usize,
    /// Rig force x, hull speed x, mean belt speed, mean sinkage, mean normal load, patched
    /// tractive, analytic tractive, patched normal, patched sinkage, analytic normal.
    sums: [f64; 10],
    steadiness: LoadSteadiness,
}

impl PatchWindow<'_> {
    fn mean(&self, k: usize) -> f64 {
        self.sums[k] / self.n.max(1) as f64
    }
}

impl Observer for PatchWindow<'_> {
    fn record(&mut self, s: &Sample) {
        self.inner.record(s);
        if s.time_s <= self.from_s {
            return;
        }
        let (p, a) = (&s.tracks[self.patched], &s.tracks[self.analytic]);
        let mean = |f: fn(&TrackSample) -> f64| s.tracks.iter().map(f).sum::<f64>() / TRACKS as f64;
        let add = [
            s.terrain_force_x_n,
            s.velocity_m_s[0],
            mean(|t| t.belt_speed_m_s),
            mean(|t| t.sinkage_m),
            mean(|t| t.normal_n),
            p.tractive_n,
            a.tractive_n,
            p.normal_n,
            p.sinkage_m,
            a.normal_n,
        ];
        self.n += 1;
        self.steadiness.add(s);
        for (acc, v) in self.sums.iter_mut().zip(add) {
            *acc += v;
        }
    }

    fn scene_due(&self) -> Option<f64> {
        self.inner.scene_due()
    }

    fn record_scene(&mut self, scene: &Scene<'_>) {
        self.inner.record_scene(scene);
    }

    fn event(&mut self, time_s: f64, text: &str) {
        self.inner.event(time_s, text);
    }

    fn stop_requested(&self) -> Option<String> {
        self.inner.stop_requested()
    }
}

/// Runs the drawbar-pull rig (as `sim::experiment::drawbar_point`: settle, belts at
/// `belt_speed` m/s, carriage at (1 − `slip`)·`belt_speed`, mean over `measure_s` after
/// `settle_s`, s) with track `track` on a DEM patch of `scale` × 3 mm particles, comparing
/// its tractive force with the analytic track at the other end of the same side
/// ([`Track::side_partner`]: fl ↔ rl, fr ↔ rr).
#[allow(clippy::too_many_arguments)]
pub fn dem_drawbar_point(
    setup: &Setup,
    slip: f64,
    belt_speed: f64,
    settle_s: f64,
    measure_s: f64,
    track: Track,
    scale: f64,
    observer: &mut dyn Observer,
) -> Result<PatchedDrawbarPoint, SimError> {
    let bad = |what: String| SimError::Diverged { time_s: 0.0, what };
    // `Sim::new` at [0, 0] on the flat bed (surface z = 0) puts each ground run's centre
    // under its pivot, on the surface.
    let pivot = setup.vehicle.tracks[track].pivot_m;
    let soil = DemTrackSoil::new(&setup.geometry, scale, [pivot[0], pivot[1], 0.0])
        .map_err(|e| bad(format!("DEM patch under track {track}: {e}")))?;
    let shared = SharedTrackSoil::new(soil);
    let mut sim = Sim::new(
        &setup.vehicle,
        setup.geometry,
        setup.bed(belt_speed * (settle_s + measure_s)),
        0.0,
        [0.0, 0.0],
        setup.config,
    )
    .with_track_soil(track, Box::new(shared.clone()));
    let context = |e: SimError| e.during(&format!("drawbar-pull rig at slip {slip}"));
    sim.settle(SETTLE_RAMP_S, SETTLE_HOLD_S).map_err(context)?;
    sim.command([TrackCommand::Speed(belt_speed); TRACKS]);
    sim.attach_rig((1.0 - slip) * belt_speed);
    let analytic = track.side_partner();
    let mut w = PatchWindow {
        inner: observer,
        from_s: settle_s,
        patched: track,
        analytic,
        n: 0,
        sums: [0.0; 10],
        steadiness: LoadSteadiness::default(),
    };
    sim.run(settle_s + measure_s, &mut w).map_err(context)?;
    let (particles, substeps) = shared.with(|s| (s.patch.world().particles.len(), s.substeps));
    Ok(PatchedDrawbarPoint {
        point: DrawbarPoint {
            slip,
            measured_slip: 1.0 - w.mean(1) / w.mean(2),
            drawbar_pull_n: w.mean(0) / TRACKS as f64,
            sinkage_m: w.mean(3),
            normal_n: w.mean(4),
            normal_load_cv: w.steadiness.cv(),
        },
        slip,
        track,
        patch_tractive_n: w.mean(5),
        analytic_track: analytic,
        analytic_tractive_n: w.mean(6),
        patch_normal_n: w.mean(7),
        analytic_normal_n: w.mean(9),
        patch_sinkage_m: w.mean(8),
        particles,
        substeps,
    })
}
