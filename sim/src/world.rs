//! The rapier3d world: hull and four pitching track bodies on a deformable soil bed.
//!
//! Frame: x forward, y left, z up. A uniform slope θ (climbing toward +x) is modelled by tilting
//! gravity to g·(−sin θ, 0, −cos θ) over a level bed, which is the same problem in the slope's
//! frame and keeps the bed a plain grid. A shaped bed (a beach: `Heightfield::with_surface`)
//! works under vertical gravity: each track's contact plane is the surface's tangent plane
//! under its centre and sinkage is measured along the surface normal, so both give the same
//! result on a plane (test `sim/tests/shaped_bed.rs`).
//!
//! Each step the terramechanics runs per station in a tight loop from the bodies' current
//! poses and velocities (explicit in the soil forces), the forces and torques are summed per
//! body and handed to rapier, and rapier advances one fixed step with the joints solved
//! implicitly. Bodies have no colliders: all ground contact is the station model.

use glam::{Quat, Vec3};
use rapier3d::prelude::*;
use terrain::heightfield::Heightfield;
use terrain::{TrackGeometry, resistance};
use vehicle_models::Vehicle;
use vehicle_models::urdf::Inertial;

use crate::belt::{Belt, ContactParams};
use crate::drivetrain::{Motor, TrackCommand};
use crate::observer::{Observer, Sample, TrackSample};
use crate::pipeline::{Pipeline, PipelineError, PipelineNumerics, PipelineSpec};
use crate::scene::{BodyPose, Load, Scene, StationForce, TrackScene};
use crate::water::{BoxHull, Propulsor, Water};

/// Numerical settings.
///
/// The defaults are chosen for speed at a stated accuracy (measured on the drawbar-pull rig,
/// pre and post, i = 0.05–0.5, against dt = 1 ms, 4 iterations, 20 stations):
/// - dt = 4 ms: the soil forces are explicit and the contact's tangent stiffness is bounded
///   for the step ([`contact_stiffness_bound`], ω·dt ≤ 1), so every soil runs stably; against
///   1 ms the steady drawbar pull moves by at most 0.1 % on every preset. The calibrated sand
///   keeps Bekker's sinkage up to 6.9 ms (post, [`bekker_step_limit`]) and runs up to 10 ms.
/// - 2 solver iterations: the joints only carry the hull on its four pivots; more iterations
///   change nothing measurable in steady state.
/// - 10 stations per track: each station's mobilisation is the exact mean over a linear
///   shear-displacement profile, so steady drawbar pull does not depend on the station count
///   (5, 10 and 20 agree within 0.05 %); stations only resolve the pressure distribution.
/// - The terramechanics runs once per rapier step in a tight loop over the stations; the
///   pitch damper is a rapier joint motor, so the solver damps the stiff pitch mode implicitly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimConfig {
    /// Fixed step, s.
    pub dt_s: f64,
    /// Rapier velocity-solver iterations per step.
    pub solver_iterations: usize,
    /// Contact stations per track.
    pub stations: usize,
    /// Contact-law constants.
    pub contact: ContactParams,
    /// Damping of each module's pitch relative to the hull, N·m·s/rad.
    pub pitch_damping_nms: f64,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            dt_s: 0.004,
            solver_iterations: 2,
            stations: 10,
            contact: ContactParams::default(),
            pitch_damping_nms: 2.0e3,
        }
    }
}

/// Why a run stopped early.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// The state became non-finite or ran away.
    #[error("simulation diverged at t = {time_s:.3} s: {what}")]
    Diverged {
        /// Simulated time, s.
        time_s: f64,
        /// What went wrong.
        what: String,
    },
    /// The observer asked the run to stop (a user interrupt): the state is valid up to here.
    #[error("run stopped at t = {time_s:.3} s: {reason}")]
    Stopped {
        /// Simulated time, s.
        time_s: f64,
        /// Why.
        reason: String,
    },
}

impl SimError {
    /// The error inside a named experiment: `context` (such as "drawbar-pull rig at slip 0.3")
    /// heads a divergence's description; a stop passes unchanged.
    pub fn during(self, context: &str) -> Self {
        match self {
            SimError::Diverged { time_s, what } => SimError::Diverged {
                time_s,
                what: format!("{context}: {what}"),
            },
            stopped => stopped,
        }
    }
}

/// The bound on the soil's tangent contact stiffness under a track of `geometry` on `vehicle`
/// at step `dt_s`, s (the linear toe, `Heightfield::set_toe_stiffness`), Pa/m.
///
/// The soil force is explicit in the step, so it is bounded such that a track's heave on it,
/// with the track's share m of the vehicle mass, has ω·dt ≤ 1: K ≤ m/dt² over the contact area.
/// Near-rigid soils reach it (Wong's heavy clays); a soil whose Bekker secant p/z at the
/// track's weight exceeds it sinks more than Bekker's at that step ([`bekker_step_limit`]).
pub fn contact_stiffness_bound(vehicle: &Vehicle, geometry: &TrackGeometry, dt_s: f64) -> f64 {
    vehicle.mass_kg() / 4.0 / (dt_s.powi(2) * geometry.contact_area())
}

