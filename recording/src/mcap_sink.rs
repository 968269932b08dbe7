//! MCAP recording for Foxglove: chunked, zstd-compressed, JSON messages with JSON Schemas,
//! log and publish times in simulated nanoseconds; the same messages, live, to a Foxglove
//! WebSocket server ([`crate::foxglove_live`]).
//!
//! Topics:
//! - `/tf` (`foxglove.FrameTransforms`): `world` → `hull` and `world` → each track frame;
//! - `/scene` (`foxglove.SceneUpdate`): the soil force arrows at the belt stations and the
//!   pipeline or rig (in `world`);
//! - `/vehicle/model` (`foxglove.SceneUpdate`): the hull and track boxes in their frames and
//!   the water, at the terrain rate;
//! - `/terrain` (`foxglove.SceneUpdate`): the ground tiles, re-sent where ruts deepen;
//! - `/vehicle/state` (`uatv.VehicleState`) and `/tracks/<track>` (`uatv.TrackState`);
//! - `/dem/particles` (`foxglove.PointCloud`): DEM patch particles, if any, at
//!   `Rates::particles_hz` (the terrain tiles under them cut out);
//! - `/events` (`foxglove.Log`): mission events.

use std::path::PathBuf;

use glam::{DQuat, DVec3};
use serde::Serialize;
use serde_json::json;
use sim::observer::Sample;
use sim::scene::{BodyPose, Load, Scene};
use terrain::dem::ParticleSnapshot;
use vehicle_models::urdf::VisualBox;
use vehicle_models::{TRACKS, Track, Vehicle};

use crate::foxglove::{
    self as fg, Arrow, Color, Cube, Cylinder, FrameTransform, FrameTransforms, PointCloud, Pose,
    SceneEntity, SceneUpdate, Time, Triangles, Vector3,
};
use crate::mcap_thread::{McapSetup, McapThread};
use crate::rerun_sink::ARROW_N_PER_M;
use crate::terrain_mesh::{TerrainTiles, TileMesh};
use crate::{Every, Rates, RecordingError, Targets};

/// Radius around each track within which rutted tiles are re-sent, m.
const RUT_RADIUS_M: f64 = 2.0;

/// `uatv.VehicleState`: the hull's state and the vehicle's loads.
#[derive(Debug, Clone, Serialize)]
pub struct VehicleState {
    /// Simulated time.
    pub timestamp: Time,
    /// Hull position, m.
    pub position_m: [f64; 3],
    /// Hull velocity, m/s.
    pub velocity_m_s: [f64; 3],
    /// Speed along the hull's forward axis, m/s.
    pub forward_speed_m_s: f64,
    /// Yaw, pitch (+ nose down), roll, rad.
    pub yaw_pitch_roll_rad: [f64; 3],
    /// Net terrain force along world x (the drawbar pull on a rig), N.
    pub drawbar_pull_n: f64,
    /// Pipeline hitch tension, N.
    pub hitch_tension_n: f64,
    /// Buoyancy on the hull, N.
    pub buoyancy_n: f64,
    /// Propulsor thrust, N.
    pub thrust_n: f64,
}

/// `uatv.TrackState`: one track's state.
#[derive(Debug, Clone, Serialize)]
pub struct TrackState {
    /// Simulated time.
    pub timestamp: Time,
    /// Soil normal load, N.
    pub normal_n: f64,
    /// Net tractive force along the track, N.
    pub tractive_n: f64,
    /// Mean sinkage, m.
    pub sinkage_m: f64,
    /// Belt speed, m/s.
    pub belt_speed_m_s: f64,
    /// Slip (paper eq 5), dimensionless; `null` afloat or off the soil, where it has no meaning.
    pub slip: Option<f64>,
    /// Motor torque, N·m.
    pub torque_nm: f64,
    /// Electrical power, W.
    pub power_w: f64,
}

fn number(description: &str) -> serde_json::Value {
    json!({"type": "number", "description": description})
}

