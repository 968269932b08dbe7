//! Mission results: the JSON document (stable keys), the CSV time series and the plots.

use std::fmt::Write as _;
use std::path::Path;

use serde::Serialize;
use sim::Sample;
use vehicle_models::{TRACKS, Track};

use super::spec::SimSection;
use crate::error::Error;
use crate::output::{create_dir, write_file};
use crate::plot::{self, Chart, Series};

/// What every result document starts with.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Header {
    /// Mission name.
    pub mission: String,
    /// `drawbar-pull` or `grade-climb`.
    pub kind: String,
    /// Vehicle (URDF robot name).
    pub vehicle: String,
    /// Soil name.
    pub soil: String,
    /// Numerical settings used.
    pub sim: SimSection,
    /// Why the run stopped early, if it did (the results are then partial).
    pub error: Option<String>,
}

/// Results of the drawbar-pull rig.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DrawbarResults {
    /// Common header.
    #[serde(flatten)]
    pub header: Header,
    /// Slip at which `drawbar_pull_n` is given.
    pub operating_slip: f64,
    /// Steady drawbar pull per track at the operating slip, N (null if not reached).
    pub drawbar_pull_n: Option<f64>,
    /// Simulated [[slip, drawbar pull per track / N], ...].
    pub dp_slip_curve: Vec<[f64; 2]>,
    /// The analytic model (paper eq 28) at the same slips, [[slip, N], ...].
    pub model_dp_slip_curve: Vec<[f64; 2]>,
    /// Slip measured from belt and hull speeds at each point.
    pub measured_slip: Vec<f64>,
    /// Mean belt sinkage at each point, m.
    pub sinkage_m: Vec<f64>,
    /// Bekker sinkage of the analytic model (eq 1), m.
    pub model_sinkage_m: f64,
    /// Mean ground pressure from the simulated normal load at the operating slip, Pa.
    pub ground_pressure_pa: Option<f64>,
    /// Steadiness of each point of `dp_slip_curve`: the largest over the four tracks of the
    /// normal load's standard deviation over its mean in the measurement window.
    pub normal_load_cv: Vec<f64>,
    /// What is not a steady result (a point above the steadiness limit), in words.
    pub warnings: Vec<String>,
    /// With `[drawbar_pull.dem_patch]`: the DEM-patched track against the analytic track on
    /// the same side, at each slip (absent without a patch).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub dem_patch: Vec<sim::rigs::PatchedDrawbarPoint>,
}

/// Results of the grade climb.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GradeResults {
    /// Common header.
    #[serde(flatten)]
    pub header: Header,
    /// Largest steady slip that counts as climbing.
    pub operating_slip: f64,
    /// Steepest slope climbed at steady speed with slip ≤ the operating slip, degrees.
    pub max_gradability_deg: Option<f64>,
    /// The analytic one, DP(θ, i_op) = 0 (eq 28), degrees.
    pub model_max_gradability_deg: f64,
    /// Every climb, in the order run: [[slope / deg, steady slip], ...].
    pub climbs: Vec<[f64; 2]>,
    /// Steadiness of each climb's window, as `normal_load_cv` of the drawbar-pull results.
    pub normal_load_cv: Vec<f64>,
    /// What is not a steady result (a climb above the steadiness limit), in words.
    pub warnings: Vec<String>,
    /// True when even the steepest ramp of the file was climbed (the figure is a lower bound).
    pub limited_by_ramps: bool,
}

/// Hitch tension statistics over a run, N.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TensionStats {
    /// Mean over every step, N.
    pub mean: f64,
    /// Largest, N.
    pub peak: f64,
    /// Mean over the mission's steady window (`steady_x_m`: the whole pipeline on level dry
    /// sand), N; null without a window or if the run did not reach it.
    pub steady: Option<f64>,
}

