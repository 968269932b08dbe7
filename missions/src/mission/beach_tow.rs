//! The beach tow: the vehicle starts in the water off a beach, drives straight inland holding
//! its heading by skid steering, thrusting with its propulsor while afloat, and tows a
//! pipeline hitched at its rear until it arrives, stalls or runs out of time.

use std::path::{Path, PathBuf};

use indicatif::ProgressBar;
use serde::{Deserialize, Serialize};
use sim::experiment::Setup;
use sim::pipeline::{PipelineNumerics, PipelineSpec};
use sim::water::{BoxHull, Propulsor, Water};
use sim::{Recorder, Sample, Sim, TrackCommand};
use terrain::beach::Beach;
use terrain::error::check_range;
use terrain::heightfield::Heightfield;
use vehicle_models::urdf::Side;

use super::results::{BeachTowResults, Header, Results, RunTrace, TensionStats};
use super::runner::{Outcome, TRACE_EVERY};
use crate::error::CliError;

/// Belt speeds below this, m/s, give no slip (it is undefined at rest).
const MIN_BELT_SPEED_M_S: f64 = 0.01;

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
}

/// `[beach_tow.pipeline]`: the towed pipeline (drag coefficients: `PipelineSpec::default`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PipelineSection {
    /// Number of segments.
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

/// `[beach_tow]`: the course, the controller, the end conditions, the hull and the tow.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BeachTowSection {
    /// Beach TOML file; default: the built-in beach (`assets/terrain/beach.toml`).
    #[serde(default)]
    pub beach: Option<PathBuf>,
    /// Keep the beach's cross-shore undulation (default: off, a straight course over the
    /// cross-shore profile; with it the full vehicle currently diverges at the start).
    #[serde(default)]
    pub undulation: bool,
    /// Bed cell size, m.
    pub cell_m: f64,
    /// Start x of the hull (cross-shore, inland positive), m.
    pub start_x_m: f64,
    /// The mission arrives when the hull passes this x, m.
    pub target_x_m: f64,
    /// Belt speed commanded on a straight course, m/s.
    pub belt_speed_m_s: f64,
    /// Heading hold: belt-speed difference, left minus right, per radian of heading error to
    /// the right of the course, (m/s)/rad.
    pub heading_gain_m_s_rad: f64,
    /// Mean slip (aground) above which the vehicle counts as stalling.
    pub stall_slip: f64,
    /// Stalling this long ends the mission, s.
    pub stall_s: f64,
    /// Time limit, s.
    pub time_limit_s: f64,
    /// Buoyant hull box (length, width, height), m, centred on the hull origin: the URDF's
    /// visual box is the superstructure only and cannot float the vehicle.
    pub hull_size_m: [f64; 3],
    /// Hitch point in the hull frame, m.
    pub hitch_m: [f64; 3],
    /// The propulsor, at the rear of the hull box thrusting forward.
    pub propulsor: PropulsorSection,
    /// The pipeline.
    pub pipeline: PipelineSection,
}

impl BeachTowSection {
    /// Checks every field, naming it and its range.
    pub fn validate(&self, path: &Path) -> Result<(), CliError> {
        let w = |e: terrain::ParamError| CliError::Input {
            path: path.to_path_buf(),
            message: e.to_string(),
        };
        let o = "beach_tow";
        check_range(o, "cell_m", self.cell_m, 0.02, 1.0, "m").map_err(w)?;
        check_range(o, "start_x_m", self.start_x_m, -1e4, 1e4, "m").map_err(w)?;
        check_range(o, "target_x_m", self.target_x_m, self.start_x_m, 1e4, "m").map_err(w)?;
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
        self.pipeline
            .spec()
            .validate()
            .map_err(|e| CliError::Input {
                path: path.to_path_buf(),
                message: format!("beach_tow.pipeline: {e}"),
            })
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

/// Slip of each track, 1 − v/u (hull forward speed over belt speed; 0 for a belt at rest).
pub fn slips(sample: &Sample) -> [f64; 4] {
    let v = sample.velocity_m_s[0];
    sample.tracks.map(|t| {
        if t.belt_speed_m_s.abs() < MIN_BELT_SPEED_M_S {
            0.0
        } else {
            1.0 - v / t.belt_speed_m_s
        }
    })
}

/// Mean of the four tracks' slips.
pub fn mean_slip(sample: &Sample) -> f64 {
    slips(sample).iter().sum::<f64>() / 4.0
}

/// How the mission ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum End {
    Arrived,
    Stalled,
    Timeout,
}

impl End {
    fn name(self) -> &'static str {
        match self {
            End::Arrived => "arrived",
            End::Stalled => "stalled",
            End::Timeout => "timeout",
        }
    }
}

