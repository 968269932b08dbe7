//! Rerun `.rrd` recording: the vehicle on the terrain in 3D, time series and mission events,
//! on one timeline `sim_time` in simulated seconds, with a blueprint so the viewer opens on
//! the scene and the main plots.
//!
//! Entity paths:
//! - `world/terrain/tile_III_JJ`: ground meshes ([`crate::terrain_mesh`]); `world/water`: the
//!   still-water plane;
//! - `world/vehicle/hull`, `world/vehicle/<track>`: transforms, each with a `shape` child of
//!   boxes from the URDF's visual geometry; `world/chase`: the hull's position and heading,
//!   the chase view's frame; `world/ground_near`: the ground around the vehicle;
//! - `world/contact/<track>`: the soil force at each belt station, 1 m per [`ARROW_N_PER_M`] N,
//!   each arrow ending at its station;
//! - `world/load/pipeline` (cylinders) or `world/load/rig` (the dynamometer hitch);
//! - `world/dem/patch_<k>`: DEM particles under a track on a DEM patch, blue (still) to red
//!   (≥ 0.5 m/s), at `Rates::particles_hz`, with the terrain tiles cut out under them;
//! - `plots/force/{drawbar_pull_n,hitch_tension_n}`, `plots/speed_m_s`,
//!   `plots/{slip,sinkage_mm,torque_nm,power_w}/<track>`, `plots/water/{buoyancy_n,thrust_n}`;
//! - `events`: mission events as a text log.
//!
//! Time series, transforms, contact arrows and the load are buffered and sent as columns
//! ([`crate::columns`]); colours and the pipeline's sizes, which do not change, are logged
//! once as static. Terrain tiles, DEM particles and events are logged as they come.

use std::path::{Path, PathBuf};

use glam::{EulerRot, Quat};
use rerun::blueprint::components::PanelState;
use rerun::blueprint::{
    Blueprint, BlueprintPanel, Horizontal, SelectionPanel, Spatial3DView, Tabs, TextLogView,
    TimePanel, TimeSeriesView, Vertical,
};
use rerun::{RecordingStream, SerializationResult, SerializedComponentColumn};
use sim::observer::Sample;
use sim::scene::{BodyPose, Load, Scene};
use vehicle_models::urdf::VisualBox;
use vehicle_models::{TRACKS, Track, Vehicle};

use crate::columns::Rows;
use crate::rerun_live::{LiveLog, RerunLive, open_stream};
use crate::terrain_mesh::{TerrainTiles, TileMesh};
use crate::{Every, Rates, RecordingError};

/// Station force drawn as an arrow one metre long, N.
pub const ARROW_N_PER_M: f32 = 5_000.0;
/// Timeline name (simulated seconds).
pub const TIMELINE: &str = "sim_time";
/// Radius around each track within which rutted tiles are re-sent, m.
const RUT_RADIUS_M: f64 = 2.0;
/// The chase frame: the hull's position and heading.
pub const CHASE: &str = "world/chase";
/// The ground around the vehicle drawn in the chase view, one mesh.
pub const GROUND_NEAR: &str = "world/ground_near";
/// Radius of ground drawn around the vehicle in the chase view, m (the hull is ~3 m long): it
/// sets the chase camera's distance, which frames the bounds of what the view shows.
const GROUND_NEAR_RADIUS_M: f64 = 4.0;
/// Vertex spacing of that ground, in bed cells (0.4 m at the beach's 0.1 m cells).
const GROUND_NEAR_STRIDE: usize = 4;
/// Travel after which the ground around the vehicle is drawn again, m.
const GROUND_NEAR_RESEND_M: f64 = 2.0;

/// A body's position, m, and orientation.
pub(crate) type Pose = ([f32; 3], Quat);
/// A contact arrow: vector and origin, m.
type Arrow = ([f32; 3], [f32; 3]);
/// Component columns of buffered rows.
pub(crate) type Columns = SerializationResult<Vec<SerializedComponentColumn>>;