/// The largest step, s, at which `soil`'s Bekker secant p/z at the track's weight share stays
/// within [`contact_stiffness_bound`], so that the static sinkage is Bekker's; at larger steps
/// it lies on the linear toe (for n < 1; infinite for n ≥ 1, which has no toe).
pub fn bekker_step_limit(vehicle: &Vehicle, geometry: &TrackGeometry, soil: &terrain::Soil) -> f64 {
    if soil.n() >= 1.0 {
        return f64::INFINITY;
    }
    let m = vehicle.mass_kg() / 4.0;
    let w = m * terrain::GRAVITY;
    let z = resistance::track_sinkage(soil, geometry, w);
    let secant = terrain::track::ground_pressure(geometry, w) / z;
    (m / (geometry.contact_area() * secant)).sqrt()
}

/// Speed above which the state is taken as runaway, m/s (the vehicle tops out near 2 m/s).
const RUNAWAY_SPEED_M_S: f32 = 50.0;
/// Speed of a track in soil contact along the surface normal under it, beyond the free-fall
/// speed √(2·g·z) over its sinkage z, taken as a numerical bounce, m/s.
///
/// A track that sinks legitimately into softer soil (a step from wet to dry sand, 0.5 → 31 mm)
/// can at most fall through its sinkage, the soil only slowing it, so it moves along the
/// normal slower than √(2·g·z); the margin covers the geometric part (a track running at
/// 1 m/s over a 14° crest moves 0.24 m/s off the surface plane under its centre while it
/// pitches over). An unstable step pumps energy into the stiff contact and throws the track
/// off the soil much faster. Tracks out of contact (afloat, airborne) are not checked: there
/// is no soil to bounce on, and the runaway limits still apply.
const BOUNCE_SPEED_M_S: f64 = 0.2;
/// Weight of the newest step in the moving average of normal-load changes (≈ 1/200 steps,
/// long enough that start-up transients average out and only sustained chatter remains).
const CHATTER_SMOOTHING: f64 = 0.005;
/// Mean step-to-step change of a track's normal load, as a fraction of its weight share, taken
/// as an unstable step: a stable run changes it by well under 1 % per step, an unstable one by
/// tens of per cent as the stiff contact pumps energy into the bounce.
const CHATTER_LIMIT: f64 = 0.05;
/// Spin rate taken as runaway, rad/s.
const RUNAWAY_SPIN_RAD_S: f32 = 10.0;

struct TrackBody {
    /// The track's label (`fl`, `fr`, `rl`, `rr`), for messages.
    label: String,
    handle: RigidBodyHandle,
    belt: Belt,
    motor: Motor,
    belt_depth: f32,
    command: TrackCommand,
    sample: TrackSample,
    v_rel: Vec<[f64; 2]>,
    /// Normal load of the previous step, N.
    previous_normal: f64,
    /// Moving average of |ΔN| per step over the track's weight share (chatter), dimensionless.
    chatter: f64,
    contact: Vec<bool>,
    /// Each station's soil force this step (for recorders).
    forces: Vec<StationForce>,
    /// Unit normal of the surface under the track's contact centre this step.
    up: Vec3,
}

/// A vehicle on a soil bed.
pub struct Sim {
    world: PhysicsWorld,
    hull: RigidBodyHandle,
    tracks: Vec<TrackBody>,
    bed: Heightfield,
    config: SimConfig,
    time_s: f64,
    ground_depth: f32,
    /// Weight share of one track, N (the chatter scale).
    track_weight_n: f64,
    /// Whole-vehicle weight, N (the propulsor's afloat share is buoyancy over this).
    weight_n: f64,
    afloat: Option<Afloat>,
    pipeline: Option<Pipeline>,
    /// The drawbar rig's carriage, if attached.
    rig: Option<RigidBodyHandle>,
    sample: Sample,
    /// Soil models replacing a track's terramechanics (`with_track_soil`), by track index.
    track_soil: Vec<Option<Box<dyn crate::track_soil::TrackSoil + Send>>>,
}

/// The hull in water: its buoyant box, the water, and an optional propulsor with its command.
struct Afloat {
    water: Water,
    hull: BoxHull,
    propulsor: Option<Propulsor>,
    command: f64,
}