fn vehicle_state_schema() -> serde_json::Value {
    let triple = |d: &str| json!({"type": "array", "items": {"type": "number"}, "minItems": 3, "maxItems": 3, "description": d});
    json!({"type": "object", "title": "uatv.VehicleState", "properties": {
        "timestamp": {"type": "object", "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer"}}},
        "position_m": triple("hull position, m"),
        "velocity_m_s": triple("hull velocity, m/s"),
        "forward_speed_m_s": number("speed along the hull's forward axis, m/s"),
        "yaw_pitch_roll_rad": triple("yaw, pitch (+ nose down), roll, rad"),
        "drawbar_pull_n": number("net terrain force along world x, N"),
        "hitch_tension_n": number("pipeline hitch tension, N"),
        "buoyancy_n": number("buoyancy on the hull, N"),
        "thrust_n": number("propulsor thrust, N")}})
}

fn track_state_schema() -> serde_json::Value {
    json!({"type": "object", "title": "uatv.TrackState", "properties": {
        "timestamp": {"type": "object", "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer"}}},
        "normal_n": number("soil normal load, N"),
        "tractive_n": number("net tractive force along the track, N"),
        "sinkage_m": number("mean sinkage, m"),
        "belt_speed_m_s": number("belt speed, m/s"),
        "slip": {"type": ["number", "null"], "description": "slip (paper eq 5); null afloat or off the soil"},
        "torque_nm": number("motor torque, N·m"),
        "power_w": number("electrical power, W")}})
}

/// Rounds to 0.1 mm (positions) so the JSON stays short: f32 state printed as f64 has 17 digits.
/// DEM particles in `world` as a point cloud of float32 x, y, z (m) and speed (m/s).
pub(crate) fn particle_cloud(t: Time, p: &ParticleSnapshot) -> PointCloud {
    let points = p
        .positions_m
        .iter()
        .zip(&p.speeds_m_s)
        .map(|(x, &v)| [x[0], x[1], x[2], v]);
    PointCloud::float32(t, "world", ["x", "y", "z", "speed"], points)
}

fn mm(v: f64) -> f64 {
    (v * 1e4).round() / 1e4
}

fn vec3(v: [f64; 3]) -> Vector3 {
    v.map(mm).into()
}

fn dquat(p: &BodyPose) -> DQuat {
    let [x, y, z, w] = p.rotation_xyzw;
    DQuat::from_xyzw(x, y, z, w)
}

fn from_dquat(q: DQuat) -> fg::Quaternion {
    rot([q.x, q.y, q.z, q.w])
}

/// A quaternion rounded to 1e-6 (short JSON; 1e-6 rad of orientation).
fn rot(q: [f64; 4]) -> fg::Quaternion {
    q.map(|v| (v * 1e6).round() / 1e6).into()
}

fn cubes(visuals: &[VisualBox], rgb: [u8; 3]) -> Vec<Cube> {
    visuals
        .iter()
        .map(|v| {
            let [r, p, y] = v.rpy_rad;
            Cube {
                pose: Pose {
                    position: vec3(v.origin_m),
                    orientation: from_dquat(DQuat::from_euler(glam::EulerRot::ZYX, y, p, r)),
                },
                size: v.size_m.into(),
                color: Color::rgba8([rgb[0], rgb[1], rgb[2], 255]),
            }
        })
        .collect()
}

/// The ground tiles as one scene update in `world`.
fn tiles_update(t: Time, tiles: Vec<TileMesh>) -> SceneUpdate {
    let entities = tiles
        .into_iter()
        .map(|m| {
            let mut e =
                SceneEntity::new(t, "world", &format!("tile_{:03}_{:02}", m.key.0, m.key.1));
            e.triangles.push(Triangles {
                pose: Pose::default(),
                points: m.positions.iter().map(|p| vec3(p.map(f64::from))).collect(),
                color: Color::rgba8([200, 185, 140, 255]),
                colors: m.colors.into_iter().map(Color::rgba8).collect(),
                indices: m.triangles.into_iter().flatten().collect(),
            });
            e
        })
        .collect();
    SceneUpdate {
        deletions: Vec::new(),
        entities,
    }
}