/// Scalars, one per row, or none: an empty row breaks the plotted line (slip afloat).
pub(crate) fn encode_scalars(values: Vec<f64>, lengths: &[usize]) -> Columns {
    Ok(rerun::Scalars::new(values)
        .columns(lengths.iter().copied())?
        .collect())
}

pub(crate) fn encode_transforms(poses: Vec<Pose>, _: &[usize]) -> Columns {
    Ok(rerun::Transform3D::update_fields()
        .with_many_translation(poses.iter().map(|p| p.0))
        .with_many_quaternion(poses.iter().map(|p| quat(p.1)))
        .columns_of_unit_batches()?
        .collect())
}

fn encode_arrows(arrows: Vec<Arrow>, lengths: &[usize]) -> Columns {
    Ok(rerun::Arrows3D::update_fields()
        .with_vectors(arrows.iter().map(|a| a.0))
        .with_origins(arrows.iter().map(|a| a.1))
        .columns(lengths.iter().copied())?
        .collect())
}

fn encode_cylinders(poses: Vec<Pose>, lengths: &[usize]) -> Columns {
    Ok(rerun::Cylinders3D::update_fields()
        .with_centers(poses.iter().map(|p| p.0))
        .with_quaternions(poses.iter().map(|p| quat(p.1)))
        .columns(lengths.iter().copied())?
        .collect())
}

fn encode_points(points: Vec<[f32; 3]>, lengths: &[usize]) -> Columns {
    Ok(rerun::Points3D::update_fields()
        .with_positions(points)
        .columns(lengths.iter().copied())?
        .collect())
}

/// Buffered rows of the load's geometry.
enum LoadRows {
    Pipeline(Rows<Pose>),
    Rig(Rows<[f32; 3]>),
}

/// Colour of the load (pipeline or hitch).
const LOAD_COLOR: [u8; 3] = [230, 120, 20];

/// Writes a `.rrd` file, streams to a live viewer, or both.
pub struct RerunSink {
    rec: RecordingStream,
    /// The file, or the viewer's address (errors name it).
    path: PathBuf,
    /// Whether a file is written.
    to_file: bool,
    terrain: Option<TerrainTiles>,
    scene: Every,
    series_every: Every,
    terrain_every: Every,
    particles_every: Every,
    /// Each time series, and whether its last row had a value.
    series: Vec<(Rows<f64>, bool)>,
    /// The hull's transform, then each track's.
    poses: Vec<Rows<Pose>>,
    /// Each track's contact arrows.
    arrows: [Rows<Arrow>; TRACKS],
    load: Option<LoadRows>,
    /// Where the ground around the vehicle was last drawn (x, y), m.
    ground_near_at: Option<[f64; 2]>,
    error: Option<RecordingError>,
}

/// Keeps the first logging error met for `path` in `slot` (logging goes on after one; the
/// error is reported when the file is finished).
pub(crate) fn keep_first(
    slot: &mut Option<RecordingError>,
    path: &Path,
    result: Result<(), rerun::RecordingStreamError>,
) {
    if let (Err(e), None) = (result, &slot) {
        *slot = Some(RecordingError::write(path, e));
    }
}

/// Flushes and disconnects `rec`, the recording named `path` (its file, or the viewer's
/// address); returns the file written (`None` for a live stream alone), or `error` (the first
/// met while logging) or the flush's.
pub(crate) fn close(
    rec: &RecordingStream,
    path: PathBuf,
    to_file: bool,
    error: Option<RecordingError>,
) -> Result<Option<PathBuf>, RecordingError> {
    let flushed = rec.flush_blocking();
    rec.disconnect();
    match (error, flushed) {
        (Some(e), _) => Err(e),
        (None, Err(e)) => Err(RecordingError::Flush {
            path,
            message: e.to_string(),
        }),
        (None, Ok(())) => Ok(Some(path).filter(|_| to_file)),
    }
}

