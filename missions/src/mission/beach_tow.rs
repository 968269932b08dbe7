//! The beach tow: the vehicle starts afloat off a beach (or anywhere on it), follows a path of
//! waypoints inland by skid steering at a commanded belt speed, thrusting with its propulsor
//! while afloat, and tows a pipeline hitched at its rear until it arrives, stalls or runs out
//! of time.
//!
//! Guidance is line-of-sight path following (Fossen, *Handbook of Marine Craft Hydrodynamics
//! and Motion Control*, 2011, §10.3.2): on the leg from waypoint k to k + 1 with course χ_k
//! and cross-track error e (left of the leg +), the desired heading is χ_k − atan(e/Δ) for a
//! look-ahead distance Δ; the leg switches when the hull passes the perpendicular through its
//! end. Skid steering turns the heading error into a belt-speed difference (right minus left)
//! K·(ψ_d − ψ), limited to the cruise belt speed so no belt reverses; the motors' speed
//! controllers hold the belt speeds.

use std::path::{Path, PathBuf};

use indicatif::ProgressBar;
use serde::{Deserialize, Serialize};
use sim::pipeline::limits::SEGMENTS;
use sim::pipeline::{PipelineNumerics, PipelineSpec};
use sim::rigs::Setup;
use sim::water::{BoxHull, Propulsor, Water};
use sim::{Observer, Recorder, Sample, Sim, SimError, Tee, TrackCommand};
use terrain::beach::Beach;
use terrain::error::check_range;
use terrain::heightfield::Heightfield;
use vehicle_models::{Side, TRACKS, Track};

use super::results::{BeachTowResults, Header, Results, RunTrace, TensionStats};
use super::runner::{Outcome, TRACE_EVERY};
use crate::error::CliError;

/// Clearance kept between the course and the beach strip's along-shore edges, m (the
/// vehicle is 1.8 m wide).
const EDGE_CLEARANCE_M: f64 = 1.5;

/// `[beach_tow.propulsor]`: the water propulsor (thrust law of `sim::water::Propulsor`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PropulsorSection {
    /// Bollard pull, N.
    pub bollard_pull_n: f64,
    /// Speed at which the thrust falls to zero, m/s.
    pub max_speed_m_s: f64,
    /// Share of the weight buoyancy must carry for the propulsor to work (and below which the
    /// vehicle counts as aground for slip and stall).
    pub afloat_share: f64,
    /// Electrical power drawn at full command while the propulsor works, W. The linear
    /// thrust–speed law is that of a propeller at a constant power setting, so the power does
    /// not depend on the speed; it counts in the mission's energy.
    pub input_power_w: f64,
}

/// `[beach_tow.pipeline]`: the towed pipeline (drag coefficients: `PipelineSpec::default`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PipelineSection {
    /// Number of segments (`sim::pipeline::limits::SEGMENTS`).
    #[serde(deserialize_with = "crate::whole::whole::<_, { SEGMENTS.0 }, { SEGMENTS.1 }>")]
    pub segments: usize,
    /// Segment length, m.
    pub segment_length_m: f64,
    /// Outer diameter, m.
    pub outer_diameter_m: f64,
    /// Mass per metre (with contents), kg/m.
    pub mass_per_m_kg_m: f64,
    /// Pipe–ground Coulomb friction coefficient.
    pub friction: f64,
}

impl PipelineSection {
    /// The pipeline specification.
    pub fn spec(&self) -> PipelineSpec {
        PipelineSpec {
            segments: self.segments,
            segment_length_m: self.segment_length_m,
            outer_diameter_m: self.outer_diameter_m,
            mass_per_m_kg_m: self.mass_per_m_kg_m,
            friction: self.friction,
            ..PipelineSpec::default()
        }
    }
}

/// `[beach_tow.capacity]`: the towing-capacity sweep (`uatv compare`): the longest pipeline
/// (whole segments of the mission's segment length) each vehicle tows from `start_m` along the
/// mission's waypoints beyond it, up the dune, to arrival.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CapacitySection {
    /// Start of the capacity runs (x, y), m.
    pub start_m: [f64; 2],
    /// Largest segment count tried.
    #[serde(deserialize_with = "crate::whole::whole::<_, 2, { SEGMENTS.1 }>")]
    pub max_segments: usize,
}

