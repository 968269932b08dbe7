//! Recording of a DEM soil-bin drag test (`uatv soil-bin --dem --rrd/--mcap`): the particles
//! coloured by speed, the shoe, and its thrust, vertical reaction and sinkage, on the
//! timeline `sim_time` in simulated seconds.
//!
//! Rerun entities: `world/bin` (the bin's outline), `world/shoe` (transform, with a `shape`
//! child of the shoe's boxes), `world/particles` (blue at rest to red at 0.5 m/s),
//! `plots/force/{thrust_n,vertical_n}`, `plots/sinkage_mm`. MCAP topics: `/tf` (`world` →
//! `shoe`), `/shoe/model` (`foxglove.SceneUpdate`: the shoe's boxes and the bin),
//! `/dem/particles` (`foxglove.PointCloud` with fields x, y, z, speed: colour by `speed` in
//! Foxglove's 3D panel), `/shoe/state` (`uatv.ShoeState`).

use std::path::PathBuf;

use glam::{DMat3, DQuat, Quat};
use rerun::RecordingStream;
use rerun::blueprint::{Blueprint, Horizontal, Spatial3DView, TimeSeriesView, Vertical};
use serde::Serialize;
use serde_json::json;
use terrain::dem::{DemWorld, ParticleSnapshot, Rot3, Shape, V3};

use crate::columns::Rows;
use crate::foxglove::{
    self as fg, Color, Cube, FrameTransform, FrameTransforms, SceneEntity, SceneUpdate, Time,
};
use crate::mcap_sink::particle_cloud;
use crate::mcap_thread::{McapSetup, McapThread};
use crate::rerun_live::open_stream;
use crate::rerun_sink::{
    Pose, TIMELINE, close, encode_scalars, encode_transforms, keep_first, quat, speed_color,
};
use crate::{Every, Rates, RecordingError, Targets};

/// One sample of a drag test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShoeSample {
    /// Time from the start of the test, s.
    pub time_s: f64,
    /// The shoe's reference point, m (the shoe does not rotate in the test).
    pub position_m: [f64; 3],
    /// Soil thrust on the shoe, N.
    pub thrust_n: f64,
    /// Vertical soil reaction, N.
    pub vertical_n: f64,
    /// Sinkage of the grouser tips below the initial surface, m.
    pub sinkage_m: f64,
}

/// A box of the shoe: centre, m, orientation and half edges, m (shoe frame).
#[derive(Debug, Clone, Copy, PartialEq)]
struct ShoeBox {
    center: [f64; 3],
    rotation: DQuat,
    half: [f64; 3],
}

fn xyz(v: V3) -> [f64; 3] {
    [v.x, v.y, v.z]
}

fn rotation(r: &Rot3) -> DQuat {
    // `rows` are the rows of the body-to-world matrix; glam builds from columns.
    let [a, b, c] = r.rows.map(|v| glam::DVec3::from(xyz(v)));
    DQuat::from_mat3(&DMat3::from_cols(a, b, c).transpose())
}

fn shoe_boxes(shapes: &[Shape]) -> Vec<ShoeBox> {
    shapes
        .iter()
        .filter_map(|s| match s {
            Shape::Box { center, rot, half } => Some(ShoeBox {
                center: xyz(*center),
                rotation: rotation(rot),
                half: xyz(*half),
            }),
            // The drag-test shoe is boxes only.
            Shape::Plane { .. } | Shape::Idler { .. } => None,
        })
        .collect()
}

/// Writes the `.rrd` of a drag test.
struct DemRerun {
    rec: RecordingStream,
    /// The file, or the viewer's address (errors name it).
    path: PathBuf,
    /// Whether a file is written.
    to_file: bool,
    shoe: Rows<Pose>,
    series: [Rows<f64>; 3],
    particles: Every,
    error: Option<RecordingError>,
}

fn blueprint() -> Blueprint {
    Blueprint::new(Horizontal::new([
        Spatial3DView::new("Soil bin: particles by speed (blue still, red ≥ 0.5 m/s) and the shoe")
            .with_origin("/world")
            .into(),
        Vertical::new([
            TimeSeriesView::new("Thrust and vertical reaction (N)")
                .with_origin("/plots/force")
                .into(),
            TimeSeriesView::new("Sinkage (mm)")
                .with_origin("/plots/sinkage_mm")
                .into(),
        ])
        .into(),
    ]))
}