pub(crate) fn quat(q: Quat) -> rerun::Quaternion {
    rerun::Quaternion::from_xyzw(q.to_array())
}

fn pose_quat(p: &BodyPose) -> Quat {
    let [x, y, z, w] = p.rotation_xyzw.map(|v| v as f32);
    Quat::from_xyzw(x, y, z, w)
}

pub(crate) fn v32(v: [f64; 3]) -> [f32; 3] {
    v.map(|c| c as f32)
}

fn mesh(t: TileMesh) -> rerun::Mesh3D {
    rerun::Mesh3D::new(t.positions)
        .with_vertex_normals(t.normals)
        .with_vertex_colors(
            t.colors
                .into_iter()
                .map(|[r, g, b, a]| rerun::Color::from_unmultiplied_rgba(r, g, b, a)),
        )
        .with_triangle_indices(t.triangles)
}

/// The chase frame of a hull at `hull`: its position, and its heading without pitch and roll
/// (a chase camera that rolled with the hull would tilt the horizon).
fn chase_pose(hull: &BodyPose) -> Pose {
    let (yaw, _, _) = pose_quat(hull).to_euler(EulerRot::ZYX);
    (v32(hull.translation_m), Quat::from_rotation_z(yaw))
}

fn boxes(visuals: &[VisualBox], color: [u8; 3]) -> rerun::Boxes3D {
    rerun::Boxes3D::from_centers_and_sizes(
        visuals.iter().map(|v| v32(v.origin_m)),
        visuals.iter().map(|v| v32(v.size_m)),
    )
    .with_quaternions(visuals.iter().map(|v| {
        let [r, p, y] = v.rpy_rad.map(|a| a as f32);
        quat(Quat::from_euler(EulerRot::ZYX, y, p, r))
    }))
    .with_colors([rerun::Color::from_rgb(color[0], color[1], color[2])])
    .with_fill_mode(rerun::FillMode::Solid)
}

/// Particle colour by speed: blue at rest to red at [`FULL_COLOR_SPEED_M_S`] and beyond.
pub(crate) fn speed_color(v: f32) -> rerun::Color {
    let u = (v / FULL_COLOR_SPEED_M_S).clamp(0.0, 1.0);
    rerun::Color::from_rgb((40.0 + 215.0 * u) as u8, 60, (230.0 - 190.0 * u) as u8)
}

/// Particle speed drawn fully red, m/s (the belt runs at about 1 m/s; soil ahead of the
/// grousers moves at a fraction of it).
const FULL_COLOR_SPEED_M_S: f32 = 0.5;

fn blueprint() -> Blueprint {
    let per_track = |name: &str, quantity: &str| {
        TimeSeriesView::new(name).with_origin(format!("/plots/{quantity}"))
    };
    Blueprint::new(Horizontal::new([
        Vertical::new([
            // The chase view: in the frame that follows the hull's position and heading (not
            // its pitch and roll), so the eye rides behind the vehicle at the distance that
            // frames it and the ground around it; the beach's other tiles and the pipeline
            // would zoom it out to the whole beach.
            Spatial3DView::new("Chase: vehicle, soil force at each belt station, ground")
                .with_origin(format!("/{CHASE}"))
                .with_contents([
                    "/world/vehicle/**".to_string(),
                    "/world/contact/**".to_string(),
                    format!("/{GROUND_NEAR}"),
                ])
                .into(),
            Spatial3DView::new("Overview: the beach, the vehicle and the pipeline")
                .with_origin("/world")
                .with_contents(["/world/**", &format!("- /{GROUND_NEAR}")])
                .into(),
            TextLogView::new("Mission events")
                .with_origin("/events")
                .into(),
        ])
        .with_row_shares([3.0, 2.0, 1.0])
        .into(),
        Vertical::new([
            TimeSeriesView::new("Drawbar pull and hitch tension (N)")
                .with_origin("/plots/force")
                .into(),
            TimeSeriesView::new("Forward speed (m/s)")
                .with_origin("/plots/speed_m_s")
                .into(),
            per_track("Slip per track", "slip").into(),
            Tabs::new([
                per_track("Sinkage per track (mm)", "sinkage_mm").into(),
                per_track("Motor torque per track (N·m)", "torque_nm").into(),
                per_track("Motor power per track (W)", "power_w").into(),
                TimeSeriesView::new("Buoyancy and propulsor thrust (N)")
                    .with_origin("/plots/water")
                    .into(),
            ])
            .into(),
        ])
        .into(),
    ]))
    // The views get the whole window (the time panel keeps its bar); the panels open with a click.
    .with_blueprint_panel(BlueprintPanel::from_state(PanelState::Collapsed))
    .with_selection_panel(SelectionPanel::from_state(PanelState::Collapsed))
    .with_time_panel(TimePanel::new().with_state(PanelState::Collapsed))
}

