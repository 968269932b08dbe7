//! `uatv optimize`: WOA search of the track design space with a grid cross-check.

use std::path::PathBuf;

use clap::builder::PossibleValue;
use clap::{Args, ValueEnum};
use terrain::constraints::PowerLimit;
use vehicle_models::TRACK_WEIGHT_N;
use vehicle_models::design_space::{DesignSpace, TABLE4};

use super::{SoilArgs, print_json};
use crate::error::Error;
use crate::optimize::TrackProblem;
use crate::optimize::search::{Algo, TABLE5, VerifyReport, optimize, verify};
use crate::optimize::woa::WoaSettings;
use crate::output::{create_dir, write_file};
use crate::plot::{self, Chart, Series};

impl ValueEnum for Algo {
    fn value_variants<'a>() -> &'a [Self] {
        &[Algo::Woa, Algo::Grid]
    }

    fn to_possible_value(&self) -> Option<PossibleValue> {
        Some(match self {
            Algo::Woa => {
                PossibleValue::new("woa").help("Whale Optimization Algorithm (the paper's)")
            }
            Algo::Grid => {
                PossibleValue::new("grid").help("Zooming dense grid (deterministic, no seed)")
            }
        })
    }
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
    record: super::record_args::RecordArgs,
    /// Print the results JSON.
    #[arg(long)]
    json: bool,
}

/// Runs `uatv optimize`.
pub fn run(args: &OptimizeArgs) -> Result<(), Error> {
    let space = match &args.bounds {
        Some(p) => DesignSpace::load(p).map_err(|e| Error::flag("--bounds", e))?,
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
        let record = args.record.recordings();
        let o = report.optimum;
        let optimum = [
            o.track_width_mm,
            o.track_length_mm,
            o.grouser_height_mm,
            o.grouser_spacing_mm,
            o.v_angle_deg,
        ];
        report.verify = Some(VerifyReport {
            optimum: verify(&problem, "optimum", &optimum, &record)?,
            table5: verify(&problem, "table5", &TABLE5, &record)?,
        });
        super::record_args::print_live(&record)?;
    }
    create_dir(&args.out)?;
    let text =
        serde_json::to_string_pretty(&report).map_err(|e| Error::serialize("optimize.json", e))?;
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