/// Runs the beach tow of `b` with the vehicle, track geometry and numerics of `setup` (the
/// soils are the beach's).
pub fn run(
    setup: &Setup,
    b: &BeachTowSection,
    mut header: Header,
    progress: &ProgressBar,
) -> Result<Outcome, CliError> {
    let mut beach = match &b.beach {
        Some(path) => Beach::from_toml_file(path)?,
        None => Beach::builtin()?,
    };
    if !b.undulation && beach.spec().undulation.is_some() {
        let origin = b.beach.clone().unwrap_or_else(|| "built-in beach".into());
        let spec = terrain::beach::BeachSpec {
            undulation: None,
            ..beach.spec().clone()
        };
        beach = Beach::new(spec, &origin)?;
    }
    header.soil = beach.spec().name.clone();
    let vehicle = &setup.vehicle;
    let bed = Heightfield::from_beach(&beach, b.cell_m);
    let mut sim = Sim::new(
        vehicle,
        setup.geometry,
        bed,
        0.0,
        [b.start_x_m, 0.0],
        setup.config,
    )
    .with_water(Water::sea(beach.water_level()), BoxHull::new(b.hull_size_m))
    .with_propulsor(b.propulsor())
    .with_pipeline(b.pipeline.spec(), PipelineNumerics::default(), b.hitch_m)
    .map_err(|e| CliError::Usage(format!("beach_tow.pipeline: {e}")))?;
    sim.command_propulsor(1.0);
    let weight = vehicle.mass_kg() * terrain::GRAVITY;
    let dt = setup.config.dt_s;
    let steps = (b.time_limit_s / dt).ceil() as u64;
    progress.set_length(steps);
    let mut rec = Recorder::new(TRACE_EVERY);
    let mut error = sim.settle(0.5, 0.25).err();
    let x0 = sim.sample().position_m[0];
    let (mut tension_sum, mut peak, mut energy) = (0.0, 0.0_f64, 0.0);
    let (mut slip_sum, mut sinkage_sum, mut aground) = ([0.0; 4], [0.0; 4], 0usize);
    let (mut stalling_s, mut end, mut steps_run) = (0.0, End::Timeout, 0usize);
    let mut stalled_at = None;
    while error.is_none() && sim.time() < b.time_limit_s {
        // Heading hold: yaw to the left (+) speeds the left tracks and slows the right.
        let turn = 0.5 * b.heading_gain_m_s_rad * sim.sample().yaw_rad;
        let commands: Vec<TrackCommand> = vehicle
            .tracks
            .iter()
            .map(|t| match t.side {
                Side::Left => TrackCommand::Speed(b.belt_speed_m_s + turn),
                Side::Right => TrackCommand::Speed(b.belt_speed_m_s - turn),
            })
            .collect();
        sim.command(commands.try_into().expect("four tracks"));
        if let Err(e) = sim.step(&mut rec) {
            error = Some(e);
            break;
        }
        steps_run += 1;
        if steps_run % 100 == 0 {
            progress.inc(100);
        }
        let s = sim.sample();
        tension_sum += s.hitch_tension_n;
        peak = peak.max(s.hitch_tension_n);
        energy += s.tracks.iter().map(|t| t.power_w).sum::<f64>() * dt;
        if s.position_m[0] >= b.target_x_m {
            end = End::Arrived;
            break;
        }
        if s.buoyancy_n >= b.propulsor.afloat_share * weight {
            stalling_s = 0.0;
            continue;
        }
        aground += 1;
        for (k, (i, t)) in slips(s).iter().zip(&s.tracks).enumerate() {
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
    let s = sim.sample();
    let per_step = |v: f64, n: usize| if n == 0 { 0.0 } else { v / n as f64 };
    header.error = error.as_ref().map(ToString::to_string);
    let results = BeachTowResults {
        header,
        outcome: if error.is_some() {
            "diverged"
        } else {
            end.name()
        }
        .into(),
        time_s: sim.time(),
        distance_m: s.position_m[0] - x0,
        final_x_m: s.position_m[0],
        hitch_tension_n: TensionStats {
            mean: per_step(tension_sum, steps_run),
            peak,
        },
        energy_j: energy,
        slip: slip_sum.map(|v| per_step(v, aground)),
        sinkage_m: sinkage_sum.map(|v| per_step(v, aground)),
        stalled_at_x_m: stalled_at,
        stalled_zone: stalled_at.map(|x| beach.zone_at(x).1.to_string()),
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
