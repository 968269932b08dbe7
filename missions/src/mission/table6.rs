//! Table 6 from the simulated missions: the drawbar-pull rig at the operating slip for pre,
//! mid and post, and the grade climb for pre and post, with the shipped mission settings.

use std::path::{Path, PathBuf};

use rayon::prelude::*;

use super::results::Results;
use super::runner;
use super::spec::{Mission, MissionFile};
use crate::calibration::Calibration;
use crate::error::Error;
use crate::record::Recordings;
use crate::table6::{PreMidPost, PrePost, Table6};
use vehicle_models::{TrackDesign, Vehicle};

const DRAWBAR: &str = include_str!("../../../assets/missions/drawbar-pull.toml");
const GRADE: &str = include_str!("../../../assets/missions/grade-climb.toml");

/// The shipped drawbar-pull and grade-climb missions.
pub fn shipped() -> Result<(MissionFile, MissionFile), Error> {
    Ok((
        MissionFile::parse(
            DRAWBAR,
            Path::new("<built-in assets/missions/drawbar-pull.toml>"),
        )?,
        MissionFile::parse(
            GRADE,
            Path::new("<built-in assets/missions/grade-climb.toml>"),
        )?,
    ))
}

enum Metric {
    Drawbar(f64, f64),
    Grade(f64),
}

/// A run's figure, what its results warn of (labelled with the run) and its recordings.
struct Run {
    metric: Metric,
    warnings: Vec<String>,
    recordings: Vec<PathBuf>,
}

/// One mission run, recorded as `record` asks under the run name `run` (`FILE.<run>.rrd`).
fn one(
    mission: &MissionFile,
    vehicle: Vehicle,
    cal: &Calibration,
    record: &Recordings,
    run: &str,
) -> Result<Run, Error> {
    let name = vehicle.name.clone();
    let mut sink = record.open(Some(run), &vehicle, &format!("{} {run}", mission.name))?;
    let outcome = runner::run_observed(mission, vehicle, cal, &crate::progress::Silent, &mut sink);
    let recordings = crate::record::finish(sink)?;
    let outcome = outcome?;
    if let Some(source) = outcome.error {
        return Err(Error::Run {
            run: format!("{} on {name}", mission.name),
            source,
        });
    }
    let mut warnings = match &outcome.results {
        Results::DrawbarPull(r) => r.warnings.clone(),
        Results::GradeClimb(r) => r.warnings.clone(),
        Results::BeachTow(_) => Vec::new(),
    };
    if let Results::GradeClimb(r) = &outcome.results
        && r.limited_by_ramps
    {
        warnings.push("the steepest ramp was climbed: the gradability is a lower bound".into());
    }
    let missing = || {
        Error::NoFigure(format!(
            "{} on {name} gave no figure{}",
            mission.name,
            if warnings.is_empty() {
                String::new()
            } else {
                format!(": {}", warnings.join("; "))
            }
        ))
    };
    let metric = match outcome.results {
        Results::DrawbarPull(r) => Metric::Drawbar(
            r.drawbar_pull_n.ok_or_else(missing)?,
            r.ground_pressure_pa.ok_or_else(missing)?,
        ),
        Results::GradeClimb(r) => Metric::Grade(r.max_gradability_deg.ok_or_else(missing)?),
        Results::BeachTow(_) => return Err(missing()),
    };
    Ok(Run {
        metric,
        warnings: warnings
            .into_iter()
            .map(|w| format!("{run} on {name}: {w}"))
            .collect(),
        recordings,
    })
}

/// The shipped missions set to the calibration's operating slip, the rig at that slip only.
fn missions_at(cal: &Calibration) -> Result<(MissionFile, MissionFile), Error> {
    let (mut dp, mut grade) = shipped()?;
    if let Mission::DrawbarPull(d) = &mut dp.mission {
        d.operating_slip = cal.operating_slip;
        d.slips.clear();
    }
    if let Mission::GradeClimb(g) = &mut grade.mission {
        g.operating_slip = cal.operating_slip;
    }
    Ok((dp, grade))
}