/// `[beach_tow]`: the course, the controller, the end conditions, the hull and the tow.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BeachTowSection {
    /// Beach TOML file (relative: to the mission file's folder, else to the working folder);
    /// default: the built-in beach (`assets/terrain/beach.toml`).
    #[serde(default)]
    pub beach: Option<PathBuf>,
    /// Keep the beach's along-shore undulation (default: off).
    #[serde(default)]
    pub undulation: bool,
    /// Bed cell size, m.
    pub cell_m: f64,
    /// Start of the hull (x cross-shore, inland positive; y along-shore), m. Where the water
    /// is deeper than the hull's floating draft the vehicle starts afloat at that draft.
    pub start_m: [f64; 2],
    /// The path: waypoints (x, y), m, followed in order from the start; the mission arrives
    /// when the hull passes the last one.
    pub waypoints_m: Vec<[f64; 2]>,
    /// Look-ahead distance Δ of the line-of-sight guidance, m.
    pub lookahead_m: f64,
    /// Belt speed commanded on a straight course, m/s.
    pub belt_speed_m_s: f64,
    /// Skid steering: belt-speed difference, right minus left, per radian of heading error
    /// (desired minus actual, + to the left), (m/s)/rad.
    pub heading_gain_m_s_rad: f64,
    /// Mean slip (aground) above which the vehicle counts as stalling.
    pub stall_slip: f64,
    /// Stalling this long ends the mission, s.
    pub stall_s: f64,
    /// Time limit, s.
    pub time_limit_s: f64,
    /// Hull x range (from, to), m, over which the steady hitch tension is averaged: where the
    /// whole pipeline lies on level dry sand (optional).
    #[serde(default)]
    pub steady_x_m: Option<[f64; 2]>,
    /// Buoyant hull box (length, width, height), m, centred on the hull origin: the URDF's
    /// visual box is the superstructure only and cannot float the vehicle.
    pub hull_size_m: [f64; 3],
    /// Hitch point in the hull frame, m.
    pub hitch_m: [f64; 3],
    /// The propulsor, at the rear of the hull box thrusting forward.
    pub propulsor: PropulsorSection,
    /// The pipeline.
    pub pipeline: PipelineSection,
    /// The towing-capacity sweep (optional; `uatv compare` needs it).
    #[serde(default)]
    pub capacity: Option<CapacitySection>,
}

fn input(path: &Path, message: String) -> CliError {
    CliError::Input {
        path: path.to_path_buf(),
        message,
    }
}

impl BeachTowSection {
    /// The beach file (made relative to the mission file's folder when the mission is read).
    pub fn beach_path(&self) -> Option<PathBuf> {
        self.beach.clone()
    }

    /// The beach (undulation removed unless the mission keeps it); `soil` (a preset name or
    /// a soil file) replaces the soil of every zone when given. Errors name the mission file
    /// `mission` and the field.
    pub fn load_beach(&self, mission: &Path, soil: Option<&str>) -> Result<Beach, CliError> {
        let path = self.beach_path();
        let beach = match &path {
            Some(p) => Beach::from_toml_file(p),
            None => Beach::builtin(),
        }
        .map_err(|e| input(mission, format!("field `beach_tow.beach`: {e}")))?;
        if soil.is_none() && (self.undulation || beach.spec().undulation.is_none()) {
            return Ok(beach);
        }
        let mut spec = beach.spec().clone();
        if !self.undulation {
            spec.undulation = None;
        }
        if let Some(s) = soil {
            // Zone soils resolve against the beach file: an override file is made absolute
            // so that it still names the file the user meant.
            let s = if terrain::soil::PRESET_NAMES.contains(&s) {
                s.to_string()
            } else {
                std::path::absolute(s)
                    .map_or_else(|_| s.to_string(), |p| p.to_string_lossy().into_owned())
            };
            spec.name = format!("{} (soil {s} in every zone)", spec.name);
            for z in &mut spec.zones {
                z.soil.clone_from(&s);
            }
        }
        let origin = path.unwrap_or_else(|| "built-in beach".into());
        Beach::new(spec, &origin).map_err(|e| input(mission, format!("field `soil`: {e}")))
    }

