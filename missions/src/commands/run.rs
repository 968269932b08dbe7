//! `uatv run [MISSION.toml]`: runs a simulated mission and writes results, CSV and plots; with
//! no mission file, the default job: the beach tow (`assets/missions/beach-tow.toml`) on the
//! post vehicle into `out/beach-tow`.

use std::path::PathBuf;

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use sim::rigs::STEADY_CV_LIMIT;

use super::SoilArgs;
use super::record_args::{RecordArgs, print_live, print_written};
use crate::error::Error;
use crate::mission::results::Results;
use crate::mission::spec::{self, MissionFile};
use crate::mission::{results, runner};

/// Flags of `uatv run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Mission file (TOML), e.g. assets/missions/drawbar-pull.toml; default: the beach tow
    /// (assets/missions/beach-tow.toml).
    pub mission: Option<PathBuf>,
    /// Vehicle: pre, mid, post or a URDF path; default: the mission's.
    #[arg(long)]
    pub vehicle: Option<String>,
    /// Output folder for results.json, timeseries.csv and the PNG plots; default:
    /// out/<mission name> (out/beach-tow for the default job).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Soil and calibration.
    #[command(flatten)]
    pub soil: SoilArgs,
    /// Recordings; the default job records `<out>/beach-tow.rrd` unless `--rrd` says where.
    #[command(flatten)]
    pub record: RecordArgs,
    /// Exit with status 1 when a beach tow ends without arriving (stalled, timed out); without
    /// it such a run is a result, reported with status 0.
    #[arg(long)]
    pub fail_on_stall: bool,
}

impl RunArgs {
    /// The mission to run: the file given, or the built-in beach tow, with `--soil` in place
    /// of its soil (an explicit flag always overrides the file).
    pub fn mission(&self) -> Result<MissionFile, Error> {
        match &self.mission {
            Some(p) => MissionFile::load(p),
            None => spec::default_beach_tow(),
        }?
        .with_soil_flag(self.soil.soil.as_deref())
    }

    /// The output folder for `mission`.
    pub fn out_dir(&self, mission: &MissionFile) -> PathBuf {
        self.out
            .clone()
            .unwrap_or_else(|| PathBuf::from("out").join(&mission.name))
    }
}

/// Runs `uatv run`, recording to the files `--rrd`/`--mcap` name (and, for the default job,
/// to `<out>/beach-tow.rrd`). The files are closed, valid, whether the run ends, fails or is
/// interrupted by Ctrl-C.
pub fn run(args: &RunArgs) -> Result<(), Error> {
    let mission = args.mission()?;
    let out = args.out_dir(&mission);
    crate::output::prepare_dir("--out", &out)?;
    let mut record = args.record.recordings();
    if args.mission.is_none() && record.asked.rrd.is_none() {
        record.asked.rrd = Some(out.join(format!("{}.rrd", mission.name)));
    }
    let vehicle = crate::mission::vehicle_for(args.vehicle.as_deref(), &mission)?;
    let cal = args.soil.resolve()?;
    let mut sink = record.open(None, &vehicle, &mission.name)?;
    let mut checkpoint = crate::checkpoint::Checkpoint::start(
        &out,
        &mission.name,
        spec::kind_name(mission.kind()),
        &vehicle.name,
    )?;
    let outcome = run_with(
        args,
        &mission,
        vehicle,
        &cal,
        &out,
        &mut sim::Tee(&mut checkpoint, &mut sink),
    );
    print_written(&crate::record::finish(sink)?)?;
    print_live(&record)?;
    match (outcome, checkpoint.into_error()) {
        (Ok(()), Some(e)) => Err(e),
        (outcome, _) => outcome,
    }
}

/// Runs `mission` on `vehicle` into `out`, feeding every step and mission event to `sink` (a
/// recording) as well.
fn run_with(
    args: &RunArgs,
    mission: &MissionFile,
    vehicle: vehicle_models::Vehicle,
    cal: &crate::calibration::Calibration,
    out: &std::path::Path,
    sink: &mut dyn sim::Observer,
) -> Result<(), Error> {
    let progress = ProgressBar::new(1);
    progress.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} {msg} [{elapsed}]")
            .expect("the template is valid"),
    );
    if args.mission.is_none() {
        crate::say!(
            "default job: {} (assets/missions/beach-tow.toml) on {}",
            mission.name,
            vehicle.name
        );
    }
    let outcome = runner::run_observed(mission, vehicle, cal, &progress, sink)?;
    progress.finish_and_clear();
    results::write(out, &outcome.results, &outcome.traces)?;
    summary(&outcome.results)?;
    crate::say!(
        "wrote {}/results.json, timeseries.csv and plots",
        out.display()
    );
    match outcome.error {
        Some(source) => Err(Error::Simulation {
            path: mission.path.clone(),
            source,
            kept: out.to_path_buf(),
        }),
        None if args.fail_on_stall => match &outcome.results {
            Results::BeachTow(r) if r.outcome != crate::mission::beach_tow::End::Arrived.name() => {
                Err(Error::MissionFailed(format!(
                    "{}: the beach tow {} (--fail-on-stall)",
                    mission.path.display(),
                    r.outcome
                )))
            }
            _ => Ok(()),
        },
        None => Ok(()),
    }
}

