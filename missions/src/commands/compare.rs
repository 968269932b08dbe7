//! `uatv compare [MISSION.toml] --vehicles pre,post`: vehicles side by side on a beach-tow
//! mission and their towing capacities.

use std::path::PathBuf;

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};

use super::{SoilArgs, print_json};
use crate::error::Error;
use crate::mission::compare;
use crate::mission::spec::{self, MissionFile};

/// Flags of `uatv compare`.
#[derive(Debug, Args)]
pub struct CompareArgs {
    /// Beach-tow mission file; default: assets/missions/beach-tow.toml (built in).
    pub mission: Option<PathBuf>,
    /// Vehicles, comma-separated: pre, mid, post or URDF paths.
    #[arg(long, default_value = "pre,post", value_delimiter = ',')]
    pub vehicles: Vec<String>,
    /// Output folder; default: out/compare-<mission name>.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Skip the towing-capacity sweep.
    #[arg(long)]
    pub no_capacity: bool,
    /// Print compare.json on stdout too.
    #[arg(long)]
    pub json: bool,
    /// Soil and calibration.
    #[command(flatten)]
    pub soil: SoilArgs,
    /// Recordings (one file per vehicle).
    #[command(flatten)]
    pub record: super::record_args::RecordArgs,
}

/// Runs `uatv compare`; `--rrd`/`--mcap` record each vehicle's mission run (not the capacity
/// sweeps) to its own file, `FILE.<vehicle>.rrd`.
pub fn run(args: &CompareArgs) -> Result<(), Error> {
    let mission = match &args.mission {
        Some(p) => MissionFile::load(p)?,
        None => spec::default_beach_tow()?,
    }
    .with_soil_flag(args.soil.soil.as_deref())?;
    if args.vehicles.is_empty() || args.vehicles.iter().any(|v| v.trim().is_empty()) {
        return Err(Error::Usage(format!(
            "--vehicles {:?}: allowed a comma-separated list of pre, mid, post or URDF paths, \
             none empty",
            args.vehicles.join(",")
        )));
    }
    for v in &args.vehicles {
        crate::mission::vehicle(v).map_err(|e| {
            Error::flag(
                format!("--vehicles: {v:?} (allowed pre, mid, post or a URDF file)"),
                e,
            )
        })?;
    }
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(format!("compare-{}", mission.name)));
    crate::output::prepare_dir("--out", &out)?;
    let cal = args.soil.resolve()?;
    let progress =
        ProgressBar::new(args.vehicles.len() as u64 * if args.no_capacity { 1 } else { 9 });
    progress.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} runs {msg} [{elapsed}]")
            .expect("the template is valid"),
    );
    let record = args.record.recordings();
    let (c, traces, recordings) = compare::compare(
        &mission,
        &args.vehicles,
        &cal,
        !args.no_capacity,
        &progress,
        &record,
    )?;
    progress.finish_and_clear();
    super::record_args::print_written(&recordings)?;
    super::record_args::print_live(&record)?;
    compare::write(&out, &c, &traces)?;
    if args.json {
        print_json(&c)?;
    } else {
        crate::say!("{}", compare::markdown(&c).trim_end());
    }
    crate::say!(
        "wrote {}/compare.json, compare.md, timeseries.csv and plots",
        out.display()
    );
    match c.runs.iter().find(|r| r.results.header.error.is_some()) {
        Some(r) => Err(Error::Incomplete(format!(
            "{}: {}: run stopped: {}; partial results kept in {}",
            mission.path.display(),
            r.name,
            r.results.header.error.as_deref().unwrap_or(""),
            out.display()
        ))),
        None => Ok(()),
    }
}
