//! The rapier3d world: hull and four pitching track bodies on a deformable soil bed.
//!
//! Frame: x forward, y left, z up. A uniform slope θ (climbing toward +x) is modelled by tilting
//! gravity to g·(−sin θ, 0, −cos θ) over a level bed, which is the same problem in the slope's
//! frame and keeps the bed a plain grid. A shaped bed (a beach: `Heightfield::with_surface`)
//! works under vertical gravity: each track's contact plane is the surface's tangent plane
//! under its centre and sinkage is measured along the surface normal, so both give the same
//! result on a plane (test `sim/tests/shaped_bed.rs`).
//!
//! Each step each track's soil model (`crate::soil::SoilModel`: the analytic station bed by
//! default, or one set with [`Sim::with_soil_model`]) runs from the bodies' current poses and
//! velocities (explicit in the soil forces), the forces and torques are summed per body and
//! handed to rapier, and rapier advances one fixed step with the joints solved implicitly.
//! Bodies have no colliders: all ground contact is the soil model; a model that fails stops
//! the step with an error naming the track. The hull's loads (water, propulsor, pipeline,
//! rig) are in `attachments`, the checks that stop a diverging run in `divergence`, the
//! tracks' soil models in `soils`.

mod attachments;
mod divergence;
mod soils;

use glam::{Quat, Vec3};
use rapier3d::prelude::*;
use terrain::TrackGeometry;
use terrain::heightfield::Heightfield;
use vehicle_models::urdf::Inertial;
use vehicle_models::{TRACKS, Track, Vehicle};

use crate::config::SimConfig;
use crate::drivetrain::{Motor, TrackCommand};
use crate::error::SimError;
use crate::observer::{Observer, Sample, TrackSample};
use crate::pipeline::Pipeline;
use crate::scene::{BodyPose, Load, Scene, TrackScene, v32, v64};
use crate::soil::SoilModel;
use crate::soil::station::{bodies_height_m, contact_stiffness_bound};

/// One track module in the world.
struct TrackBody {
    /// Which track it is (names it in messages).
    track: Track,
    handle: RigidBodyHandle,
    /// The soil under the track.
    soil: Box<dyn SoilModel + Send>,
    /// The belt's geometry (what the soil model is told).
    geometry: TrackGeometry,
    motor: Motor,
    /// Depth of the belt's ground run below the module origin, m.
    belt_depth: f32,
    command: TrackCommand,
    sample: TrackSample,
    /// Normal load of the previous step, N.
    previous_normal: f64,
    /// Moving average of |ΔN| per step over the track's weight share (chatter), dimensionless.
    chatter: f64,
}

/// A vehicle on a soil bed.
pub struct Sim {
    world: PhysicsWorld,
    hull: RigidBodyHandle,
    tracks: [TrackBody; TRACKS],
    bed: Heightfield,
    config: SimConfig,
    time_s: f64,
    /// Depth of the belts' ground run below the hull origin, m (`Vehicle::ground_depth_m`).
    ground_depth: f32,
    /// Weight share of one track, N (the chatter scale).
    track_weight_n: f64,
    /// Whole-vehicle weight, N (the propulsor's afloat share is buoyancy over this).
    weight_n: f64,
    afloat: Option<attachments::Afloat>,
    pipeline: Option<Pipeline>,
    /// The drawbar rig's carriage, if attached.
    rig: Option<RigidBodyHandle>,
    sample: Sample,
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

impl Sim {
    /// The vehicle at rest with its hull origin over (x, y), m, belts touching the surface of
    /// `bed`, on a slope `slope_rad` (rad, + climbs toward +x), each track with `geometry` on
    /// the analytic station bed ([`StationSoil`]).
    pub fn new(
        vehicle: &Vehicle,
        geometry: TrackGeometry,
        bed: Heightfield,
        slope_rad: f64,
        position: [f64; 2],
        config: SimConfig,
    ) -> Self {
        let mut bed = bed;
        let height = bodies_height_m(bed.max_abs_height_m(), vehicle);
        bed.set_toe_stiffness(contact_stiffness_bound(
            vehicle,
            &geometry,
            config.dt_s,
            height,
        ));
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
        let ground_depth = vehicle.ground_depth_m() as f32;
        let track_weight_n = vehicle.mass_kg() * terrain::GRAVITY / TRACKS as f64;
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
        let tracks = Track::ALL.map(|track| {
            let t = &vehicle.tracks[track];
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
            TrackBody {
                track,
                handle,
                soil: Box::new(soils::station_soil(geometry, &config, track_weight_n)),
                geometry,
                motor: Motor::new(vehicle.sidecar.drivetrain),
                belt_depth: depth,
                command: TrackCommand::Hold,
                sample: TrackSample::default(),
                previous_normal: 0.0,
                chatter: 0.0,
            }
        });
        Self {
            world,
            hull,
            tracks,
            bed,
            config,
            time_s: 0.0,
            ground_depth,
            track_weight_n,
            weight_n: vehicle.mass_kg() * terrain::GRAVITY,
            afloat: None,
            pipeline: None,
            rig: None,
            sample: Sample::default(),
        }
    }

    /// Sets the four track commands (vehicle order, index with a [`Track`]).
    pub fn command(&mut self, commands: [TrackCommand; TRACKS]) {
        for (t, c) in self.tracks.iter_mut().zip(commands) {
            t.command = c;
        }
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
        let mut total_x = 0.0;
        for t in &mut self.tracks {
            let state = t.state(&self.world);
            let load = t
                .soil
                .step(&state, &mut self.bed, dt)
                .map_err(|e| SimError::Soil {
                    time_s: self.time_s,
                    track: t.track,
                    model: t.soil.name(),
                    reason: e.0,
                })?;
            t.motor.step(t.command, load.belt_force_n, dt);
            t.sample = TrackSample {
                normal_n: load.normal_n,
                tractive_n: load.tractive_n,
                sinkage_m: load.sinkage_m,
                belt_speed_m_s: t.motor.belt_speed(),
                torque_nm: t.motor.torque(),
                power_w: t.motor.electrical_power(),
            };
            total_x += load.force_n[0];
            t.note_normal_load(self.track_weight_n);
            let rb = &mut self.world.bodies[t.handle];
            rb.reset_forces(true);
            rb.reset_torques(true);
            rb.add_force(v32(load.force_n), true);
            rb.add_torque(v32(load.torque_nm), true);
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
            tracks: self.tracks.each_ref().map(|t| TrackScene {
                pose: pose(t.handle),
                stations: t.soil.stations(),
            }),
            load,
            bed: &self.bed,
            water_level_m: self.afloat.as_ref().map(|a| a.water.level_m),
            particles: self
                .tracks
                .iter()
                .filter_map(|t| t.soil.particles())
                .collect(),
            cutouts: self
                .tracks
                .iter()
                .filter_map(|t| t.soil.footprint())
                .collect(),
        }
    }

    /// Lowers the vehicle onto the soil quasi-statically, as a plate-sinkage test loads its
    /// plate: gravity ramps from 0 to full over `ramp_s` and is then held for `hold_s`, s, with
    /// the tracks braked. Simulated time is reset to zero afterwards; nothing is recorded.
    pub fn settle(&mut self, ramp_s: f64, hold_s: f64) -> Result<(), SimError> {
        let full = self.world.gravity;
        let commands = self.tracks.each_ref().map(|t| t.command);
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
        self.command(commands);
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