fn mass_properties(i: &Inertial) -> MassProperties {
    let c = i.com_m;
    let d = i.inertia_kg_m2;
    MassProperties::new(
        Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32),
        i.mass_kg as f32,
        Vec3::new(d[0] as f32, d[1] as f32, d[2] as f32),
    )
}

fn v64(v: Vec3) -> [f64; 3] {
    [f64::from(v.x), f64::from(v.y), f64::from(v.z)]
}

impl Sim {
    /// The vehicle at rest with its hull origin over (x, y), m, belts touching the surface of
    /// `bed`, on a slope `slope_rad` (rad, + climbs toward +x), each track with `geometry`.
    pub fn new(
        vehicle: &Vehicle,
        geometry: TrackGeometry,
        bed: Heightfield,
        slope_rad: f64,
        position: [f64; 2],
        config: SimConfig,
    ) -> Self {
        let mut bed = bed;
        bed.set_toe_stiffness(contact_stiffness_bound(vehicle, &geometry, config.dt_s));
        let mut world = PhysicsWorld::default();
        let g = terrain::GRAVITY as f32;
        world.gravity = Vec3::new(
            -g * slope_rad.sin() as f32,
            0.0,
            -g * slope_rad.cos() as f32,
        );
        world.integration_parameters.dt = config.dt_s as f32;
        world.integration_parameters.num_solver_iterations = config.solver_iterations.max(1);
        let depth = vehicle.sidecar.track.belt_depth_m as f32;
        let ground_depth = -vehicle.tracks[0].pivot_m[2] as f32 + depth;
        // Spawn aligned with the surface under `position`: on a shaped bed (a beach) the
        // vehicle starts tilted with it instead of with its tracks cut into the slope.
        let (z0, [gx, gy]) = bed.surface(position[0], position[1]);
        let tilt = if gx == 0.0 && gy == 0.0 {
            Quat::IDENTITY
        } else {
            Quat::from_rotation_arc(Vec3::Z, Vec3::new(-gx as f32, -gy as f32, 1.0).normalize())
        };
        let base = Vec3::new(position[0] as f32, position[1] as f32, z0 as f32)
            + tilt * Vec3::new(0.0, 0.0, ground_depth);
        let hull = world.insert_body(
            RigidBodyBuilder::dynamic()
                .pose(Pose::from_parts(base, tilt))
                .additional_mass_properties(mass_properties(&vehicle.hull))
                .can_sleep(false),
        );
        let mut tracks = Vec::new();
        for t in &vehicle.tracks {
            let pivot = Vec3::new(
                t.pivot_m[0] as f32,
                t.pivot_m[1] as f32,
                t.pivot_m[2] as f32,
            );
            let handle = world.insert_body(
                RigidBodyBuilder::dynamic()
                    .pose(Pose::from_parts(base + tilt * pivot, tilt))
                    .additional_mass_properties(mass_properties(&t.inertial))
                    .can_sleep(false),
            );
            let (lo, hi) = t.pitch_limits_rad;
            // The pitch damper is a rapier joint motor at zero target speed, so the solver
            // treats it implicitly: it damps the stiff soil pitch mode of the light module
            // at any step, and carries no moment in steady state.
            let joint = RevoluteJointBuilder::new(Vec3::Y)
                .local_anchor1(pivot)
                .local_anchor2(Vec3::ZERO)
                .limits([lo as f32, hi as f32])
                .motor_model(MotorModel::ForceBased)
                .motor_velocity(0.0, config.pitch_damping_nms as f32);
            world.insert_impulse_joint(hull, handle, joint);
            tracks.push(TrackBody {
                label: t.label().to_string(),
                handle,
                belt: Belt::new(geometry, config.stations, &config.contact),
                motor: Motor::new(vehicle.sidecar.drivetrain),
                belt_depth: depth,
                command: TrackCommand::Hold,
                sample: TrackSample::default(),
                v_rel: vec![[0.0; 2]; config.stations.max(1)],
                previous_normal: 0.0,
                chatter: 0.0,
                contact: vec![false; config.stations.max(1)],
                forces: vec![StationForce::default(); config.stations.max(1)],
                up: Vec3::Z,
            });
        }
        Self {
            world,
            hull,
            tracks,
            bed,
            config,
            time_s: 0.0,
            ground_depth,
            track_weight_n: vehicle.mass_kg() * terrain::GRAVITY / 4.0,
            weight_n: vehicle.mass_kg() * terrain::GRAVITY,
            afloat: None,
            pipeline: None,
            rig: None,
            sample: Sample::default(),
            track_soil: Vec::new(),
        }
    }