/// Simulated drawbar pull (N, per track) and maximum gradability (degrees) of a track design,
/// fitted to the shipped post vehicle: its URDF masses and layout, the design's track and
/// grouser geometry in place of the sidecar's (the belt stations follow the geometry; the
/// module masses, 10 kN per track, stay).
/// `record` records the two runs as `FILE.<label>-drawbar-pull.rrd` and `…-grade-climb.rrd`.
pub fn verify_design(
    design: &TrackDesign,
    label: &str,
    cal: &Calibration,
    record: &Recordings,
) -> Result<Verified, Error> {
    let (dp, grade) = missions_at(cal)?;
    let mut vehicle = super::vehicle("post")?;
    let t = &mut vehicle.sidecar.track;
    t.width_mm = design.width_mm;
    t.length_mm = design.length_mm;
    t.grouser_height_mm = design.grouser_height_mm;
    t.grouser_spacing_mm = design.grouser_spacing_mm;
    t.v_angle_deg = design.v_angle_deg;
    vehicle.name = format!("post vehicle with the {} track", design.name);
    let jobs = [(&dp, vehicle.clone()), (&grade, vehicle)];
    let runs: Vec<Run> = jobs
        .into_par_iter()
        .map(|(mission, v)| {
            let run = format!("{label}-{}", mission.name);
            one(mission, v, cal, record, &run)
        })
        .collect::<Result<_, _>>()?;
    match (&runs[0].metric, &runs[1].metric) {
        (Metric::Drawbar(d, _), Metric::Grade(g)) => Ok(Verified {
            drawbar_pull_n: *d,
            max_gradability_deg: *g,
            recordings: runs.into_iter().flat_map(|r| r.recordings).collect(),
        }),
        _ => unreachable!("job 0 is the rig, job 1 the climb"),
    }
}

/// A design's simulated figures.
#[derive(Debug, Clone, PartialEq)]
pub struct Verified {
    /// Drawbar pull per track at the operating slip, N.
    pub drawbar_pull_n: f64,
    /// Maximum gradability, degrees.
    pub max_gradability_deg: f64,
    /// The recordings written.
    pub recordings: Vec<PathBuf>,
}

/// Table 6 from the simulation, with what its runs warn of and the recordings they wrote.
#[derive(Debug, Clone)]
pub struct Simulated {
    /// The figures.
    pub table: Table6,
    /// Warnings of the runs, each labelled with its run.
    pub warnings: Vec<String>,
    /// The recordings written.
    pub recordings: Vec<PathBuf>,
}

/// Table 6 from the simulation, at the calibration's soil, grouser base and operating slip,
/// with what the runs warn of (a drivetrain-limited rig, a ramp-limited climb, a soil too stiff
/// for the step); `record` records each run as `FILE.<vehicle>-<mission>.rrd`.
pub fn simulated(cal: &Calibration, record: &Recordings) -> Result<Simulated, Error> {
    let (dp, grade) = missions_at(cal)?;
    let jobs = [
        (&dp, "pre"),
        (&dp, "mid"),
        (&dp, "post"),
        (&grade, "pre"),
        (&grade, "post"),
    ];
    let runs: Vec<Run> = jobs
        .par_iter()
        .map(|(mission, v)| {
            let run = format!("{v}-{}", mission.name);
            one(mission, super::vehicle(v)?, cal, record, &run)
        })
        .collect::<Result<_, _>>()?;
    let warnings = runs.iter().flat_map(|r| r.warnings.clone()).collect();
    let recordings = runs.iter().flat_map(|r| r.recordings.clone()).collect();
    let m: Vec<Metric> = runs.into_iter().map(|r| r.metric).collect();
    let dp = |k: usize| match m[k] {
        Metric::Drawbar(d, p) => (d, p),
        Metric::Grade(_) => unreachable!("jobs 0–2 are drawbar runs"),
    };
    let gr = |k: usize| match m[k] {
        Metric::Grade(g) => g,
        Metric::Drawbar(..) => unreachable!("jobs 3–4 are grade runs"),
    };
    Ok(Simulated {
        table: Table6 {
            ground_pressure_pa: PrePost {
                pre: dp(0).1,
                post: dp(2).1,
            },
            drawbar_pull_n: PreMidPost {
                pre: dp(0).0,
                mid: dp(1).0,
                post: dp(2).0,
            },
            max_gradability_deg: PrePost {
                pre: gr(3),
                post: gr(4),
            },
        },
        warnings,
        recordings,
    })
}