struct Channels {
    tf: u16,
    scene: u16,
    model: u16,
    terrain: u16,
    vehicle: u16,
    tracks: [u16; TRACKS],
    events: u16,
    particles: u16,
}

/// Writes a `.mcap` file.
pub struct McapSink {
    writer: McapThread,
    channels: Channels,
    hull_cubes: Vec<Cube>,
    track_cubes: [Vec<Cube>; TRACKS],
    terrain: Option<TerrainTiles>,
    scene: Every,
    series_every: Every,
    terrain_every: Every,
    particles_every: Every,
}

impl McapSink {
    /// Creates the MCAP file and/or starts the live Foxglove server of `targets` for a
    /// recording of `vehicle`.
    pub fn create(
        targets: &Targets,
        vehicle: &Vehicle,
        rates: Rates,
    ) -> Result<Self, RecordingError> {
        let mut file = McapSetup::for_targets(targets)?;
        let mut channel =
            |schema: &str, body: serde_json::Value, topic: &str| file.channel(schema, &body, topic);
        let tf = channel(
            "foxglove.FrameTransforms",
            fg::frame_transforms_schema(),
            "/tf",
        )?;
        let scene = channel("foxglove.SceneUpdate", fg::scene_update_schema(), "/scene")?;
        let terrain = channel(
            "foxglove.SceneUpdate",
            fg::scene_update_schema(),
            "/terrain",
        )?;
        let model = channel(
            "foxglove.SceneUpdate",
            fg::scene_update_schema(),
            "/vehicle/model",
        )?;
        let vehicle_ch = channel(
            "uatv.VehicleState",
            vehicle_state_schema(),
            "/vehicle/state",
        )?;
        let mut tracks = [0; TRACKS];
        for track in Track::ALL {
            tracks[track] = channel(
                "uatv.TrackState",
                track_state_schema(),
                &format!("/tracks/{track}"),
            )?;
        }
        let events = channel("foxglove.Log", fg::log_schema(), "/events")?;
        let particles = channel(
            "foxglove.PointCloud",
            fg::point_cloud_schema(),
            "/dem/particles",
        )?;
        Ok(Self {
            writer: file.start()?,
            channels: Channels {
                tf,
                scene,
                model,
                terrain,
                vehicle: vehicle_ch,
                tracks,
                events,
                particles,
            },
            hull_cubes: cubes(&vehicle.hull_visuals, [70, 90, 110]),
            track_cubes: vehicle
                .tracks
                .each_ref()
                .map(|t| cubes(&t.visuals, [40, 40, 40])),
            terrain: None,
            scene: Every::new(rates.mcap_scene_hz),
            series_every: Every::new(rates.mcap_series_hz),
            terrain_every: Every::new(rates.terrain_hz),
            particles_every: Every::new(rates.particles_hz),
        })
    }

    fn write(&mut self, channel: u16, t: Time, message: impl Serialize + Send + 'static) {
        self.writer.write(channel, t, message);
    }

    fn tiles(&mut self, t: Time, tiles: Vec<TileMesh>) {
        if tiles.is_empty() {
            return;
        }
        self.write(self.channels.terrain, t, tiles_update(t, tiles));
    }