    /// Replaces track `index`'s terramechanics (vehicle order) with `soil`: each step the
    /// soil gets the module's state and its load goes to the module and the belt motor
    /// (`crate::track_soil`). The bed under that track is not marked.
    pub fn with_track_soil(
        mut self,
        index: usize,
        soil: Box<dyn crate::track_soil::TrackSoil + Send>,
    ) -> Self {
        if self.track_soil.len() <= index {
            self.track_soil.resize_with(index + 1, || None);
        }
        self.track_soil[index] = Some(soil);
        self
    }

    /// Puts the hull in `water`: each step the box `hull` (centred on the hull body's origin,
    /// axes along the hull's) carries buoyancy and drag (`BoxHull::apply`). The track modules
    /// are not buoyant. Water assumes vertical gravity, so use it with `slope_rad` = 0 (a
    /// shaped bed gives the slope).
    pub fn with_water(mut self, water: Water, hull: BoxHull) -> Self {
        self.afloat = Some(Afloat {
            water,
            hull,
            propulsor: None,
            command: 0.0,
        });
        self
    }

    /// Fits `propulsor` to the hull; it thrusts while the hull is afloat (`Propulsor::apply`
    /// with buoyancy over the whole vehicle's weight). Without water it never thrusts.
    pub fn with_propulsor(mut self, propulsor: Propulsor) -> Self {
        if let Some(a) = &mut self.afloat {
            a.propulsor = Some(propulsor);
        }
        self
    }

    /// Sets the propulsor command, clamped to [−1, 1] by the propulsor's thrust law.
    pub fn command_propulsor(&mut self, command: f64) {
        if let Some(a) = &mut self.afloat {
            a.command = command;
        }
    }

    /// Builds a towed pipeline back (−x of the hull, horizontally) from `hitch_m` (m, hull
    /// frame), laid on the bed (its axis a radius above the surface) or, where there is water
    /// over it, at the water level ([`Pipeline::build_laid`]), and hitches its front end there.
    /// Call after [`Sim::with_water`] so the pipe is laid afloat where it floats.
    pub fn with_pipeline(
        mut self,
        spec: PipelineSpec,
        numerics: PipelineNumerics,
        hitch_m: [f64; 3],
    ) -> Result<Self, PipelineError> {
        let pose = *self.world.bodies[self.hull].position();
        let front = pose.transform_point(Vec3::from(hitch_m.map(|v| v as f32)));
        let trailing = pose.rotation * Vec3::NEG_X;
        let r = 0.5 * spec.outer_diameter_m;
        let level = self
            .afloat
            .as_ref()
            .map_or(f64::NEG_INFINITY, |a| a.water.level_m);
        let bed = &self.bed;
        let mut pipeline = Pipeline::build_laid(
            spec,
            numerics,
            &mut self.world.bodies,
            &mut self.world.impulse_joints,
            front.as_dvec3(),
            trailing.as_dvec3(),
            &|x, y| (bed.surface(x, y).0 + r).max(level),
        )?;
        pipeline.hitch(self.hull, hitch_m);
        self.pipeline = Some(pipeline);
        Ok(self)
    }

    /// The towed pipeline, if any.
    pub fn pipeline(&self) -> Option<&Pipeline> {
        self.pipeline.as_ref()
    }

    /// Raises every body of the vehicle and its pipeline by `dz_m`, m (to start afloat over a
    /// deep bed: `new` spawns on the bed).
    pub fn lift(&mut self, dz_m: f64) {
        let dz = Vec3::new(0.0, 0.0, dz_m as f32);
        let segments = self
            .pipeline
            .iter()
            .flat_map(|p| p.segments().iter().copied());
        let handles: Vec<_> = std::iter::once(self.hull)
            .chain(self.tracks.iter().map(|t| t.handle))
            .chain(segments)
            .collect();
        for h in handles {
            let rb = &mut self.world.bodies[h];
            let at = rb.translation();
            rb.set_translation(at + dz, true);
        }
    }

    /// Sets the four track commands (vehicle order).
    pub fn command(&mut self, commands: [TrackCommand; 4]) {
        for (t, c) in self.tracks.iter_mut().zip(commands) {
            t.command = c;
        }
    }

    /// Tows the hull by a dynamometer that holds its ground-level hitch (under the hull
    /// origin) at forward speed `speed_m_s`, m/s: a joint locking only the x translation to
    /// a kinematic carriage, so the rig carries no weight and, at ground level, no pitching moment.
    pub fn attach_rig(&mut self, speed_m_s: f64) {
        let hitch_local = Vec3::new(0.0, 0.0, -self.ground_depth);
        let hitch = self.world.bodies[self.hull]
            .position()
            .transform_point(hitch_local);
        let carriage = self.world.insert_body(
            RigidBodyBuilder::kinematic_velocity_based()
                .translation(hitch)
                .linvel(Vec3::new(speed_m_s as f32, 0.0, 0.0)),
        );
        let joint = GenericJointBuilder::new(JointAxesMask::LIN_X)
            .local_anchor1(hitch_local)
            .local_anchor2(Vec3::ZERO);
        self.world.insert_impulse_joint(self.hull, carriage, joint);
        self.rig = Some(carriage);
        // Start the vehicle at the carriage speed so the run begins near steady state.
        self.set_body_speed(speed_m_s);
    }

