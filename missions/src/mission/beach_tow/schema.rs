//! `[beach_tow]` of a mission file: the course, the controller gains, the end conditions,
//! the hull, the propulsor and the tow, and their validation against each other and the beach.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use sim::pipeline::PipelineSpec;
use sim::pipeline::limits::SEGMENTS;
use sim::water::Propulsor;
use terrain::beach::Beach;
use terrain::error::check_range;

use super::dem_patch::BeachPatchSection;
use crate::error::Error;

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
    /// A DEM patch under one track (or all four) over a stretch (optional).
    #[serde(default)]
    pub dem_patch: Option<BeachPatchSection>,
}

fn input(path: &Path, message: String) -> Error {
    Error::Input {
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
    pub fn load_beach(&self, mission: &Path, soil: Option<&str>) -> Result<Beach, Error> {
        let path = self.beach_path();
        let beach = match &path {
            Some(p) => Beach::from_toml_file(p),
            None => Beach::builtin(),
        }
        .map_err(|e| Error::field(mission, "field `beach_tow.beach`", e))?;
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
        Beach::new(spec, &origin).map_err(|e| Error::field(mission, "field `soil`", e))
    }

    /// Checks every field, naming it and its range, and the course against the beach.
    pub fn validate(&self, path: &Path) -> Result<(), Error> {
        let w = |e| Error::value(path, e);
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
            .map_err(|e| Error::field(path, "beach_tow.pipeline", e))?;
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
        let inside = |field: &str, p: [f64; 2]| -> Result<(), Error> {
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
        if let Some(p) = &self.dem_patch {
            p.validate(path, &beach)?;
        }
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
        let fits = |field: &str, x: f64, segments: usize| -> Result<(), Error> {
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
    pub(super) fn propulsor(&self) -> Propulsor {
        Propulsor {
            bollard_pull_n: self.propulsor.bollard_pull_n,
            max_speed_m_s: self.propulsor.max_speed_m_s,
            point_m: [-0.5 * self.hull_size_m[0], 0.0, 0.0],
            axis: [1.0, 0.0, 0.0],
            afloat_share: self.propulsor.afloat_share,
        }
    }
}