/// Results of the beach tow.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BeachTowResults {
    /// Common header (its soil is the beach's name).
    #[serde(flatten)]
    pub header: Header,
    /// `arrived`, `stalled` or `timeout` (`diverged` when the header's error is set).
    pub outcome: String,
    /// Simulated time to the end, s.
    pub time_s: f64,
    /// Distance travelled by the hull over the ground (horizontal path length), m.
    pub distance_m: f64,
    /// Hull x at the end, m.
    pub final_x_m: f64,
    /// Hull y at the end, m.
    pub final_y_m: f64,
    /// Largest distance of the hull from the path's current leg, m.
    pub max_cross_track_m: f64,
    /// Pipeline length, m.
    pub pipeline_length_m: f64,
    /// The pipeline's Coulomb friction on level ground, μ·m·g, N (what the steady tension
    /// should equal).
    pub pipeline_friction_n: f64,
    /// Hitch tension, N.
    pub hitch_tension_n: TensionStats,
    /// Electrical energy of the four track motors and the propulsor, J.
    pub energy_j: f64,
    /// Mean slip of each track while aground (vehicle order).
    pub slip: [f64; TRACKS],
    /// Mean sinkage of each track while aground (vehicle order), m.
    pub sinkage_m: [f64; TRACKS],
    /// Where it stalled, m (null unless stalled).
    pub stalled_at_x_m: Option<f64>,
    /// The beach zone it stalled in (null unless stalled).
    pub stalled_zone: Option<String>,
    /// With `[beach_tow.dem_patch]`: each pass of a patched track over its patch, against
    /// the analytic track just before it, with its wall clock.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub dem_patch: Vec<sim::soil::patch_stretch::PatchVisit>,
    /// What the run warns of: the beach's soils too stiff for the step or for the f32 pose
    /// (their tracks sink more than Bekker's).
    pub warnings: Vec<String>,
}

/// Any mission's results.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Results {
    /// Drawbar-pull rig.
    DrawbarPull(DrawbarResults),
    /// Grade climb.
    GradeClimb(GradeResults),
    /// Beach tow.
    BeachTow(BeachTowResults),
}

/// A labelled run's recorded samples (label: the slip or slope of the run).
#[derive(Debug, Clone)]
pub struct RunTrace {
    /// Slip or slope of the run.
    pub label: f64,
    /// Samples, every few steps.
    pub samples: Vec<Sample>,
}

const TRACK_COLUMNS: [&str; 6] = [
    "normal_n",
    "tractive_n",
    "sinkage_m",
    "belt_speed_m_s",
    "torque_nm",
    "power_w",
];

/// The CSV time series of every run: one row per kept sample.
pub fn csv(label: &str, traces: &[RunTrace]) -> String {
    let mut out = format!(
        "{label},time_s,x_m,y_m,z_m,vx_m_s,yaw_rad,terrain_force_x_n,\
         buoyancy_n,thrust_n,hitch_tension_n"
    );
    for t in Track::ALL {
        for c in TRACK_COLUMNS {
            let _ = write!(out, ",{t}_{c}");
        }
    }
    out.push('\n');
    for trace in traces {
        for s in &trace.samples {
            let p = s.position_m;
            let _ = write!(
                out,
                "{},{},{},{},{},{},{},{},{},{},{}",
                trace.label,
                s.time_s,
                p[0],
                p[1],
                p[2],
                s.velocity_m_s[0],
                s.yaw_rad,
                s.terrain_force_x_n,
                s.buoyancy_n,
                s.thrust_n,
                s.hitch_tension_n
            );
            for t in &s.tracks {
                let _ = write!(
                    out,
                    ",{},{},{},{},{},{}",
                    t.normal_n, t.tractive_n, t.sinkage_m, t.belt_speed_m_s, t.torque_nm, t.power_w
                );
            }
            out.push('\n');
        }
    }
    out
}

fn pairs(v: &[[f64; 2]]) -> Vec<(f64, f64)> {
    v.iter().map(|p| (p[0], p[1])).collect()
}