    /// Sets the vehicle moving along +x at `speed_m_s`, m/s, with every belt running at the
    /// same speed (zero slip), so a free run (a climb) starts near its steady state instead of
    /// ringing in surge on the soil's shear compliance after a start from rest.
    pub fn launch(&mut self, speed_m_s: f64) {
        self.set_body_speed(speed_m_s);
        for t in &mut self.tracks {
            t.motor.set_belt_speed(speed_m_s);
        }
    }

    fn set_body_speed(&mut self, speed_m_s: f64) {
        for h in std::iter::once(self.hull).chain(self.tracks.iter().map(|t| t.handle)) {
            self.world.bodies[h].set_linvel(Vec3::new(speed_m_s as f32, 0.0, 0.0), true);
        }
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.time_s
    }

    /// The soil bed (with the ruts made so far).
    pub fn bed(&self) -> &Heightfield {
        &self.bed
    }

    /// Gives the bed back (for a second pass).
    pub fn into_bed(self) -> Heightfield {
        self.bed
    }

    /// The last step's sample.
    pub fn sample(&self) -> &Sample {
        &self.sample
    }

    /// Advances one step and hands the sample to `observer`.
    pub fn step(&mut self, observer: &mut dyn Observer) -> Result<(), SimError> {
        let dt = self.config.dt_s;
        let contact = self.config.contact;
        let mut total_x = 0.0;
        for (k, t) in self.tracks.iter_mut().enumerate() {
            let (f, tq, fx) = match self.track_soil.get_mut(k).and_then(Option::as_mut) {
                Some(soil) => crate::track_soil::step_override(
                    soil.as_mut(),
                    &self.world.bodies[t.handle],
                    &mut t.motor,
                    t.command,
                    t.belt.geometry(),
                    t.belt_depth,
                    &mut t.sample,
                    dt,
                ),
                None => terramechanics(
                    t,
                    &mut self.bed,
                    &self.world.bodies,
                    &contact,
                    self.track_weight_n / terrain::GRAVITY,
                    dt,
                ),
            };
            total_x += fx;
            let change = (t.sample.normal_n - t.previous_normal).abs() / self.track_weight_n;
            t.chatter += CHATTER_SMOOTHING * (change - t.chatter);
            t.previous_normal = t.sample.normal_n;
            let rb = &mut self.world.bodies[t.handle];
            rb.reset_forces(true);
            rb.reset_torques(true);
            rb.add_force(f, true);
            rb.add_torque(tq, true);
        }
        self.hull_loads();
        self.bed.end_step();
        self.world.step();
        self.time_s += dt;
        self.check()?;
        self.fill_sample(total_x);
        observer.record(&self.sample);
        if observer.scene_due().is_some_and(|t| self.time_s >= t) {
            observer.record_scene(&self.scene());
        }
        if let Some(reason) = observer.stop_requested() {
            return Err(SimError::Stopped {
                time_s: self.time_s,
                reason,
            });
        }
        Ok(())
    }

