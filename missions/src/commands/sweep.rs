//! `uatv sweep`: evaluate a design-space plan, optionally one shard of it; `uatv sweep merge`.

use std::path::{Path, PathBuf};

use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};

use crate::error::Error;
use crate::output::{create_dir, write_file};
use crate::plot;
use crate::sweep::{self, Plan, Shard, SweepOutput};

/// Flags of `uatv sweep`.
#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct SweepArgs {
    /// `merge` joins shard outputs.
    #[command(subcommand)]
    command: Option<SweepCommand>,
    /// The plan (TOML), e.g. assets/sweeps/grouser.toml.
    plan: Option<PathBuf>,
    /// Run only shard k of n (1-based), e.g. `--shard 3/8` for a Slurm array task.
    #[arg(long)]
    shard: Option<Shard>,
    /// Output folder.
    #[arg(long, default_value = "out/sweep")]
    out: PathBuf,
    /// Recordings of every case's runs in a vehicle-mode plan
    /// (`FILE.case<index>-<mission>.rrd`).
    #[command(flatten)]
    record: super::record_args::RecordArgs,
}

/// Sweep subcommands.
#[derive(Debug, Subcommand)]
pub enum SweepCommand {
    /// Join shard outputs (files or folders holding sweep-shard-*.json) into sweep.json/.csv.
    Merge {
        /// Shard files or folders.
        #[arg(required = true)]
        inputs: Vec<PathBuf>,
        /// Output folder.
        #[arg(long, default_value = "out/sweep")]
        out: PathBuf,
    },
}

fn write_outputs(
    out: &SweepOutput,
    dir: &Path,
    stem: &str,
    plan_path: Option<&Path>,
) -> Result<(), Error> {
    create_dir(dir)?;
    let json = serde_json::to_string_pretty(out).map_err(|e| Error::serialize("sweep JSON", e))?;
    write_file(&dir.join(format!("{stem}.json")), &json)?;
    write_file(&dir.join(format!("{stem}.csv")), &sweep::to_csv(out))?;
    if out.shard.n == 1
        && let Some(chart) = sweep::chart(out)
    {
        plot::write(&dir.join(format!("{stem}.png")), &chart)?;
    }
    let failed = out.rows.iter().filter(|r| r.error.is_some()).count();
    crate::say!(
        "{} of {} cases ({} could not be evaluated) → {}/{stem}.json, .csv",
        out.rows.len(),
        out.total_cases,
        failed,
        dir.display()
    );
    if out.interrupted {
        let left = out
            .rows
            .iter()
            .filter(|r| r.error.as_deref() == Some(sweep::INTERRUPTED))
            .count();
        return Err(Error::Incomplete(format!(
            "sweep interrupted: {left} of {} cases not evaluated (marked in {}/{stem}.json)",
            out.rows.len(),
            dir.display()
        )));
    }
    if let Some(first) = out.rows.iter().find(|r| r.error.is_some()) {
        return Err(Error::Incomplete(format!(
            "{}{failed} of {} cases failed (each row's `error` in {}/{stem}.json says why); \
             the first, case {}: {}",
            plan_path.map_or(String::new(), |p| format!("{}: ", p.display())),
            out.rows.len(),
            dir.display(),
            first.index,
            first.error.as_deref().unwrap_or_default()
        )));
    }
    Ok(())
}

fn shard_files(inputs: &[PathBuf]) -> Result<Vec<PathBuf>, Error> {
    let mut files = Vec::new();
    for p in inputs {
        if p.is_dir() {
            let mut found: Vec<PathBuf> = std::fs::read_dir(p)
                .map_err(|e| Error::io(p, e))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| {
                    f.file_name()
                        .and_then(|n| n.to_str())
                        .is_some_and(|n| n.starts_with("sweep-shard-") && n.ends_with(".json"))
                })
                .collect();
            found.sort();
            files.extend(found);
        } else {
            files.push(p.clone());
        }
    }
    Ok(files)
}

/// Runs `uatv sweep`.
pub fn run(args: &SweepArgs) -> Result<(), Error> {
    if let Some(SweepCommand::Merge { inputs, out }) = &args.command {
        let parts = shard_files(inputs)?
            .into_iter()
            .map(|f| {
                let text = std::fs::read_to_string(&f).map_err(|e| Error::io(&f, e))?;
                let part: SweepOutput =
                    serde_json::from_str(&text).map_err(|e| Error::field(&f, "shard JSON", e))?;
                Ok((f, part))
            })
            .collect::<Result<Vec<_>, Error>>()?;
        crate::output::prepare_dir("--out", out)?;
        return write_outputs(&sweep::merge(parts)?, out, "sweep", None);
    }
    let path = args
        .plan
        .as_ref()
        .ok_or_else(|| Error::Usage("uatv sweep: give a plan file (or `merge`)".into()))?;
    let plan = Plan::load(path)?;
    let record = args.record.recordings();
    record.check()?;
    if record.asked.foxglove.is_some() {
        return Err(Error::Usage(
            "uatv sweep: --foxglove serves one run, and a sweep runs its cases in parallel \
             (record them with --mcap, or stream them to one viewer with --connect)"
                .into(),
        ));
    }
    if record.any() && plan.mode == sweep::Mode::Analytic {
        return Err(Error::Usage(format!(
            "uatv sweep: --rrd/--mcap record simulated runs, and {} is an analytic plan              (mode = \"vehicle\" simulates each case)",
            path.display()
        )));
    }
    crate::output::prepare_dir("--out", &args.out)?;
    let shard = args.shard.unwrap_or(Shard { k: 1, n: 1 });
    let cases = (plan.total_cases() + shard.n - shard.k) / shard.n;
    let bar = ProgressBar::new(cases as u64).with_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} cases, {per_sec}, eta {eta}")
            .expect("static template"),
    );
    let output = sweep::run(&plan, shard, &record, || bar.inc(1))?;
    bar.finish_and_clear();
    super::record_args::print_written(&output.recordings)?;
    super::record_args::print_live(&record)?;
    let stem = if shard.n == 1 {
        "sweep".to_string()
    } else {
        format!("sweep-shard-{}-of-{}", shard.k, shard.n)
    };
    write_outputs(&output, &args.out, &stem, Some(path))
}