    /// Checks every field, naming it and its range, and the course against the beach.
    pub fn validate(&self, path: &Path) -> Result<(), CliError> {
        let w = |e: terrain::ParamError| input(path, e.to_string());
        let o = "beach_tow";
        check_range(o, "cell_m", self.cell_m, 0.02, 1.0, "m").map_err(w)?;
        check_range(o, "lookahead_m", self.lookahead_m, 0.5, 100.0, "m").map_err(w)?;
        check_range(o, "belt_speed_m_s", self.belt_speed_m_s, 0.05, 5.0, "m/s").map_err(w)?;
        let gain = self.heading_gain_m_s_rad;
        check_range(o, "heading_gain_m_s_rad", gain, 0.0, 20.0, "(m/s)/rad").map_err(w)?;
        check_range(o, "stall_slip", self.stall_slip, 0.05, 1.0, "").map_err(w)?;
        check_range(o, "stall_s", self.stall_s, 0.1, 600.0, "s").map_err(w)?;
        check_range(o, "time_limit_s", self.time_limit_s, 0.1, 3600.0, "s").map_err(w)?;
        for (k, &s) in self.hull_size_m.iter().enumerate() {
            let name = ["hull_size_m[0]", "hull_size_m[1]", "hull_size_m[2]"][k];
            check_range(o, name, s, 0.1, 20.0, "m").map_err(w)?;
        }
        for (k, &s) in self.hitch_m.iter().enumerate() {
            let name = ["hitch_m[0]", "hitch_m[1]", "hitch_m[2]"][k];
            check_range(o, name, s, -10.0, 10.0, "m").map_err(w)?;
        }
        let p = "beach_tow.propulsor";
        let q = &self.propulsor;
        check_range(p, "bollard_pull_n", q.bollard_pull_n, 0.0, 1e6, "N").map_err(w)?;
        check_range(p, "max_speed_m_s", q.max_speed_m_s, 0.1, 20.0, "m/s").map_err(w)?;
        check_range(p, "afloat_share", q.afloat_share, 0.0, 1.0, "").map_err(w)?;
        check_range(p, "input_power_w", q.input_power_w, 0.0, 1e7, "W").map_err(w)?;
        self.pipeline
            .spec()
            .validate()
            .map_err(|e| input(path, format!("beach_tow.pipeline: {e}")))?;
        if let Some(c) = &self.capacity {
            let (lo, hi) = sim::pipeline::limits::SEGMENTS;
            check_range(
                "beach_tow.capacity",
                "max_segments",
                c.max_segments as f64,
                2.0,
                hi.max(lo) as f64,
                "",
            )
            .map_err(w)?;
        }
        // The course against the beach.
        let beach = self.load_beach(path, None)?;
        let (x0, x1) = beach.x_range();
        let half = 0.5 * beach.spec().width_m - EDGE_CLEARANCE_M;
        let name = self
            .beach_path()
            .map_or("the built-in beach".to_string(), |p| {
                p.display().to_string()
            });
        let inside = |field: &str, p: [f64; 2]| -> Result<(), CliError> {
            if p[0] >= x0 && p[0] <= x1 && p[1].abs() <= half {
                return Ok(());
            }
            Err(input(
                path,
                format!(
                    "beach_tow.{field} = [{}, {}] is off the beach ({name}): allowed x {x0} ..= {x1} m, \
                     |y| <= {half} m (half the {} m strip less {EDGE_CLEARANCE_M} m)",
                    p[0],
                    p[1],
                    beach.spec().width_m
                ),
            ))
        };
        inside("start_m", self.start_m)?;
        if self.waypoints_m.is_empty() {
            return Err(input(
                path,
                "beach_tow.waypoints_m: needs at least one waypoint".into(),
            ));
        }
        let mut previous = self.start_m;
        for (k, &p) in self.waypoints_m.iter().enumerate() {
            inside(&format!("waypoints_m[{k}]"), p)?;
            let leg = (p[0] - previous[0]).hypot(p[1] - previous[1]);
            if leg < 1.0 {
                return Err(input(
                    path,
                    format!(
                        "beach_tow.waypoints_m[{k}] = [{}, {}] is {leg:.2} m from the point before \
                         it: allowed legs >= 1 m",
                        p[0], p[1]
                    ),
                ));
            }
            previous = p;
        }
        if let Some([a, b]) = self.steady_x_m
            && !(a < b && a >= x0 && b <= x1)
        {
            return Err(input(
                path,
                format!("beach_tow.steady_x_m = [{a}, {b}]: allowed {x0} <= from < to <= {x1} m"),
            ));
        }
        // The pipeline is laid back from the hitch: it must fit on the beach.
        let fits = |field: &str, x: f64, segments: usize| -> Result<(), CliError> {
            let spec = PipelineSpec {
                segments,
                ..self.pipeline.spec()
            };
            let tail = x + self.hitch_m[0] - spec.length_m();
            if tail >= x0 {
                return Ok(());
            }
            Err(input(
                path,
                format!(
                    "beach_tow.pipeline: {segments} segments x {} m = {} m laid back from the hitch \
                     (start {field} x = {x} m) end at x = {tail} m, beyond the seaward end of the \
                     beach ({name}) at x = {x0} m: allowed total length <= {} m",
                    spec.segment_length_m,
                    spec.length_m(),
                    x + self.hitch_m[0] - x0
                ),
            ))
        };
        fits("start_m", self.start_m[0], self.pipeline.segments)?;
        if let Some(c) = &self.capacity {
            inside("capacity.start_m", c.start_m)?;
            fits("capacity.start_m", c.start_m[0], c.max_segments)?;
            if !self.waypoints_m.iter().any(|p| p[0] > c.start_m[0]) {
                return Err(input(
                    path,
                    format!(
                        "beach_tow.capacity.start_m = [{}, {}]: no waypoint lies inland of it",
                        c.start_m[0], c.start_m[1]
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The propulsor: at the rear of the hull box, thrusting along the hull's x.
    fn propulsor(&self) -> Propulsor {
        Propulsor {
            bollard_pull_n: self.propulsor.bollard_pull_n,
            max_speed_m_s: self.propulsor.max_speed_m_s,
            point_m: [-0.5 * self.hull_size_m[0], 0.0, 0.0],
            axis: [1.0, 0.0, 0.0],
            afloat_share: self.propulsor.afloat_share,
        }
    }
}
/// Mean of the four tracks' slips.
pub fn mean_slip(sample: &Sample) -> f64 {
    sample.slips().iter().sum::<f64>() / TRACKS as f64
}

/// Hull speed over the ground (horizontal), m/s.
pub fn ground_speed(sample: &Sample) -> f64 {
    sample.velocity_m_s[0].hypot(sample.velocity_m_s[1])
}

/// How the mission ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum End {
    /// Passed the last waypoint.
    Arrived,
    /// Slip above the stall limit for the stall time.
    Stalled,
    /// Reached the time limit.
    Timeout,
}

impl End {
    /// The results spelling.
    pub fn name(self) -> &'static str {
        match self {
            End::Arrived => "arrived",
            End::Stalled => "stalled",
            End::Timeout => "timeout",
        }
    }
}

/// Wraps an angle to (−π, π], rad.
fn wrap(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    a - t * ((a + std::f64::consts::PI) / t).floor()
}

/// Line-of-sight path following over a list of legs.
#[derive(Debug, Clone)]
pub struct PathFollower {
    points: Vec<[f64; 2]>,
    leg: usize,
    lookahead_m: f64,
}

impl PathFollower {
    /// The path from `start` through `waypoints`, m, with look-ahead `lookahead_m`, m.
    pub fn new(start: [f64; 2], waypoints: &[[f64; 2]], lookahead_m: f64) -> Self {
        let mut points = vec![start];
        points.extend_from_slice(waypoints);
        Self {
            points,
            leg: 0,
            lookahead_m,
        }
    }

    /// Desired heading at hull position `p`, rad, and whether the last waypoint is passed.
    /// Also returns the cross-track error, m (left of the leg +).
    pub fn update(&mut self, p: [f64; 2]) -> (f64, f64, bool) {
        loop {
            let (a, b) = (self.points[self.leg], self.points[self.leg + 1]);
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let length = dx.hypot(dy);
            let (tx, ty) = (dx / length, dy / length);
            let along = (p[0] - a[0]) * tx + (p[1] - a[1]) * ty;
            let cross = -(p[0] - a[0]) * ty + (p[1] - a[1]) * tx;
            if along >= length {
                if self.leg + 2 < self.points.len() {
                    self.leg += 1;
                    continue;
                }
                return (ty.atan2(tx), cross, true);
            }
            let heading = ty.atan2(tx) - (cross / self.lookahead_m).atan();
            return (heading, cross, false);
        }
    }
}

/// What a beach-tow run needs besides the mission section.
pub struct RunOptions<'a> {
    /// The mission file (names it in errors).
    pub mission_path: &'a Path,
    /// The soil of every zone in place of the beach's (the mission's `soil` or `--soil`).
    pub soil: Option<&'a str>,
    /// Start (x, y), m, in place of the section's; the path is then the section's waypoints
    /// inland of it.
    pub start_m: Option<[f64; 2]>,
    /// Pipeline segments in place of the section's.
    pub segments: Option<usize>,
}

/// Runs the beach tow of `b` with the vehicle, track geometry and numerics of `setup` (the
/// soils are the beach's), feeding every step and mission event to `sink` as well.
pub fn run(
    setup: &Setup,
    b: &BeachTowSection,
    mut header: Header,
    progress: &ProgressBar,
    options: &RunOptions<'_>,
    sink: &mut dyn Observer,
) -> Result<Outcome, CliError> {
    let beach = b.load_beach(options.mission_path, options.soil)?;
    header.soil = beach.spec().name.clone();
    let start = options.start_m.unwrap_or(b.start_m);
    let pipeline = PipelineSection {
        segments: options.segments.unwrap_or(b.pipeline.segments),
        ..b.pipeline
    };
    let vehicle = &setup.vehicle;
    let bed = Heightfield::from_beach(&beach, b.cell_m);
    let water = Water::sea(beach.water_level());
    let hull = BoxHull::new(b.hull_size_m);
    let mut sim = Sim::new(vehicle, setup.geometry, bed, 0.0, start, setup.config)
        .with_water(water, hull)
        .with_propulsor(b.propulsor());
    // Afloat where the water is deeper than the floating draft m/(ρ·L·B) (Archimedes, the
    // track modules carrying no buoyancy): lift the vehicle to that draft.
    let draft = vehicle.mass_kg() / (water.density_kg_m3 * b.hull_size_m[0] * b.hull_size_m[1]);
    let bottom =
        beach.height(start[0], start[1]) + vehicle.ground_depth_m() - 0.5 * b.hull_size_m[2];
    let lift = water.level_m - draft - bottom;
    if lift > 0.0 {
        sim.lift(lift);
    }
    let mut sim = sim
        .with_pipeline(pipeline.spec(), PipelineNumerics::default(), b.hitch_m)
        .map_err(|e| input(options.mission_path, format!("beach_tow.pipeline: {e}")))?;
    sim.command_propulsor(1.0);
    let weight = vehicle.mass_kg() * terrain::GRAVITY;
    let dt = setup.config.dt_s;
    let steps = (b.time_limit_s / dt).ceil() as u64;
    progress.set_length(steps);
    let mut rec = Recorder::new(TRACE_EVERY);
    let mut error = sim.settle(0.5, 0.25).err();
    let mut tee = Tee(&mut rec, sink);
    let x0 = sim.sample().position_m;
    // From another start (the capacity sweep) the path is the waypoints inland of it.
    let waypoints: Vec<[f64; 2]> = match options.start_m {
        Some(p) => b
            .waypoints_m
            .iter()
            .copied()
            .filter(|w| w[0] > p[0])
            .collect(),
        None => b.waypoints_m.clone(),
    };
    let mut path = PathFollower::new(start, &waypoints, b.lookahead_m);
    let (mut tension_sum, mut peak, mut energy) = (0.0, 0.0_f64, 0.0);
    let (mut steady_sum, mut steady_n) = (0.0, 0usize);
    let (mut slip_sum, mut sinkage_sum, mut aground) = ([0.0; TRACKS], [0.0; TRACKS], 0usize);
    let (mut stalling_s, mut end, mut steps_run) = (0.0, End::Timeout, 0usize);
    let (mut distance, mut last_xy) = (0.0, [x0[0], x0[1]]);
    let (mut max_cross, mut stalled_at) = (0.0_f64, None);
    let zone_name = |x: f64| beach.zone_at(x).1.to_string();
    let mut zone = zone_name(x0[0]);
    let mut afloat = sim.sample().buoyancy_n >= b.propulsor.afloat_share * weight;
    tee.event(
        0.0,
        &format!(
            "start at x = {:.2} m, y = {:.2} m ({zone}, {}), pipeline {} m",
            x0[0],
            x0[1],
            if afloat { "afloat" } else { "aground" },
            pipeline.spec().length_m()
        ),
    );
    while error.is_none() && sim.time() < b.time_limit_s {
        let s = sim.sample();
        let (heading, cross, passed) = path.update([s.position_m[0], s.position_m[1]]);
        if passed {
            end = End::Arrived;
            break;
        }
        max_cross = max_cross.max(cross.abs());
        // Skid steering: to turn left (+) the right tracks run faster than the left.
        let u = b.belt_speed_m_s;
        let turn = (b.heading_gain_m_s_rad * wrap(heading - s.yaw_rad)).clamp(-u, u);
        sim.command(Track::ALL.map(|t| match t.side() {
            Side::Left => TrackCommand::Speed(u - 0.5 * turn),
            Side::Right => TrackCommand::Speed(u + 0.5 * turn),
        }));
        if let Err(e) = sim.step(&mut tee) {
            error = Some(e);
            break;
        }
        steps_run += 1;
        if steps_run % 100 == 0 {
            progress.inc(100);
        }
        let s = sim.sample();
        let t = sim.time();
        distance += (s.position_m[0] - last_xy[0]).hypot(s.position_m[1] - last_xy[1]);
        last_xy = [s.position_m[0], s.position_m[1]];
        tension_sum += s.hitch_tension_n;
        peak = peak.max(s.hitch_tension_n);
        if let Some([a, c]) = b.steady_x_m
            && s.position_m[0] >= a
            && s.position_m[0] <= c
        {
            steady_sum += s.hitch_tension_n;
            steady_n += 1;
        }
        energy += s.tracks.iter().map(|t| t.power_w).sum::<f64>() * dt;
        let now_zone = zone_name(s.position_m[0]);
        if now_zone != zone {
            tee.event(
                t,
                &format!("enters {now_zone} at x = {:.2} m", s.position_m[0]),
            );
            zone = now_zone;
        }
        let now_afloat = s.buoyancy_n >= b.propulsor.afloat_share * weight;
        if now_afloat != afloat {
            tee.event(
                t,
                &format!(
                    "{} at x = {:.2} m",
                    if now_afloat { "afloat" } else { "grounded" },
                    s.position_m[0]
                ),
            );
            afloat = now_afloat;
        }
        if afloat {
            energy += b.propulsor.input_power_w * dt;
            stalling_s = 0.0;
            continue;
        }
        aground += 1;
        for (k, (i, t)) in s.slips().iter().zip(&s.tracks).enumerate() {
            slip_sum[k] += i;
            sinkage_sum[k] += t.sinkage_m;
        }
        stalling_s = if mean_slip(s) > b.stall_slip {
            stalling_s + dt
        } else {
            0.0
        };
        if stalling_s >= b.stall_s {
            end = End::Stalled;
            stalled_at = Some(s.position_m[0]);
            break;
        }
    }
    progress.finish_and_clear();
    let s = sim.sample().clone();
    let t = sim.time();
    let per_step = |v: f64, n: usize| if n == 0 { 0.0 } else { v / n as f64 };
    header.error = error.as_ref().map(ToString::to_string);
    let outcome = match &error {
        Some(SimError::Stopped { .. }) => "interrupted",
        Some(_) => "diverged",
        None => end.name(),
    };
    let why = match (&error, end) {
        (Some(e @ SimError::Stopped { .. }), _) => e.to_string(),
        (Some(e), _) => format!("diverged: {e}"),
        (None, End::Arrived) => format!("arrived at x = {:.2} m", s.position_m[0]),
        (None, End::Stalled) => format!(
            "stalled at x = {:.2} m ({}): mean slip above {} for {} s",
            s.position_m[0], zone, b.stall_slip, b.stall_s
        ),
        (None, End::Timeout) => format!(
            "timeout at x = {:.2} m after {} s",
            s.position_m[0], b.time_limit_s
        ),
    };
    tee.event(t, &why);
    let spec = pipeline.spec();
    let results = BeachTowResults {
        header,
        outcome: outcome.into(),
        time_s: t,
        distance_m: distance,
        final_x_m: s.position_m[0],
        final_y_m: s.position_m[1],
        max_cross_track_m: max_cross,
        pipeline_length_m: spec.length_m(),
        pipeline_friction_n: spec.friction * spec.mass_kg() * terrain::GRAVITY,
        hitch_tension_n: TensionStats {
            mean: per_step(tension_sum, steps_run),
            peak,
            steady: (steady_n > 0).then(|| steady_sum / steady_n as f64),
        },
        energy_j: energy,
        slip: slip_sum.map(|v| per_step(v, aground)),
        sinkage_m: sinkage_sum.map(|v| per_step(v, aground)),
        stalled_at_x_m: stalled_at,
        stalled_zone: stalled_at.map(zone_name),
    };
    Ok(Outcome {
        results: Results::BeachTow(results),
        traces: vec![RunTrace {
            label: 0.0,
            samples: rec.samples,
        }],
        error,
    })
}