    /// The geometry of this instant (what recorders draw).
    pub fn scene(&self) -> Scene<'_> {
        let pose = |h: RigidBodyHandle| {
            let p = self.world.bodies[h].position();
            let q = p.rotation;
            BodyPose {
                translation_m: v64(p.translation),
                rotation_xyzw: [q.x, q.y, q.z, q.w].map(f64::from),
            }
        };
        let load = match (&self.pipeline, self.rig) {
            (Some(p), _) => Load::Pipeline {
                segments: p.segments().iter().map(|&h| pose(h)).collect(),
                radius_m: 0.5 * p.spec().outer_diameter_m,
                segment_length_m: p.spec().segment_length_m,
            },
            (None, Some(h)) => Load::Rig {
                hitch_m: pose(h).translation_m,
            },
            (None, None) => Load::None,
        };
        Scene {
            time_s: self.time_s,
            hull: pose(self.hull),
            tracks: self
                .tracks
                .iter()
                .map(|t| TrackScene {
                    pose: pose(t.handle),
                    stations: &t.forces,
                })
                .collect(),
            load,
            bed: &self.bed,
            water_level_m: self.afloat.as_ref().map(|a| a.water.level_m),
            particles: self
                .track_soil
                .iter()
                .flatten()
                .filter_map(|s| s.particles())
                .collect(),
        }
    }

    /// Water and pipeline loads on the hull for this step (nothing without either, so a dry
    /// untowed run is unchanged). The hull's forces are cleared first: the water and the hitch
    /// only add to them.
    fn hull_loads(&mut self) {
        if self.afloat.is_none() && self.pipeline.is_none() {
            return;
        }
        let rb = &mut self.world.bodies[self.hull];
        rb.reset_forces(true);
        rb.reset_torques(true);
        let (mut buoyancy, mut thrust) = (0.0, 0.0);
        if let Some(a) = &self.afloat {
            buoyancy = a.hull.apply(rb, &a.water).buoyancy_n;
            if let Some(p) = &a.propulsor {
                thrust = p.apply(rb, a.command, buoyancy / self.weight_n);
            }
        }
        self.sample.buoyancy_n = buoyancy;
        self.sample.thrust_n = thrust;
        if let Some(p) = &mut self.pipeline {
            let bed = &self.bed;
            let water = self.afloat.as_ref().map(|a| &a.water);
            let loads = p.apply_forces(&mut self.world.bodies, water, &|x, y| bed.surface(x, y).0);
            self.sample.hitch_tension_n = loads.hitch_tension_n;
        }
    }

    /// Lowers the vehicle onto the soil quasi-statically, as a plate-sinkage test loads its
    /// plate: gravity ramps from 0 to full over `ramp_s` and is then held for `hold_s`, s, with
    /// the tracks braked. Simulated time is reset to zero afterwards; nothing is recorded.
    pub fn settle(&mut self, ramp_s: f64, hold_s: f64) -> Result<(), SimError> {
        let full = self.world.gravity;
        let commands: Vec<_> = self.tracks.iter().map(|t| t.command).collect();
        for t in &mut self.tracks {
            t.command = TrackCommand::Hold;
        }
        let ramp = (ramp_s / self.config.dt_s).round().max(1.0);
        let steps = ramp as usize + (hold_s / self.config.dt_s).round() as usize;
        // Buoyancy is ρ·g·V: it ramps with gravity, so a hull in water settles as it would on land.
        let water_g = self.afloat.as_ref().map(|a| a.water.gravity_m_s2);
        for k in 0..steps {
            let share = ((k + 1) as f32 / ramp as f32).min(1.0);
            self.world.gravity = full * share;
            if let (Some(a), Some(g)) = (&mut self.afloat, water_g) {
                a.water.gravity_m_s2 = g * f64::from(share);
            }
            self.step(&mut crate::observer::Discard)?;
        }
        for (t, c) in self.tracks.iter_mut().zip(commands) {
            t.command = c;
        }
        self.time_s = 0.0;
        Ok(())
    }

    /// Runs `seconds` of simulated time.
    pub fn run(&mut self, seconds: f64, observer: &mut dyn Observer) -> Result<(), SimError> {
        let steps = (seconds / self.config.dt_s).round() as usize;
        for _ in 0..steps {
            self.step(observer)?;
        }
        Ok(())
    }

    /// Divergence checks after a step: non-finite state, runaway speed or spin of any body, a
    /// track in soil contact bouncing along the surface normal faster than falling through its
    /// sinkage allows ([`BOUNCE_SPEED_M_S`]), sustained load chatter ([`CHATTER_LIMIT`]).
    fn check(&self) -> Result<(), SimError> {
        for (name, h) in std::iter::once(("hull", self.hull))
            .chain(self.tracks.iter().map(|t| (t.label.as_str(), t.handle)))
        {
            let rb = &self.world.bodies[h];
            let bad = |what: &str| SimError::Diverged {
                time_s: self.time_s,
                what: format!("{name} {what}"),
            };
            if !(rb.translation().is_finite() && rb.linvel().is_finite() && rb.angvel().is_finite())
            {
                return Err(bad("state is not finite"));
            }
            let (v, w) = (rb.linvel(), rb.angvel().length());
            if v.length() > RUNAWAY_SPEED_M_S || w > RUNAWAY_SPIN_RAD_S {
                return Err(bad(&format!(
                    "runs away (speed {:.2} m/s, spin {:.2} rad/s): a numerical blow-up",
                    v.length(),
                    w
                )));
            }
        }
        for t in &self.tracks {
            if t.sample.normal_n <= 0.0 {
                continue;
            }
            let v_normal = f64::from(self.world.bodies[t.handle].linvel().dot(t.up));
            let fall = (2.0 * terrain::GRAVITY * t.sample.sinkage_m.max(0.0)).sqrt();
            if v_normal.abs() > BOUNCE_SPEED_M_S + fall {
                return Err(SimError::Diverged {
                    time_s: self.time_s,
                    what: format!(
                        "track {} runs away: it bounces at {v_normal:.2} m/s along the surface \
                         normal, beyond {BOUNCE_SPEED_M_S} m/s + the free-fall speed {fall:.2} m/s \
                         over its {:.1} mm sinkage",
                        t.label,
                        t.sample.sinkage_m * 1e3
                    ),
                });
            }
        }
        for t in &self.tracks {
            if t.chatter > CHATTER_LIMIT {
                return Err(SimError::Diverged {
                    time_s: self.time_s,
                    what: format!(
                        "track {}'s normal load chatters ({:.0} % of its weight per step on \
                         average)",
                        t.label,
                        t.chatter * 100.0
                    ),
                });
            }
        }
        Ok(())
    }

    fn fill_sample(&mut self, total_x: f64) {
        let rb = &self.world.bodies[self.hull];
        let (yaw, pitch, roll) = rb.rotation().to_euler(glam::EulerRot::ZYX);
        self.sample.time_s = self.time_s;
        self.sample.position_m = v64(rb.translation());
        self.sample.velocity_m_s = v64(rb.linvel());
        self.sample.yaw_rad = f64::from(yaw);
        self.sample.pitch_rad = f64::from(pitch);
        self.sample.roll_rad = f64::from(roll);
        self.sample.terrain_force_x_n = total_x;
        for (s, t) in self.sample.tracks.iter_mut().zip(&self.tracks) {
            *s = t.sample;
        }
    }
}