impl RerunSink {
    /// Opens the recording of `vehicle`, named `title` in the viewer, to `file`, `live` or both.
    pub fn create(
        file: Option<&Path>,
        live: Option<&RerunLive>,
        log: &LiveLog,
        vehicle: &Vehicle,
        title: &str,
        rates: Rates,
    ) -> Result<Self, RecordingError> {
        let (rec, path) = open_stream(file, live, log, title, blueprint())?;
        let poses = std::iter::once("world/vehicle/hull".to_string())
            .chain(Track::ALL.map(|t| format!("world/vehicle/{t}")))
            .chain([CHASE.to_string()])
            .map(|p| Rows::new(p, TIMELINE, encode_transforms))
            .collect();
        let arrows =
            Track::ALL.map(|t| Rows::new(format!("world/contact/{t}"), TIMELINE, encode_arrows));
        let mut sink = Self {
            rec,
            path,
            to_file: file.is_some(),
            poses,
            arrows,
            load: None,
            terrain: None,
            ground_near_at: None,
            scene: Every::new(rates.scene_hz),
            series_every: Every::new(rates.series_hz),
            terrain_every: Every::new(rates.terrain_hz),
            particles_every: Every::new(rates.particles_hz),
            series: Vec::new(),
            error: None,
        };
        sink.static_layout(vehicle)?;
        Ok(sink)
    }

    fn static_layout(&mut self, vehicle: &Vehicle) -> Result<(), RecordingError> {
        let rec = &self.rec;
        let wrap = |e| RecordingError::write(&self.path, e);
        rec.log_static("world", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP())
            .map_err(wrap)?;
        rec.log_static(
            "world/vehicle/hull/shape",
            &boxes(&vehicle.hull_visuals, [70, 90, 110]),
        )
        .map_err(wrap)?;
        for track in Track::ALL {
            rec.log_static(
                format!("world/vehicle/{track}/shape"),
                &boxes(&vehicle.tracks[track].visuals, [40, 40, 40]),
            )
            .map_err(wrap)?;
            rec.log_static(
                format!("world/contact/{track}"),
                &rerun::Arrows3D::update_fields()
                    .with_colors([rerun::Color::from_rgb(220, 60, 40)]),
            )
            .map_err(wrap)?;
        }
        let line = |path: String, name: &str| {
            rec.log_static(path, &rerun::SeriesLines::new().with_names([name]))
        };
        line("plots/force/drawbar_pull_n".into(), "drawbar pull").map_err(wrap)?;
        line("plots/force/hitch_tension_n".into(), "hitch tension").map_err(wrap)?;
        line("plots/speed_m_s".into(), "forward speed").map_err(wrap)?;
        line("plots/water/buoyancy_n".into(), "buoyancy").map_err(wrap)?;
        line("plots/water/thrust_n".into(), "propulsor thrust").map_err(wrap)?;
        for q in ["slip", "sinkage_mm", "torque_nm", "power_w"] {
            for track in Track::ALL {
                line(format!("plots/{q}/{track}"), track.label()).map_err(wrap)?;
            }
        }
        Ok(())
    }