fn warnings(list: &[String]) -> Result<(), Error> {
    for w in list {
        crate::say!("  warning: {w}");
    }
    Ok(())
}

fn summary(results: &Results) -> Result<(), Error> {
    match results {
        Results::DrawbarPull(r) => {
            let h = &r.header;
            crate::say!("{} — {} on {} (per track)", h.mission, h.vehicle, h.soil);
            crate::say!(
                "  {:>6} {:>12} {:>12} {:>8} {:>10} {:>9}",
                "slip",
                "sim DP / N",
                "model / N",
                "error",
                "sinkage/mm",
                "load cv"
            );
            for (k, (s, m)) in r
                .dp_slip_curve
                .iter()
                .zip(&r.model_dp_slip_curve)
                .enumerate()
            {
                let cv = r.normal_load_cv[k];
                if cv > STEADY_CV_LIMIT {
                    crate::say!(
                        "  {:>6.3} {:>12} {:>12.1} {:>8} {:>10} {:>8.2}%",
                        s[0],
                        "unsteady",
                        m[1],
                        "",
                        "",
                        cv * 100.0
                    );
                    continue;
                }
                crate::say!(
                    "  {:>6.3} {:>12.1} {:>12.1} {:>+7.2}% {:>10.3} {:>8.2}%",
                    s[0],
                    s[1],
                    m[1],
                    (s[1] / m[1] - 1.0) * 100.0,
                    r.sinkage_m[k] * 1e3,
                    cv * 100.0
                );
            }
            if let Some(dp) = r.drawbar_pull_n {
                crate::say!("  drawbar pull at slip {:.3}: {dp:.1} N", r.operating_slip);
            }
            crate::say!("  Bekker sinkage (eq 1): {:.3} mm", r.model_sinkage_m * 1e3);
            warnings(&r.warnings)?;
        }
        Results::GradeClimb(r) => {
            let h = &r.header;
            crate::say!("{} — {} on {}", h.mission, h.vehicle, h.soil);
            for (c, cv) in r.climbs.iter().zip(&r.normal_load_cv) {
                if *cv > STEADY_CV_LIMIT {
                    crate::say!(
                        "  slope {:>6.2}°  unsteady (load cv {:.1} %)",
                        c[0],
                        cv * 100.0
                    );
                } else {
                    crate::say!("  slope {:>6.2}°  steady slip {:.4}", c[0], c[1]);
                }
            }
            match r.max_gradability_deg {
                Some(g) => crate::say!(
                    "  max gradability at slip ≤ {:.3}: {g:.2}° (model {:.2}°){}",
                    r.operating_slip,
                    r.model_max_gradability_deg,
                    if r.limited_by_ramps {
                        ", limited by the steepest ramp"
                    } else {
                        ""
                    }
                ),
                None if !r.warnings.is_empty() => {
                    crate::say!("  max gradability: no steady result (warnings below)")
                }
                None => crate::say!("  max gradability: not reached"),
            }
            warnings(&r.warnings)?;
        }
        Results::BeachTow(r) => {
            let h = &r.header;
            crate::say!("{} — {} on {}", h.mission, h.vehicle, h.soil);
            crate::say!(
                "  {} after {:.2} s, {:.2} m travelled (to x = {:.2} m)",
                r.outcome,
                r.time_s,
                r.distance_m,
                r.final_x_m
            );
            crate::say!(
                "  hitch tension mean {:.0} N, peak {:.0} N{}; energy {:.0} kJ",
                r.hitch_tension_n.mean,
                r.hitch_tension_n.peak,
                r.hitch_tension_n.steady.map_or(String::new(), |t| format!(
                    ", steady on level dry sand {t:.0} N (μ·m·g {:.0} N)",
                    r.pipeline_friction_n
                )),
                r.energy_j / 1e3
            );
            crate::say!(
                "  slip {} ; sinkage {} mm (fl, fr, rl, rr, aground)",
                r.slip.map(|i| format!("{i:.3}")).join(", "),
                r.sinkage_m.map(|z| format!("{:.1}", z * 1e3)).join(", ")
            );
            if let (Some(x), Some(z)) = (r.stalled_at_x_m, &r.stalled_zone) {
                crate::say!("  stalled at x = {x:.2} m ({z})");
            }
            warnings(&r.warnings)?;
        }
    }
    Ok(())
}