/// Marks every bed cell under the belt's ground run with the rigid plate's sinkage there.
///
/// A ground point under the belt is loaded for the whole time the belt covers it, so the rut it
/// keeps is the deepest the plate reached over that time. Marking only the cells under the
/// station centres (one cell in four to nine) made each station re-load the rut its neighbour
/// had left one station transit earlier (Δs/v ≈ 0.1 s): a delayed stiffness feedback that pumps
/// energy into the heave mode (regenerative chatter), on every soft soil and at any step.
fn press_footprint(
    bed: &mut Heightfield,
    pose: &Pose,
    geometry: &TrackGeometry,
    depth: f32,
    up: Vec3,
) {
    let length = geometry.length_m;
    let front = pose.transform_point(Vec3::new((0.5 * length) as f32, 0.0, -depth));
    let rear = pose.transform_point(Vec3::new((-0.5 * length) as f32, 0.0, -depth));
    // Points along the ground run no more than one cell apart in x and in y, so no cell under
    // the belt's centre line is skipped (each mark covers the rows across the belt's width).
    let cell = bed.grid().cell_m;
    let d = (rear - front).as_dvec3();
    let points = (d.x.abs() / cell[0]).max(d.y.abs() / cell[1]).ceil() as usize + 1;
    for k in 0..points {
        let p = front.as_dvec3() + d * (k as f64 / (points - 1) as f64);
        let z = (bed.surface(p.x, p.y).0 - p.z) * f64::from(up.z);
        if z > 0.0 {
            bed.press(p.x, p.y, geometry.width_m, z);
        }
    }
}

