//! `uatv optimize`: WOA search of the track design space with a grid cross-check.

use std::path::PathBuf;
use std::time::Instant;

use clap::{Args, ValueEnum};
use rayon::prelude::*;
use serde::Serialize;
use terrain::constraints::PowerLimit;
use vehicle_models::design_space::{DesignSpace, TABLE4};
use vehicle_models::{TRACK_WEIGHT_N, designs::POST};

use super::{SoilArgs, print_json};
use crate::error::CliError;
use crate::optimize::woa::{self, WoaSettings};
use crate::optimize::{Design, Evaluation, TrackProblem, design, grid};
use crate::output::{create_dir, write_file};
use crate::plot::{self, Chart, Series};

/// The search algorithm.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Algo {
    /// Whale Optimization Algorithm (the paper's).
    Woa,
    /// Zooming dense grid (deterministic, no seed).
    Grid,
}

/// Flags of `uatv optimize`.
#[derive(Debug, Args)]
pub struct OptimizeArgs {
    /// Search algorithm; the other one is run as the cross-check.
    #[arg(long, value_enum, default_value = "woa")]
    algo: Algo,
    /// Random seed of WOA.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// WOA population.
    #[arg(long, default_value_t = 30)]
    whales: usize,
    /// WOA iterations.
    #[arg(long, default_value_t = 500)]
    iterations: usize,
    /// Independent WOA runs (seeds derived from --seed); the best is kept. One 30 × 500 run
    /// lands in a poor local optimum for about one seed in ten on the calibrated beach sand.
    #[arg(long, default_value_t = 4)]
    runs: usize,
    /// Design-variable bounds (TOML with track_width_mm = [lo, hi], …); default: Table 4.
    #[arg(long)]
    bounds: Option<PathBuf>,
    #[command(flatten)]
    soil: SoilArgs,
    /// Output folder for optimize.json and convergence.png.
    #[arg(long, default_value = "out/optimize")]
    out: PathBuf,
    /// Also run the optimum and Table 5's design through the full-vehicle drawbar-pull and
    /// grade-climb missions and report sim against model.
    #[arg(long)]
    verify: bool,
    /// Recordings of the `--verify` runs (`FILE.<design>-<mission>.rrd`).
    #[command(flatten)]
    record: crate::record::RecordArgs,
    /// Print the results JSON.
    #[arg(long)]
    json: bool,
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

fn verify(
    problem: &TrackProblem,
    name: &'static str,
    x: &Design,
    record: &crate::record::RecordArgs,
) -> Result<Verification, CliError> {
    let design = vehicle_models::TrackDesign {
        name,
        width_mm: x[0],
        length_mm: x[1],
        grouser_height_mm: x[2],
        grouser_spacing_mm: x[3],
        v_angle_deg: x[4],
    };
    let cal = &problem.calibration;
    let (sim_dp, sim_grade) =
        crate::mission::table6::verify_design(&design, design.name, cal, record)?;
    let g = problem.geometry(x)?;
    let grade =
        terrain::performance::max_gradability(&cal.soil, &g, problem.weight_n, cal.operating_slip)?;
    Ok(Verification {
        sim_drawbar_pull_n: sim_dp,
        model_drawbar_pull_n: problem.evaluate(x).drawbar_pull_n,
        sim_max_gradability_deg: sim_grade,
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
const TABLE5: Design = [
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
) -> Result<(OptimizeReport, Vec<Vec<f64>>), CliError> {
    if settings.whales == 0 || settings.iterations == 0 || runs == 0 {
        return Err(CliError::Usage(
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

/// Runs `uatv optimize`.
pub fn run(args: &OptimizeArgs) -> Result<(), CliError> {
    let space = match &args.bounds {
        Some(p) => DesignSpace::load(p).map_err(|e| CliError::Usage(e.to_string()))?,
        None => TABLE4,
    };
    let problem = TrackProblem {
        calibration: args.soil.resolve()?,
        space,
        power: PowerLimit::default(),
        weight_n: TRACK_WEIGHT_N,
        max_ground_pressure_pa: crate::optimize::default_max_ground_pressure(),
    };
    let settings = WoaSettings {
        whales: args.whales,
        iterations: args.iterations,
        seed: args.seed,
    };
    crate::output::prepare_dir("--out", &args.out)?;
    let (mut report, histories) = optimize(&problem, args.algo, &settings, args.runs)?;
    if args.verify {
        let o = report.optimum;
        let optimum = [
            o.track_width_mm,
            o.track_length_mm,
            o.grouser_height_mm,
            o.grouser_spacing_mm,
            o.v_angle_deg,
        ];
        report.verify = Some(VerifyReport {
            optimum: verify(&problem, "optimum", &optimum, &args.record)?,
            table5: verify(&problem, "table5", &TABLE5, &args.record)?,
        });
    }
    create_dir(&args.out)?;
    let text = serde_json::to_string_pretty(&report).map_err(|e| CliError::Usage(e.to_string()))?;
    write_file(&args.out.join("optimize.json"), &text)?;
    let chart = Chart {
        title: format!("{:?} convergence: best penalised drawbar pull", args.algo),
        x_label: "iteration".into(),
        y_label: "drawbar pull / N".into(),
        series: histories
            .iter()
            .enumerate()
            .map(|(run, h)| Series {
                name: format!("run {}", run + 1),
                // Infeasible starts carry the penalty; plot from the first feasible best.
                points: h
                    .iter()
                    .enumerate()
                    .filter(|(_, v)| **v > 0.0)
                    .map(|(k, v)| (k as f64, *v))
                    .collect(),
            })
            .collect(),
    };
    plot::write(&args.out.join("convergence.png"), &chart)?;
    if args.json {
        return print_json(&report);
    }
    let o = &report.optimum;
    let t5 = &report.table5;
    crate::say!(
        "{} in {:.3} s ({} evaluations)",
        report.run.method,
        report.run.wall_time_s,
        report.run.evaluations
    );
    crate::say!("  {:<22} {:>10} {:>10}", "", "optimum", "Table 5");
    for (name, a, b) in [
        (
            "track width / mm",
            o.track_width_mm,
            t5.design.track_width_mm,
        ),
        (
            "track length / mm",
            o.track_length_mm,
            t5.design.track_length_mm,
        ),
        (
            "grouser height / mm",
            o.grouser_height_mm,
            t5.design.grouser_height_mm,
        ),
        (
            "grouser spacing / mm",
            o.grouser_spacing_mm,
            t5.design.grouser_spacing_mm,
        ),
        ("V-angle / deg", o.v_angle_deg, t5.design.v_angle_deg),
        ("drawbar pull / N", report.drawbar_pull_n, t5.drawbar_pull_n),
    ] {
        crate::say!("  {name:<22} {a:>10.3} {b:>10.3}");
    }
    for (name, c) in &report.constraints {
        crate::say!(
            "  constraint {name:<22} {:>10.4} ≤ {:<10.4} slack {:+.4} {}",
            c.value,
            c.limit,
            c.slack(),
            if c.satisfied { "ok" } else { "VIOLATED" }
        );
    }
    crate::say!(
        "  cross-check ({}): {:.3} N, difference {:+.3} N ({})",
        report.cross_check.method,
        report.cross_check.drawbar_pull_n,
        report.cross_check.difference_n,
        if report.cross_check.agrees {
            "agrees within 0.5 %"
        } else {
            "DISAGREES"
        }
    );
    if let Some(v) = &report.verify {
        for (name, r) in [("optimum", &v.optimum), ("Table 5", &v.table5)] {
            crate::say!(
                "  full vehicle, {name}: drawbar pull sim {:.1} N / model {:.1} N ({:+.2} %), \
                 gradability sim {:.2}° / model {:.2}°",
                r.sim_drawbar_pull_n,
                r.model_drawbar_pull_n,
                (r.sim_drawbar_pull_n / r.model_drawbar_pull_n - 1.0) * 100.0,
                r.sim_max_gradability_deg,
                r.model_max_gradability_deg
            );
        }
    }
    crate::say!(
        "wrote optimize.json and convergence.png to {}",
        args.out.display()
    );
    Ok(())
}