    fn keep(&mut self, result: Result<(), rerun::RecordingStreamError>) {
        keep_first(&mut self.error, &self.path, result);
    }

    /// Adds `value` at `t` to the `k`-th series of `record_series`' order; `None` leaves the
    /// series out there, with one empty row where it stops so the line breaks.
    fn push(&mut self, k: usize, path: impl FnOnce() -> String, t: f64, value: Option<f64>) {
        if k == self.series.len() {
            self.series
                .push((Rows::new(path(), TIMELINE, encode_scalars), true));
        }
        let (rows, shown) = &mut self.series[k];
        let result = match value {
            Some(v) => rows.push(&self.rec, t, [v]),
            None if *shown => rows.push(&self.rec, t, []),
            None => Ok(()),
        };
        *shown = value.is_some();
        self.keep(result);
    }

    fn log_tiles(&mut self, tiles: Vec<TileMesh>) {
        for t in tiles {
            let path = format!("world/terrain/tile_{:03}_{:02}", t.key.0, t.key.1);
            let result = self.rec.log(path, &mesh(t));
            self.keep(result);
        }
    }

    fn first_scene(&mut self, scene: &Scene<'_>) {
        self.rec.set_duration_secs(TIMELINE, 0.0);
        let tiles = TerrainTiles::new(scene.bed);
        self.log_tiles(tiles.all(scene.bed));
        self.terrain = Some(tiles);
        if let Some(level) = scene.water_level_m {
            let g = scene.bed.grid();
            // The water plane spans the bed where its undisturbed surface lies below the level.
            let x0 = g.origin_m[0];
            let wet = (0..g.nx)
                .map(|i| x0 + (i as f64 + 0.5) * g.cell_m[0])
                .take_while(|&x| scene.bed.surface(x, 0.0).0 < level)
                .last();
            if let Some(x1) = wet {
                let width = g.cell_m[1] * g.ny as f64 + 20.0;
                let water = rerun::Boxes3D::from_mins_and_sizes(
                    [[
                        x0 as f32 - 10.0,
                        g.origin_m[1] as f32 - 10.0,
                        level as f32 - 0.01,
                    ]],
                    [[(x1 - x0) as f32 + 10.0, width as f32, 0.01]],
                )
                .with_colors([rerun::Color::from_unmultiplied_rgba(40, 110, 190, 90)])
                .with_fill_mode(rerun::FillMode::Solid);
                let result = self.rec.log_static("world/water", &water);
                self.keep(result);
            }
        }
    }

    fn log_scene(&mut self, scene: &Scene<'_>) {
        if self.load.is_none() {
            self.load = self.first_load(&scene.load);
        }
        let (rec, t) = (&self.rec, scene.time_s);
        let pose = |p: &BodyPose| (v32(p.translation_m), pose_quat(p));
        let bodies = std::iter::once(&scene.hull).chain(scene.tracks.iter().map(|t| &t.pose));
        let mut results = Vec::new();
        let chase = chase_pose(&scene.hull);
        for (rows, p) in self.poses.iter_mut().zip(bodies.map(pose).chain([chase])) {
            results.push(rows.push(rec, t, [p]));
        }
        for (rows, track) in self.arrows.iter_mut().zip(&scene.tracks) {
            // Each arrow ends at its station, so it shows the soil pushing on the belt from
            // below instead of vanishing into the track's box.
            let arrow = |s: &sim::scene::StationForce| {
                let (p, v) = (v32(s.point_m), v32(s.force_n).map(|c| c / ARROW_N_PER_M));
                (v, [p[0] - v[0], p[1] - v[1], p[2] - v[2]])
            };
            results.push(rows.push(rec, t, track.stations.iter().map(arrow)));
        }
        match (&mut self.load, &scene.load) {
            (Some(LoadRows::Pipeline(rows)), Load::Pipeline { segments, .. }) => {
                // Cylinders run along their local z; segments along their body x.
                let to_x = Quat::from_rotation_y(std::f32::consts::FRAC_PI_2);
                let segment = |s: &BodyPose| (v32(s.translation_m), pose_quat(s) * to_x);
                results.push(rows.push(rec, t, segments.iter().map(segment)));
            }
            (Some(LoadRows::Rig(rows)), Load::Rig { hitch_m }) => {
                results.push(rows.push(rec, t, [v32(*hitch_m)]));
            }
            _ => {}
        }
        for r in results {
            self.keep(r);
        }
    }