/// One track's terramechanics for this step: advances its belt and motor, marks the bed, and
/// returns the world force and torque (about the body's centre of mass) and the force's x, N.
/// `sprung_kg` is the track's share of the vehicle mass, kg (it sets the heave damping).
fn terramechanics(
    t: &mut TrackBody,
    bed: &mut Heightfield,
    bodies: &RigidBodySet,
    params: &ContactParams,
    sprung_kg: f64,
    dt: f64,
) -> (Vec3, Vec3, f64) {
    let rb = &bodies[t.handle];
    let pose = *rb.position();
    let com = rb.center_of_mass();
    let geometry = *t.belt.geometry();
    let (b, ds) = (geometry.width_m, t.belt.station_length());
    // Ground-plane axes along and across the track in the tangent plane of the surface under
    // the track centre (level beds: the horizontal plane, gravity carrying any ramp slope).
    let along = pose.rotation * Vec3::X;
    let centre = pose.transform_point(Vec3::new(0.0, 0.0, -t.belt_depth));
    let (_, [gx, gy]) = bed.surface(f64::from(centre.x), f64::from(centre.y));
    let up = Vec3::new(-gx as f32, -gy as f32, 1.0).normalize();
    t.up = up;
    let ex = (along - up * along.dot(up)).normalize_or(Vec3::X);
    let ey = up.cross(ex);
    let belt_speed = t.motor.belt_speed();
    let n = t.belt.stations();
    let mut points = Vec::with_capacity(n);
    for k in 0..n {
        let p = pose.transform_point(Vec3::new(t.belt.station_x(k) as f32, 0.0, -t.belt_depth));
        let v = rb.velocity_at_point(p);
        t.v_rel[k] = [f64::from(v.dot(ex)) - belt_speed, f64::from(v.dot(ey))];
        points.push((p, v));
    }
    let mut pressures = Vec::with_capacity(n);
    for (k, (p, _)) in points.iter().enumerate() {
        // Sinkage along the surface normal: vertical depth below the surface times cos(slope).
        let z = (bed.surface(f64::from(p.x), f64::from(p.y)).0 - f64::from(p.z)) * f64::from(up.z);
        let c = bed.pressure(f64::from(p.x), f64::from(p.y), b, z);
        t.contact[k] = c.pressure_pa > 0.0;
        pressures.push((z, c));
    }
    t.belt.advance(belt_speed, &t.v_rel, &t.contact, dt);
    // Heave damping c = 2ζ√(K·m) (ContactParams), shared over the stations by their load: a
    // station just touching soil with n < 1 has an unbounded tangent (dp/dz ∝ z^(n−1)) but
    // carries almost nothing, and must not get the damping of the whole track.
    let stiffness: f64 = pressures
        .iter()
        .map(|(_, c)| c.stiffness_pa_m * b * ds)
        .sum();
    let load: f64 = pressures.iter().map(|(_, c)| c.pressure_pa).sum();
    let damping_per_pa = if stiffness > 0.0 && load > 0.0 {
        2.0 * params.heave_damping_ratio * (sprung_kg * stiffness).sqrt() / load
    } else {
        0.0
    };

    let (mut force, mut torque) = (Vec3::ZERO, Vec3::ZERO);
    let mut apply = |f: Vec3, at: Vec3| {
        force += f;
        torque += (at - com).cross(f);
    };
    let (mut normal, mut belt_x, mut sinkage_sum, mut touching) = (0.0, 0.0, 0.0, 0usize);
    for k in 0..n {
        let (p, v) = points[k];
        let (z, c) = pressures[k];
        t.forces[k] = StationForce {
            point_m: v64(p),
            force_n: [0.0; 3],
        };
        if c.pressure_pa <= 0.0 {
            continue;
        }
        let soil = bed.soil_at(f64::from(p.x), f64::from(p.y));
        let f = t.belt.station_force(k, soil, c.pressure_pa);
        let damping = -damping_per_pa * c.pressure_pa * f64::from(v.dot(up));
        let fz = (f.normal + damping).max(0.0);
        let station = ex * f.x as f32 + ey * f.y as f32 + up * fz as f32;
        t.forces[k].force_n = v64(station);
        apply(station, p);
        normal += f.normal;
        belt_x += f.x;
        sinkage_sum += z;
        touching += 1;
    }
    press_footprint(bed, &pose, &geometry, t.belt_depth, up);

    // Motion resistances oppose the track's ground velocity, regularised as tanh(v/v₀).
    let v_ground = f64::from(rb.linvel().dot(ex));
    let direction = (v_ground / params.resistance_speed_m_s).tanh();
    // Rolling resistance W·f (eq 28) with the soil's normal load for W cos θ, at the contact
    // centre. It opposes the belt's rolling (a braked track sliding has none), as tanh(u_t/v₀).
    let rolling = -resistance::ROLLING_COEFFICIENT
        * normal
        * (belt_speed / params.resistance_speed_m_s).tanh();
    apply(ex * rolling as f32, centre);
    let mut resist = 0.0;
    // Bulldozing (eq 26) and compaction (eq 27) where the leading station meets soil that is
    // less sunk than it. On virgin soil all of eq 27; on a rut of depth z_u the grouser tips
    // re-enter their own pattern and only the compaction beyond it counts, eq 27(z) − eq 27(z_u).
    let lead = if v_ground >= 0.0 { 0 } else { n - 1 };
    let (lead_p, _) = points[lead];
    let (z, c) = pressures[lead];
    if c.pressure_pa > 0.0 {
        let ahead = lead_p + ex * (v_ground.signum() * ds) as f32;
        let zu = bed
            .max_sinkage(f64::from(ahead.x), f64::from(ahead.y))
            .min(z);
        let soil = bed.soil_at(f64::from(lead_p.x), f64::from(lead_p.y));
        let compacted = if zu > 0.0 {
            resistance::compaction(soil, &geometry, zu)
        } else {
            0.0
        };
        resist += resistance::compaction(soil, &geometry, z) - compacted
            + resistance::bulldozing(soil, b, z - zu);
    }
    apply(ex * (-resist * direction) as f32, lead_p);
    let resist_x = rolling - resist * direction;

    t.motor.step(t.command, belt_x, dt);
    t.sample = TrackSample {
        normal_n: normal,
        tractive_n: belt_x + resist_x,
        sinkage_m: if touching > 0 {
            sinkage_sum / touching as f64
        } else {
            0.0
        },
        belt_speed_m_s: t.motor.belt_speed(),
        torque_nm: t.motor.torque(),
        power_w: t.motor.electrical_power(),
    };
    (force, torque, f64::from(force.x))
}
