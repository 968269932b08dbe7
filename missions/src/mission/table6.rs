//! Table 6 from the simulated missions: the drawbar-pull rig at the operating slip for pre,
//! mid and post, and the grade climb for pre and post, with the shipped mission settings.

use std::path::Path;

use indicatif::ProgressBar;
use rayon::prelude::*;

use super::results::Results;
use super::runner;
use super::spec::MissionFile;
use crate::calibration::Calibration;
use crate::error::CliError;
use crate::table6::{PreMidPost, PrePost, Table6};

const DRAWBAR: &str = include_str!("../../../assets/missions/drawbar-pull.toml");
const GRADE: &str = include_str!("../../../assets/missions/grade-climb.toml");

/// The shipped drawbar-pull and grade-climb missions.
pub fn shipped() -> Result<(MissionFile, MissionFile), CliError> {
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

fn one(mission: &MissionFile, vehicle: &str, cal: &Calibration) -> Result<Metric, CliError> {
    let outcome = runner::run(
        mission,
        super::vehicle(vehicle)?,
        cal,
        &ProgressBar::hidden(),
    )?;
    if let Some(e) = outcome.error {
        return Err(CliError::Usage(format!(
            "{} on {vehicle}: {e}",
            mission.name
        )));
    }
    let missing = || CliError::Usage(format!("{} on {vehicle} gave no figure", mission.name));
    match outcome.results {
        Results::DrawbarPull(r) => Ok(Metric::Drawbar(
            r.drawbar_pull_n.ok_or_else(missing)?,
            r.ground_pressure_pa.ok_or_else(missing)?,
        )),
        Results::GradeClimb(r) => Ok(Metric::Grade(r.max_gradability_deg.ok_or_else(missing)?)),
    }
}

/// Table 6 from the simulation, at the calibration's soil, grouser base and operating slip.
pub fn simulated(cal: &Calibration) -> Result<Table6, CliError> {
    let (mut dp, mut grade) = shipped()?;
    if let Some(d) = dp.drawbar_pull.as_mut() {
        d.operating_slip = cal.operating_slip;
        d.slips.clear();
    }
    if let Some(g) = grade.grade_climb.as_mut() {
        g.operating_slip = cal.operating_slip;
    }
    let jobs = [
        (&dp, "pre"),
        (&dp, "mid"),
        (&dp, "post"),
        (&grade, "pre"),
        (&grade, "post"),
    ];
    let m: Vec<Metric> = jobs
        .par_iter()
        .map(|(mission, v)| one(mission, v, cal))
        .collect::<Result<_, _>>()?;
    let dp = |k: usize| match m[k] {
        Metric::Drawbar(d, p) => (d, p),
        Metric::Grade(_) => unreachable!("jobs 0–2 are drawbar runs"),
    };
    let gr = |k: usize| match m[k] {
        Metric::Grade(g) => g,
        Metric::Drawbar(..) => unreachable!("jobs 3–4 are grade runs"),
    };
    Ok(Table6 {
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
    })
}