    fn log_scene(&mut self, scene: &Scene<'_>) {
        let t = Time::from_secs(scene.time_s);
        let transform = |child: &str, p: &BodyPose| FrameTransform {
            timestamp: t,
            parent_frame_id: "world".into(),
            child_frame_id: child.into(),
            translation: vec3(p.translation_m),
            rotation: rot(p.rotation_xyzw),
        };
        let mut transforms = vec![transform("hull", &scene.hull)];
        for track in Track::ALL {
            transforms.push(transform(track.label(), &scene.tracks[track].pose));
        }
        self.write(self.channels.tf, t, FrameTransforms { transforms });

        let mut entities = Vec::new();
        let mut contact = SceneEntity::new(t, "world", "contact");
        contact.frame_locked = false;
        for tr in &scene.tracks {
            for s in tr.stations {
                let f = DVec3::from(s.force_n);
                let length = f.length() / f64::from(ARROW_N_PER_M);
                if length < 1e-3 {
                    continue;
                }
                // Ending at the station (the soil pushing on the belt from below).
                let tail = DVec3::from(s.point_m) - f / f64::from(ARROW_N_PER_M);
                contact.arrows.push(Arrow {
                    pose: Pose {
                        position: vec3(tail.to_array()),
                        orientation: from_dquat(DQuat::from_rotation_arc(DVec3::X, f / f.length())),
                    },
                    shaft_length: mm(0.8 * length),
                    shaft_diameter: 0.02,
                    head_length: mm(0.2 * length),
                    head_diameter: 0.05,
                    color: Color::rgba8([220, 60, 40, 255]),
                });
            }
        }
        entities.push(contact);
        let mut load = SceneEntity::new(t, "world", "load");
        load.frame_locked = false;
        match &scene.load {
            Load::Pipeline {
                segments,
                radius_m,
                segment_length_m,
            } => {
                let to_x = DQuat::from_rotation_y(std::f64::consts::FRAC_PI_2);
                for s in segments {
                    load.cylinders.push(Cylinder {
                        pose: Pose {
                            position: vec3(s.translation_m),
                            orientation: from_dquat(dquat(s) * to_x),
                        },
                        size: [2.0 * radius_m, 2.0 * radius_m, *segment_length_m].into(),
                        bottom_scale: 1.0,
                        top_scale: 1.0,
                        color: Color::rgba8([230, 120, 20, 255]),
                    });
                }
            }
            Load::Rig { hitch_m } => load.cubes.push(Cube {
                pose: Pose {
                    position: vec3(*hitch_m),
                    orientation: fg::Quaternion::default(),
                },
                size: [0.15; 3].into(),
                color: Color::rgba8([230, 120, 20, 255]),
            }),
            Load::None => {}
        }
        entities.push(load);
        let update = SceneUpdate {
            deletions: Vec::new(),
            entities,
        };
        self.write(self.channels.scene, t, update);
    }

    /// The DEM particles, and the terrain tiles re-cut round their footprints.
    fn log_particles(&mut self, scene: &Scene<'_>) {
        let t = Time::from_secs(scene.time_s);
        let cut = self
            .terrain
            .as_mut()
            .map(|tiles| tiles.cut(scene.bed, &scene.cutouts))
            .unwrap_or_default();
        self.tiles(t, cut);
        for p in &scene.particles {
            self.write(self.channels.particles, t, particle_cloud(t, p));
        }
    }

    /// The hull and track boxes in their frames and the water: fixed shapes, so they are sent
    /// at the terrain rate on their own topic (a viewer seeking in the file finds them within
    /// a second) rather than with every scene.
    fn log_model(&mut self, scene: &Scene<'_>) {
        let t = Time::from_secs(scene.time_s);
        let mut entities = Vec::new();
        let mut hull = SceneEntity::new(t, "hull", "hull");
        hull.cubes = self.hull_cubes.clone();
        entities.push(hull);
        for track in Track::ALL {
            let mut e = SceneEntity::new(t, track.label(), track.label());
            e.cubes = self.track_cubes[track].clone();
            entities.push(e);
        }
        if let Some(level) = scene.water_level_m {
            let g = scene.bed.grid();
            let mut water = SceneEntity::new(t, "world", "water");
            let (x0, w) = (g.origin_m[0], g.cell_m[0] * g.nx as f64);
            water.cubes.push(Cube {
                pose: Pose {
                    position: [x0 + 0.5 * w, 0.0, level - 0.005].into(),
                    orientation: fg::Quaternion::default(),
                },
                size: [w, g.cell_m[1] * g.ny as f64 + 20.0, 0.01].into(),
                color: Color::rgba8([40, 110, 190, 90]),
            });
            entities.push(water);
        }
        let update = SceneUpdate {
            deletions: Vec::new(),
            entities,
        };
        self.write(self.channels.model, t, update);
    }