    /// Logs the DEM particles, and the terrain tiles re-cut round their footprints.
    fn log_particles(&mut self, scene: &Scene<'_>) {
        let t = scene.time_s;
        if let Some(tiles) = &mut self.terrain {
            let cut = tiles.cut(scene.bed, &scene.cutouts);
            self.rec.set_duration_secs(TIMELINE, t);
            self.log_tiles(cut);
        }
        if !scene.particles.is_empty() {
            self.rec.set_duration_secs(TIMELINE, t);
        }
        for (k, p) in scene.particles.iter().enumerate() {
            let points = rerun::Points3D::new(p.positions_m.iter().copied())
                .with_radii(p.radii_m.iter().copied())
                .with_colors(p.speeds_m_s.iter().map(|&v| speed_color(v)));
            let result = self.rec.log(format!("world/dem/patch_{k}"), &points);
            self.keep(result);
        }
    }

    /// Logs the load's fixed parts (sizes, colour) as static and opens its buffer.
    fn first_load(&mut self, load: &Load) -> Option<LoadRows> {
        let color = [rerun::Color::from_rgb(
            LOAD_COLOR[0],
            LOAD_COLOR[1],
            LOAD_COLOR[2],
        )];
        let (rows, result) = match load {
            Load::Pipeline {
                segments,
                radius_m,
                segment_length_m,
            } => {
                let n = segments.len();
                let path = "world/load/pipeline";
                let fixed = rerun::Cylinders3D::from_lengths_and_radii(
                    vec![*segment_length_m as f32; n],
                    vec![*radius_m as f32; n],
                )
                .with_colors(color);
                (
                    LoadRows::Pipeline(Rows::new(path, TIMELINE, encode_cylinders)),
                    self.rec.log_static(path, &fixed),
                )
            }
            Load::Rig { .. } => {
                let path = "world/load/rig";
                let fixed = rerun::Points3D::update_fields()
                    .with_radii([0.08])
                    .with_colors(color);
                (
                    LoadRows::Rig(Rows::new(path, TIMELINE, encode_points)),
                    self.rec.log_static(path, &fixed),
                )
            }
            Load::None => return None,
        };
        self.keep(result);
        Some(rows)
    }

    /// Draws the ground around the hull again once it has moved [`GROUND_NEAR_RESEND_M`].
    fn log_ground_near(&mut self, scene: &Scene<'_>) {
        let [x, y, _] = scene.hull.translation_m;
        let moved = self
            .ground_near_at
            .is_none_or(|[x0, y0]| (x - x0).hypot(y - y0) >= GROUND_NEAR_RESEND_M);
        let Some(tiles) = self.terrain.as_ref().filter(|_| moved) else {
            return;
        };
        let m = tiles.near(scene.bed, [x, y], GROUND_NEAR_RADIUS_M, GROUND_NEAR_STRIDE);
        self.ground_near_at = Some([x, y]);
        self.rec.set_duration_secs(TIMELINE, scene.time_s);
        let result = self.rec.log(GROUND_NEAR, &mesh(m));
        self.keep(result);
    }