/// Writes results.json, timeseries.csv and the plots into `dir`.
pub fn write(dir: &Path, results: &Results, traces: &[RunTrace]) -> Result<(), Error> {
    create_dir(dir)?;
    let json =
        serde_json::to_string_pretty(results).map_err(|e| Error::serialize("results.json", e))?;
    // Atomic: it replaces the run's last checkpoint (`crate::checkpoint`).
    crate::output::write_atomic(&dir.join("results.json"), &(json + "\n"))?;
    let (label, charts) = match results {
        Results::DrawbarPull(r) => (
            "slip",
            vec![
                (
                    "dp-slip.png",
                    Chart {
                        title: format!(
                            "Drawbar pull per track, {} on {}",
                            r.header.vehicle, r.header.soil
                        ),
                        x_label: "slip i".into(),
                        y_label: "drawbar pull / N".into(),
                        series: vec![
                            Series {
                                name: "simulation".into(),
                                points: pairs(&r.dp_slip_curve),
                            },
                            Series {
                                name: "model (eq 28)".into(),
                                points: pairs(&r.model_dp_slip_curve),
                            },
                        ],
                    },
                ),
                ("drawbar-force.png", force_chart(traces, "slip")),
            ],
        ),
        Results::GradeClimb(r) => {
            let mut climbs = r.climbs.clone();
            climbs.sort_by(|a, b| a[0].total_cmp(&b[0]));
            (
                "slope_deg",
                vec![
                    (
                        "slip-slope.png",
                        Chart {
                            title: format!(
                                "Steady climbing slip, {} on {}",
                                r.header.vehicle, r.header.soil
                            ),
                            x_label: "slope / deg".into(),
                            y_label: "slip".into(),
                            series: vec![
                                Series {
                                    name: "simulation".into(),
                                    points: pairs(&climbs),
                                },
                                Series {
                                    name: "operating slip".into(),
                                    points: vec![
                                        (climbs.first().map_or(0.0, |c| c[0]), r.operating_slip),
                                        (climbs.last().map_or(1.0, |c| c[0]), r.operating_slip),
                                    ],
                                },
                            ],
                        },
                    ),
                    ("speed.png", speed_chart(traces)),
                ],
            )
        }
        Results::BeachTow(r) => ("run", beach_tow_charts(r, traces)),
    };
    write_file(&dir.join("timeseries.csv"), &csv(label, traces))?;
    for (name, chart) in charts {
        plot::write(&dir.join(name), &chart)?;
    }
    Ok(())
}

fn force_chart(traces: &[RunTrace], label: &str) -> Chart {
    Chart {
        title: "Rig force per track against time".into(),
        x_label: "time / s".into(),
        y_label: "drawbar pull / N".into(),
        series: traces
            .iter()
            .map(|t| Series {
                name: format!("{label} {:.2}", t.label),
                points: t
                    .samples
                    .iter()
                    .map(|s| (s.time_s, s.terrain_force_x_n / TRACKS as f64))
                    .collect(),
            })
            .collect(),
    }
}

fn speed_chart(traces: &[RunTrace]) -> Chart {
    Chart {
        title: "Speed up the ramp against time".into(),
        x_label: "time / s".into(),
        y_label: "speed / (m/s)".into(),
        series: traces
            .iter()
            .map(|t| Series {
                name: format!("{:.2} deg", t.label),
                points: t
                    .samples
                    .iter()
                    .map(|s| (s.time_s, s.velocity_m_s[0]))
                    .collect(),
            })
            .collect(),
    }
}

/// Hitch tension, speed and mean slip along x.
fn beach_tow_charts(r: &BeachTowResults, traces: &[RunTrace]) -> Vec<(&'static str, Chart)> {
    let along = |name: &str, y_label: &str, value: &dyn Fn(&Sample) -> f64| Chart {
        title: format!("{name}, {} on {}", r.header.vehicle, r.header.soil),
        x_label: "x / m".into(),
        y_label: y_label.into(),
        series: traces
            .iter()
            .map(|t| Series {
                name: name.into(),
                points: t
                    .samples
                    .iter()
                    .map(|s| (s.position_m[0], value(s)))
                    .collect(),
            })
            .collect(),
    };
    vec![
        (
            "tension-x.png",
            along("Hitch tension", "tension / N", &|s| s.hitch_tension_n),
        ),
        (
            "speed-x.png",
            along("Speed", "speed / (m/s)", &|s| s.velocity_m_s[0]),
        ),
        (
            "slip-x.png",
            along(
                "Mean slip aground",
                "slip",
                &super::beach_tow::mean_slip_aground,
            ),
        ),
    ]
}