    /// Takes a sample (vehicle and track state at the series rate).
    pub fn record(&mut self, s: &Sample) {
        if !self.series_every.due(s.time_s) {
            return;
        }
        let t = Time::from_secs(s.time_s);
        let state = VehicleState {
            timestamp: t,
            position_m: s.position_m,
            velocity_m_s: s.velocity_m_s,
            forward_speed_m_s: s.forward_speed_m_s(),
            yaw_pitch_roll_rad: [s.yaw_rad, s.pitch_rad, s.roll_rad],
            drawbar_pull_n: s.terrain_force_x_n,
            hitch_tension_n: s.hitch_tension_n,
            buoyancy_n: s.buoyancy_n,
            thrust_n: s.thrust_n,
        };
        self.write(self.channels.vehicle, t, state);
        let slips = s.slips_aground();
        for track in Track::ALL {
            let tr = &s.tracks[track];
            let state = TrackState {
                timestamp: t,
                normal_n: tr.normal_n,
                tractive_n: tr.tractive_n,
                sinkage_m: tr.sinkage_m,
                belt_speed_m_s: tr.belt_speed_m_s,
                slip: slips[track],
                torque_nm: tr.torque_nm,
                power_w: tr.power_w,
            };
            self.write(self.channels.tracks[track], t, state);
        }
    }

    /// Takes a scene (geometry at the scene rate, ruts at the terrain rate).
    pub fn record_scene(&mut self, scene: &Scene<'_>) {
        if self.terrain.is_none() {
            let tiles = TerrainTiles::new(scene.bed);
            let all = tiles.all(scene.bed);
            self.tiles(Time::default(), all);
            self.terrain = Some(tiles);
        }
        if self.writer.take_terrain_wanted()
            && let Some(tiles) = &self.terrain
        {
            // A client joined after the ground went out: it alone gets the ground again.
            let t = Time::from_secs(scene.time_s);
            let update = tiles_update(t, tiles.all(scene.bed));
            self.writer.write_live(self.channels.terrain, t, update);
        }
        if self.scene.due(scene.time_s) {
            self.log_scene(scene);
        }
        if self.terrain_every.due(scene.time_s) {
            self.log_model(scene);
            let points: Vec<[f64; 2]> = scene
                .tracks
                .iter()
                .map(|t| [t.pose.translation_m[0], t.pose.translation_m[1]])
                .collect();
            let changed = self
                .terrain
                .as_mut()
                .map(|tiles| tiles.changed(scene.bed, &points, RUT_RADIUS_M))
                .unwrap_or_default();
            self.tiles(Time::from_secs(scene.time_s), changed);
        }
        if self.particles_every.due(scene.time_s) {
            self.log_particles(scene);
        }
    }

    /// Logs a mission event on `/events`.
    pub fn event(&mut self, time_s: f64, text: &str) {
        let t = Time::from_secs(time_s);
        let log = fg::Log {
            timestamp: t,
            level: fg::LOG_INFO,
            message: text.into(),
            name: "uatv".into(),
            file: String::new(),
            line: 0,
        };
        self.write(self.channels.events, t, log);
    }

    /// When the next scene is due, s.
    pub fn scene_due(&self) -> f64 {
        self.scene
            .next_s()
            .min(self.terrain_every.next_s())
            .min(self.particles_every.next_s())
    }

    /// Writes the summary and closes the file (`None` with only a live server); reports the
    /// first error met while writing.
    pub fn finish(self) -> Result<Option<PathBuf>, RecordingError> {
        self.writer.finish()
    }
}