    fn log_ruts(&mut self, scene: &Scene<'_>) {
        let points: Vec<[f64; 2]> = scene
            .tracks
            .iter()
            .map(|t| [t.pose.translation_m[0], t.pose.translation_m[1]])
            .collect();
        if let Some(tiles) = &mut self.terrain {
            let changed = tiles.changed(scene.bed, &points, RUT_RADIUS_M);
            self.rec.set_duration_secs(TIMELINE, scene.time_s);
            self.log_tiles(changed);
        }
    }

    fn record_series(&mut self, s: &Sample) {
        let t = s.time_s;
        let fixed = [
            ("plots/force/drawbar_pull_n", s.terrain_force_x_n),
            ("plots/force/hitch_tension_n", s.hitch_tension_n),
            ("plots/speed_m_s", s.forward_speed_m_s()),
            ("plots/water/buoyancy_n", s.buoyancy_n),
            ("plots/water/thrust_n", s.thrust_n),
        ];
        let mut k = 0;
        for (path, v) in fixed {
            self.push(k, || path.to_string(), t, Some(v));
            k += 1;
        }
        // Slip has no meaning afloat and sinkage none off the soil: both are left out there.
        let slips = s.slips_aground();
        for track in Track::ALL {
            let tr = &s.tracks[track];
            let on_soil = tr.normal_n > 0.0;
            let quantities = [
                ("slip", slips[track]),
                ("sinkage_mm", on_soil.then_some(tr.sinkage_m * 1e3)),
                ("torque_nm", Some(tr.torque_nm)),
                ("power_w", Some(tr.power_w)),
            ];
            for (q, v) in quantities {
                let path = format!("plots/{q}/{track}");
                self.push(k, || path, t, v);
                k += 1;
            }
        }
    }

    /// Logs a mission event to `events`.
    pub fn event(&mut self, time_s: f64, text: &str) {
        self.rec.set_duration_secs(TIMELINE, time_s);
        let result = self.rec.log("events", &rerun::TextLog::new(text));
        self.keep(result);
    }

    /// When the next scene is due, s.
    pub fn scene_due(&self) -> f64 {
        self.scene
            .next_s()
            .min(self.terrain_every.next_s())
            .min(self.particles_every.next_s())
    }

    /// Sends what is buffered and closes the file and stream (the file, `None` for a live
    /// stream alone); reports the first error met while logging.
    pub fn finish(mut self) -> Result<Option<PathBuf>, RecordingError> {
        let rec = &self.rec;
        let mut results: Vec<_> = self.series.iter_mut().map(|r| r.0.send(rec)).collect();
        results.extend(self.poses.iter_mut().map(|r| r.send(rec)));
        results.extend(self.arrows.iter_mut().map(|r| r.send(rec)));
        results.extend(match &mut self.load {
            Some(LoadRows::Pipeline(r)) => Some(r.send(rec)),
            Some(LoadRows::Rig(r)) => Some(r.send(rec)),
            None => None,
        });
        for r in results {
            self.keep(r);
        }
        close(&self.rec, self.path, self.to_file, self.error)
    }

    /// Takes a sample (time series at the series rate).
    pub fn record(&mut self, sample: &Sample) {
        if self.series_every.due(sample.time_s) {
            self.record_series(sample);
        }
    }

    /// Takes a scene (geometry at the scene rate, ruts at the terrain rate).
    pub fn record_scene(&mut self, scene: &Scene<'_>) {
        if self.terrain.is_none() {
            self.first_scene(scene);
        }
        if self.scene.due(scene.time_s) {
            self.log_scene(scene);
        }
        if self.terrain_every.due(scene.time_s) {
            self.log_ruts(scene);
            self.log_ground_near(scene);
        }
        if self.particles_every.due(scene.time_s) {
            self.log_particles(scene);
        }
    }
}
