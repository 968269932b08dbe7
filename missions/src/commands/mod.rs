//! The `uatv` subcommands.

/// `println!` for the commands: a closed standard output (`uatv … | head`) returns
/// [`Error::BrokenPipe`] from the enclosing function instead of panicking.
#[macro_export]
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout(), $($arg)*).map_err($crate::Error::stdout)?
    }};
}

use clap::{Args, Parser, Subcommand};
use terrain::Soil;

use crate::calibration::Calibration;
use crate::error::Error;

pub mod bench;
pub mod calibrate;
pub mod compare;
pub mod dp_curve;
pub mod exit;
pub mod model;
pub mod optimize;
mod progress;
pub mod record_args;
pub mod recover;
pub mod run;
pub mod shoe;
pub mod soil_bin;
pub mod soil_test;
pub mod sweep;
pub mod table6;

/// UATV terrain-mission simulator.
#[derive(Debug, Parser)]
#[command(
    name = "uatv",
    version,
    about,
    after_help = "Exit status: 0 success; 1 a run failed (diverged, a sweep case failed, a \
                  beach tow that did not arrive under --fail-on-stall); 2 bad input (a file, \
                  field, flag or output path refused before anything ran); 130 interrupted \
                  (Ctrl-C, SIGTERM: what ran is written and closed); 141 standard output \
                  closed by its reader."
)]
pub struct Cli {
    /// What to run.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Table 6 side by side: the paper and the analytic model.
    Table6(table6::Table6Args),
    /// Full single-track breakdown (eqs 19–28) for one design, soil and slip.
    Model(model::ModelArgs),
    /// Soil thrust of one track shoe (eqs 8–18); `--table2` runs the paper's Table 2 matrix.
    Shoe(shoe::ShoeArgs),
    /// Fit the unknown soil parameters, grouser base and operating slip to Table 6.
    Calibrate(calibrate::CalibrateArgs),
    /// Drawbar pull against slip for pre, mid and post (CSV, PNG, SVG).
    DpCurve(dp_curve::DpCurveArgs),
    /// Search the track design space (WOA, paper §5) under constraints 29–30, with a grid cross-check.
    Optimize(optimize::OptimizeArgs),
    /// DEM soil bin: single-shoe drag test (`--dem`), the paper's Table 2 matrix (`--table2`).
    SoilBin(soil_bin::SoilBinArgs),
    /// Virtual soil tests on the DEM sand (`--dem`): plate sinkage, shear box, density, repose.
    SoilTest(soil_test::SoilTestArgs),
    /// Evaluate a design-space plan in parallel (`--shard k/n` for clusters; `sweep merge`).
    Sweep(sweep::SweepArgs),
    /// Run a simulated mission (full vehicle in rapier on deformable soil): results, CSV, plots.
    Run(run::RunArgs),
    /// Real-time factor of the simulated missions on this machine.
    Bench(bench::BenchArgs),
    /// Vehicles side by side on a beach-tow mission, and their towing capacities.
    Compare(compare::CompareArgs),
    /// Rewrite an MCAP recording cut short (a killed run) with the summary readers need.
    Recover(recover::RecoverArgs),
}

/// Runs one parsed command line.
pub fn run(cli: Cli) -> Result<(), Error> {
    match cli.command {
        Command::Table6(a) => table6::run(&a),
        Command::Model(a) => model::run(&a),
        Command::Shoe(a) => shoe::run(&a),
        Command::Calibrate(a) => calibrate::run(&a),
        Command::DpCurve(a) => dp_curve::run(&a),
        Command::Optimize(a) => optimize::run(&a),
        Command::Sweep(a) => sweep::run(&a),
        Command::SoilBin(a) => soil_bin::run(&a),
        Command::SoilTest(a) => soil_test::run(&a),
        Command::Run(a) => run::run(&a),
        Command::Bench(a) => bench::run(&a),
        Command::Compare(a) => compare::run(&a),
        Command::Recover(a) => recover::run(&a),
    }
}

/// Soil and calibration selection shared by the model commands.
#[derive(Debug, Clone, Args)]
pub struct SoilArgs {
    /// Soil preset (beach-sand, dry-sand, lete-sand, sandy-loam, clay, saturated-sand,
    /// swash-sand, dem-sand, joint-sand, joint-dry-sand) or a soil TOML file;
    /// default: the calibration's soil.
    #[arg(long)]
    pub soil: Option<String>,
    /// Calibration (soil, grouser base, operating slip): built-in `beach-sand` (the Table 6
    /// fit, the default) or `joint-sand` (Table 6 and the DEM shoe drags), or a file.
    #[arg(long)]
    pub calibration: Option<String>,
}

impl SoilArgs {
    /// The calibration, with the soil replaced when `--soil` is given.
    pub fn resolve(&self) -> Result<Calibration, Error> {
        let mut cal = match &self.calibration {
            Some(p) => {
                Calibration::resolve(p).map_err(|e| Error::flag(format!("--calibration {p}"), e))?
            }
            None => Calibration::builtin()?,
        };
        if let Some(s) = &self.soil {
            cal.soil = Soil::resolve(s).map_err(|e| Error::flag(format!("--soil {s:?}"), e))?;
        }
        Ok(cal)
    }
}

/// Ends the program on clap's error or `--help`/`--version` text: printed as clap does, but
/// a closed standard output ends quietly with [`exit::BROKEN_PIPE`].
pub fn clap_exit(e: &clap::Error) -> std::process::ExitCode {
    use std::io::Write as _;
    let styled = e.render();
    let terminal = if e.use_stderr() {
        std::io::IsTerminal::is_terminal(&std::io::stderr())
    } else {
        std::io::IsTerminal::is_terminal(&std::io::stdout())
    };
    let text = if terminal {
        styled.ansi().to_string()
    } else {
        styled.to_string()
    };
    let written = if e.use_stderr() {
        write!(std::io::stderr(), "{text}").and_then(|()| std::io::stderr().flush())
    } else {
        write!(std::io::stdout(), "{text}").and_then(|()| std::io::stdout().flush())
    };
    match written {
        Err(w) if w.kind() == std::io::ErrorKind::BrokenPipe => {
            std::process::ExitCode::from(exit::BROKEN_PIPE)
        }
        _ => std::process::ExitCode::from(e.exit_code().clamp(0, 255) as u8),
    }
}

/// A flag parser accepting a number in `lo ..= hi` (in `unit`; NaN is never in range): clap
/// then refuses any other value before the command runs, naming the flag and the range (exit
/// status 2).
pub fn range<T>(lo: T, hi: T, unit: &'static str) -> impl Fn(&str) -> Result<T, String> + Clone
where
    T: std::str::FromStr + PartialOrd + std::fmt::Display + Copy,
{
    move |s: &str| {
        let v: T = s
            .trim()
            .parse()
            .map_err(|_| format!("{s:?} is not allowed: a number in {lo} ..= {hi} {unit}"))?;
        if (lo..=hi).contains(&v) {
            Ok(v)
        } else {
            Err(format!(
                "{v} is outside the allowed range {lo} ..= {hi} {unit}"
            ))
        }
    }
}

/// Prints `value` as pretty JSON on stdout.
pub fn print_json<T: serde::Serialize>(value: &T) -> Result<(), Error> {
    let text =
        serde_json::to_string_pretty(value).map_err(|e| Error::serialize("JSON output", e))?;
    crate::say!("{text}");
    Ok(())
}
