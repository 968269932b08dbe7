//! `uatv run MISSION.toml`: runs a simulated mission and writes results, CSV and plots.

use std::path::PathBuf;

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};

use super::SoilArgs;
use crate::error::CliError;
use crate::mission::results::Results;
use crate::mission::spec::MissionFile;
use crate::mission::{results, runner};

/// Flags of `uatv run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Mission file (TOML), e.g. assets/missions/drawbar-pull.toml.
    pub mission: Option<PathBuf>,
    /// Vehicle: pre, mid, post or a URDF path; default: the mission's.
    #[arg(long)]
    pub vehicle: Option<String>,
    /// Output folder for results.json, timeseries.csv and the PNG plots.
    #[arg(long, default_value = "out/run")]
    pub out: PathBuf,
    #[command(flatten)]
    soil: SoilArgs,
}

/// Runs `uatv run`.
pub fn run(args: &RunArgs) -> Result<(), CliError> {
    let path = args.mission.as_ref().ok_or_else(|| {
        CliError::Usage(
            "uatv run needs a mission file, e.g. `uatv run assets/missions/drawbar-pull.toml` \
             (a default beach-tow mission comes in a later release)"
                .into(),
        )
    })?;
    let mission = MissionFile::load(path)?;
    let cal = args.soil.resolve()?;
    let vehicle = crate::mission::vehicle(args.vehicle.as_deref().unwrap_or(&mission.vehicle))?;
    let progress = ProgressBar::new(1);
    progress.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} runs {msg} [{elapsed}]")
            .expect("the template is valid"),
    );
    let outcome = runner::run(&mission, vehicle, &cal, &progress)?;
    progress.finish_and_clear();
    results::write(&args.out, &outcome.results, &outcome.traces)?;
    summary(&outcome.results);
    println!(
        "wrote {}/results.json, timeseries.csv and plots",
        args.out.display()
    );
    match outcome.error {
        Some(e) => Err(CliError::Input {
            path: path.clone(),
            message: format!(
                "run stopped: {e}; partial results kept in {}",
                args.out.display()
            ),
        }),
        None => Ok(()),
    }
}

fn summary(results: &Results) {
    match results {
        Results::DrawbarPull(r) => {
            let h = &r.header;
            println!("{} — {} on {} (per track)", h.mission, h.vehicle, h.soil);
            println!(
                "  {:>6} {:>12} {:>12} {:>8} {:>10}",
                "slip", "sim DP / N", "model / N", "error", "sinkage/mm"
            );
            for (k, (s, m)) in r
                .dp_slip_curve
                .iter()
                .zip(&r.model_dp_slip_curve)
                .enumerate()
            {
                println!(
                    "  {:>6.3} {:>12.1} {:>12.1} {:>+7.2}% {:>10.3}",
                    s[0],
                    s[1],
                    m[1],
                    (s[1] / m[1] - 1.0) * 100.0,
                    r.sinkage_m[k] * 1e3
                );
            }
            if let Some(dp) = r.drawbar_pull_n {
                println!("  drawbar pull at slip {:.3}: {dp:.1} N", r.operating_slip);
            }
            println!("  Bekker sinkage (eq 1): {:.3} mm", r.model_sinkage_m * 1e3);
        }
        Results::GradeClimb(r) => {
            let h = &r.header;
            println!("{} — {} on {}", h.mission, h.vehicle, h.soil);
            for c in &r.climbs {
                println!("  slope {:>6.2}°  steady slip {:.4}", c[0], c[1]);
            }
            match r.max_gradability_deg {
                Some(g) => println!(
                    "  max gradability at slip ≤ {:.3}: {g:.2}° (model {:.2}°){}",
                    r.operating_slip,
                    r.model_max_gradability_deg,
                    if r.limited_by_ramps {
                        ", limited by the steepest ramp"
                    } else {
                        ""
                    }
                ),
                None => println!("  max gradability: not reached"),
            }
        }
        Results::BeachTow(r) => {
            let h = &r.header;
            println!("{} — {} on {}", h.mission, h.vehicle, h.soil);
            println!(
                "  {} after {:.2} s, {:.2} m (to x = {:.2} m)",
                r.outcome, r.time_s, r.distance_m, r.final_x_m
            );
            println!(
                "  hitch tension mean {:.0} N, peak {:.0} N; track energy {:.0} kJ",
                r.hitch_tension_n.mean,
                r.hitch_tension_n.peak,
                r.energy_j / 1e3
            );
            if let (Some(x), Some(z)) = (r.stalled_at_x_m, &r.stalled_zone) {
                println!("  stalled at x = {x:.2} m ({z})");
            }
        }
    }
}
