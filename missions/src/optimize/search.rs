//! The optimisation run: the primary search (WOA or the zooming grid), the other algorithm as
//! its cross-check, Table 5's design under the same model, and the full-vehicle verification.

use std::time::Instant;

use rayon::prelude::*;
use serde::Serialize;
use terrain::constraints::PowerLimit;
use vehicle_models::designs::POST;

use super::woa::{self, WoaSettings};
use super::{Design, Evaluation, TrackProblem, design, grid};
use crate::error::Error;

/// The search algorithm.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Algo {
    /// Whale Optimization Algorithm (the paper's).
    Woa,
    /// Zooming dense grid (deterministic, no seed).
    Grid,
}

/// Sim against model for one design.
#[derive(Debug, Serialize)]
pub struct Verification {
    /// Drawbar pull per track from the full-vehicle rig at the operating slip, N.
    pub sim_drawbar_pull_n: f64,
    /// The analytic drawbar pull, N.
    pub model_drawbar_pull_n: f64,
    /// Maximum gradability from the grade-climb mission, degrees.
    pub sim_max_gradability_deg: f64,
    /// The analytic gradability, degrees.
    pub model_max_gradability_deg: f64,
}

/// `--verify` results.
#[derive(Debug, Serialize)]
pub struct VerifyReport {
    /// The optimum.
    pub optimum: Verification,
    /// Table 5's design.
    pub table5: Verification,
}

pub fn verify(
    problem: &TrackProblem,
    name: &'static str,
    x: &Design,
    record: &crate::record::Recordings,
) -> Result<Verification, Error> {
    let design = vehicle_models::TrackDesign {
        name,
        width_mm: x[0],
        length_mm: x[1],
        grouser_height_mm: x[2],
        grouser_spacing_mm: x[3],
        v_angle_deg: x[4],
    };
    let cal = &problem.calibration;
    let sim = crate::mission::table6::verify_design(&design, design.name, cal, record)?;
    let g = problem.geometry(x)?;
    let grade =
        terrain::performance::max_gradability(&cal.soil, &g, problem.weight_n, cal.operating_slip)?;
    Ok(Verification {
        sim_drawbar_pull_n: sim.drawbar_pull_n,
        model_drawbar_pull_n: problem.evaluate(x).drawbar_pull_n,
        sim_max_gradability_deg: sim.max_gradability_deg,
        model_max_gradability_deg: grade.to_degrees(),
    })
}

/// Results of `uatv optimize` (stable keys).
#[derive(Debug, Serialize)]
pub struct OptimizeReport {
    /// The best design found.
    pub optimum: crate::optimize::DesignJson,
    /// Its drawbar pull, N.
    pub drawbar_pull_n: f64,
    /// Its constraints.
    pub constraints:
        std::collections::BTreeMap<&'static str, terrain::constraints::ConstraintValue>,
    /// The paper's Table 5 design under the same model.
    pub table5: Evaluation,
    /// The other algorithm's optimum.
    pub cross_check: CrossCheck,
    /// How the search ran.
    pub run: RunInfo,
    /// Full-vehicle verification (with `--verify`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub verify: Option<VerifyReport>,
}

/// The independent second search.
#[derive(Debug, Serialize)]
pub struct CrossCheck {
    /// Algorithm and its settings.
    pub method: String,
    /// Its optimum's drawbar pull, N.
    pub drawbar_pull_n: f64,
    /// Its optimum.
    pub design: crate::optimize::DesignJson,
    /// Primary minus cross-check drawbar pull, N.
    pub difference_n: f64,
    /// |difference| ≤ 0.5 % of the primary optimum's drawbar pull.
    pub agrees: bool,
}

/// Settings and cost of the primary search.
#[derive(Debug, Serialize)]
pub struct RunInfo {
    /// Primary algorithm and its settings.
    pub method: String,
    /// Primary algorithm.
    pub algo: Algo,
    /// WOA seed.
    pub seed: u64,
    /// WOA population.
    pub whales: usize,
    /// WOA iterations.
    pub iterations: usize,
    /// Objective evaluations of the primary search.
    pub evaluations: usize,
    /// Wall time of the primary search, s.
    pub wall_time_s: f64,
    /// Soil used.
    pub soil: String,
    /// Operating slip of the objective.
    pub slip: f64,
    /// Grouser base length d, m.
    pub grouser_base_m: f64,
    /// Eq 29 settings.
    pub power: PowerLimit,
}