impl DemRerun {
    fn create(
        targets: &Targets,
        title: &str,
        bin_m: [f64; 3],
        boxes: &[ShoeBox],
        rates: Rates,
    ) -> Result<Self, RecordingError> {
        let (rec, path) = open_stream(
            targets.rrd.as_deref(),
            targets.rerun_live.as_ref(),
            &targets.log,
            title,
            blueprint(),
        )?;
        let wrap = |e| RecordingError::write(&path, e);
        rec.log_static("world", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP())
            .map_err(wrap)?;
        let f = |v: [f64; 3]| v.map(|c| c as f32);
        rec.log_static(
            "world/bin",
            &rerun::Boxes3D::from_mins_and_sizes([[0.0; 3]], [f(bin_m)])
                .with_colors([rerun::Color::from_rgb(150, 150, 150)]),
        )
        .map_err(wrap)?;
        rec.log_static(
            "world/shoe/shape",
            &rerun::Boxes3D::from_centers_and_half_sizes(
                boxes.iter().map(|b| f(b.center)),
                boxes.iter().map(|b| f(b.half)),
            )
            .with_quaternions(boxes.iter().map(|b| quat(b.rotation.as_quat())))
            .with_colors([rerun::Color::from_rgb(40, 40, 40)])
            .with_fill_mode(rerun::FillMode::Solid),
        )
        .map_err(wrap)?;
        let paths = [
            "plots/force/thrust_n",
            "plots/force/vertical_n",
            "plots/sinkage_mm",
        ];
        for (p, name) in paths.iter().zip(["thrust", "vertical reaction", "sinkage"]) {
            rec.log_static(*p, &rerun::SeriesLines::new().with_names([name]))
                .map_err(wrap)?;
        }
        Ok(Self {
            rec,
            path,
            to_file: targets.rrd.is_some(),
            shoe: Rows::new("world/shoe", TIMELINE, encode_transforms),
            series: paths.map(|p| Rows::new(p, TIMELINE, encode_scalars)),
            particles: Every::new(rates.scene_hz),
            error: None,
        })
    }

    fn record(&mut self, s: &ShoeSample, snapshot: &mut dyn FnMut() -> ParticleSnapshot) {
        let (rec, t) = (&self.rec, s.time_s);
        let mut results =
            vec![
                self.shoe
                    .push(rec, t, [(s.position_m.map(|c| c as f32), Quat::IDENTITY)]),
            ];
        let values = [s.thrust_n, s.vertical_n, s.sinkage_m * 1e3];
        for (rows, v) in self.series.iter_mut().zip(values) {
            results.push(rows.push(rec, t, [v]));
        }
        if self.particles.due(t) {
            let p = snapshot();
            rec.set_duration_secs(TIMELINE, t);
            results.push(
                rec.log(
                    "world/particles",
                    &rerun::Points3D::new(p.positions_m.iter().copied())
                        .with_radii(p.radii_m.iter().copied())
                        .with_colors(p.speeds_m_s.iter().map(|&v| speed_color(v))),
                ),
            );
        }
        for r in results {
            keep_first(&mut self.error, &self.path, r);
        }
    }

    fn finish(mut self) -> Result<Option<PathBuf>, RecordingError> {
        let rec = &self.rec;
        let mut results = vec![self.shoe.send(rec)];
        results.extend(self.series.iter_mut().map(|r| r.send(rec)));
        for r in results {
            keep_first(&mut self.error, &self.path, r);
        }
        close(&self.rec, self.path, self.to_file, self.error)
    }
}

/// `uatv.ShoeState`: the shoe's forces and sinkage.
#[derive(Debug, Clone, Serialize)]
struct ShoeState {
    timestamp: Time,
    thrust_n: f64,
    vertical_n: f64,
    sinkage_m: f64,
}

fn shoe_state_schema() -> serde_json::Value {
    let number = |d: &str| json!({"type": "number", "description": d});
    json!({"type": "object", "title": "uatv.ShoeState", "properties": {
        "timestamp": {"type": "object", "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer"}}},
        "thrust_n": number("soil thrust on the shoe (against the drag), N"),
        "vertical_n": number("vertical soil reaction, N"),
        "sinkage_m": number("sinkage of the grouser tips below the initial surface, m")}})
}

/// Writes the `.mcap` of a drag test.
struct DemMcap {
    writer: McapThread,
    tf: u16,
    model: u16,
    particles: u16,
    state: u16,
    model_entities: Option<Vec<SceneEntity>>,
    particles_every: Every,
    state_every: Every,
}