/// Table 5's design (the paper's optimum) in the optimiser's variables.
pub const TABLE5: Design = [
    POST.width_mm,
    POST.length_mm,
    POST.grouser_height_mm,
    POST.grouser_spacing_mm,
    POST.v_angle_deg,
];

/// Relative agreement required between the two searches.
pub const AGREEMENT: f64 = 0.005;

/// Grid settings of the cross-check: 9 points per variable, 14 zoom levels.
const GRID: (usize, usize) = (9, 14);

struct Search {
    best: Design,
    histories: Vec<Vec<f64>>,
    evaluations: usize,
    method: String,
}

fn search(problem: &TrackProblem, algo: Algo, settings: &WoaSettings, runs: usize) -> Search {
    match algo {
        Algo::Woa => {
            let bounds = problem.space.bounds();
            let results: Vec<_> = (0..runs as u64)
                .into_par_iter()
                .map(|k| {
                    let seed = settings
                        .seed
                        .wrapping_add(k.wrapping_mul(0x9E37_79B9_7F4A_7C15));
                    let s = WoaSettings { seed, ..*settings };
                    woa::maximise(|x| problem.fitness(&design(x)), &bounds, &s)
                })
                .collect();
            // The first of equally good runs wins, so the result does not depend on threads.
            let best = results.iter().fold(&results[0], |b, r| {
                if r.best_fitness > b.best_fitness {
                    r
                } else {
                    b
                }
            });
            Search {
                best: design(&best.best),
                histories: results.iter().map(|r| r.history.clone()).collect(),
                evaluations: results.iter().map(|r| r.evaluations).sum(),
                method: format!(
                    "WOA, best of {runs} runs of {} whales × {} iterations, seed {}",
                    settings.whales, settings.iterations, settings.seed
                ),
            }
        }
        Algo::Grid => {
            let r = grid::search(problem, GRID.0, GRID.1);
            Search {
                best: r.best,
                histories: vec![vec![r.best_fitness]],
                evaluations: r.evaluations,
                method: format!("zooming grid, {}^5 points × {} levels", GRID.0, GRID.1),
            }
        }
    }
}

/// Runs the optimisation and its cross-check.
pub fn optimize(
    problem: &TrackProblem,
    algo: Algo,
    settings: &WoaSettings,
    runs: usize,
) -> Result<(OptimizeReport, Vec<Vec<f64>>), Error> {
    if settings.whales == 0 || settings.iterations == 0 || runs == 0 {
        return Err(Error::Usage(
            "--whales, --iterations and --runs must be at least 1".into(),
        ));
    }
    let start = Instant::now();
    let primary = search(problem, algo, settings, runs);
    let wall_time_s = start.elapsed().as_secs_f64();
    let other = match algo {
        Algo::Woa => Algo::Grid,
        Algo::Grid => Algo::Woa,
    };
    let check = search(problem, other, settings, runs);
    let best = problem.evaluate(&primary.best);
    let cross = problem.evaluate(&check.best);
    let table5 = problem.evaluate(&TABLE5);
    let difference_n = best.drawbar_pull_n - cross.drawbar_pull_n;
    let report = OptimizeReport {
        optimum: best.design,
        drawbar_pull_n: best.drawbar_pull_n,
        constraints: best.constraints.clone(),
        table5,
        cross_check: CrossCheck {
            method: check.method,
            drawbar_pull_n: cross.drawbar_pull_n,
            design: cross.design,
            difference_n,
            agrees: difference_n.abs() <= AGREEMENT * best.drawbar_pull_n.abs(),
        },
        run: RunInfo {
            method: primary.method,
            algo,
            seed: settings.seed,
            whales: settings.whales,
            iterations: settings.iterations,
            evaluations: primary.evaluations,
            wall_time_s,
            soil: problem.calibration.soil.name().into(),
            slip: problem.calibration.operating_slip,
            grouser_base_m: problem.calibration.grouser_base_m,
            power: problem.power,
        },
        verify: None,
    };
    Ok((report, primary.histories))
}