impl DemMcap {
    fn create(
        targets: &Targets,
        bin_m: [f64; 3],
        boxes: &[ShoeBox],
        rates: Rates,
    ) -> Result<Self, RecordingError> {
        let mut file = McapSetup::for_targets(targets)?;
        let tf = file.channel(
            "foxglove.FrameTransforms",
            &fg::frame_transforms_schema(),
            "/tf",
        )?;
        let scene = fg::scene_update_schema();
        let model = file.channel("foxglove.SceneUpdate", &scene, "/shoe/model")?;
        let particles = file.channel(
            "foxglove.PointCloud",
            &fg::point_cloud_schema(),
            "/dem/particles",
        )?;
        let state = file.channel("uatv.ShoeState", &shoe_state_schema(), "/shoe/state")?;
        let t = Time::default();
        let mut shoe = SceneEntity::new(t, "shoe", "shoe");
        shoe.cubes = boxes
            .iter()
            .map(|b| Cube {
                pose: fg::Pose {
                    position: b.center.into(),
                    orientation: [b.rotation.x, b.rotation.y, b.rotation.z, b.rotation.w].into(),
                },
                size: b.half.map(|h| 2.0 * h).into(),
                color: Color::rgba8([40, 40, 40, 255]),
            })
            .collect();
        let mut bin = SceneEntity::new(t, "world", "bin");
        bin.cubes.push(Cube {
            pose: fg::Pose {
                position: bin_m.map(|c| 0.5 * c).into(),
                orientation: fg::Quaternion::default(),
            },
            size: bin_m.into(),
            color: Color::rgba8([150, 150, 150, 40]),
        });
        Ok(Self {
            writer: file.start()?,
            tf,
            model,
            particles,
            state,
            model_entities: Some(vec![shoe, bin]),
            particles_every: Every::new(rates.mcap_scene_hz),
            state_every: Every::new(rates.mcap_series_hz),
        })
    }

    fn record(&mut self, s: &ShoeSample, snapshot: &mut dyn FnMut() -> ParticleSnapshot) {
        let t = Time::from_secs(s.time_s);
        if let Some(entities) = self.model_entities.take() {
            let update = SceneUpdate {
                deletions: Vec::new(),
                entities,
            };
            self.writer.write(self.model, t, update);
        }
        if self.state_every.due(s.time_s) {
            let transform = FrameTransform {
                timestamp: t,
                parent_frame_id: "world".into(),
                child_frame_id: "shoe".into(),
                translation: s.position_m.into(),
                rotation: fg::Quaternion::default(),
            };
            let transforms = vec![transform];
            self.writer
                .write(self.tf, t, FrameTransforms { transforms });
            let state = ShoeState {
                timestamp: t,
                thrust_n: s.thrust_n,
                vertical_n: s.vertical_n,
                sinkage_m: s.sinkage_m,
            };
            self.writer.write(self.state, t, state);
        }
        if self.particles_every.due(s.time_s) {
            let cloud = particle_cloud(t, &snapshot());
            self.writer.write(self.particles, t, cloud);
        }
    }
}

/// The recordings of one drag test: `.rrd`, `.mcap`, both or neither.
pub struct DemRecorders {
    rerun: Option<DemRerun>,
    mcap: Option<DemMcap>,
}

impl DemRecorders {
    /// Opens the requested files for a drag test called `title` in a bin of `bin_m` (length,
    /// width, depth, m, from the origin) with the shoe built from `shoe`'s boxes.
    pub fn open(
        targets: &Targets,
        title: &str,
        bin_m: [f64; 3],
        shoe: &[Shape],
        rates: Rates,
    ) -> Result<Self, RecordingError> {
        let boxes = shoe_boxes(shoe);
        Ok(Self {
            rerun: targets
                .rerun()
                .then(|| DemRerun::create(targets, title, bin_m, &boxes, rates))
                .transpose()?,
            mcap: targets
                .foxglove_any()
                .then(|| DemMcap::create(targets, bin_m, &boxes, rates))
                .transpose()?,
        })
    }

    /// Takes one sample; the particles are read from `world` only when a file is due for them.
    pub fn record(&mut self, sample: &ShoeSample, world: &DemWorld) {
        let mut snapshot = || world.snapshot();
        if let Some(r) = &mut self.rerun {
            r.record(sample, &mut snapshot);
        }
        if let Some(m) = &mut self.mcap {
            m.record(sample, &mut snapshot);
        }
    }

    /// Closes the files; returns their paths, or the first error met while writing.
    pub fn finish(self) -> Result<Vec<PathBuf>, RecordingError> {
        let mut written = Vec::new();
        if let Some(r) = self.rerun {
            written.extend(r.finish()?);
        }
        if let Some(m) = self.mcap {
            written.extend(m.writer.finish()?);
        }
        Ok(written)
    }
}
