//! `uatv calibrate`: fit the soil to Table 6 (or, with `--joint`, to Table 6 and the DEM shoe
//! drags at once) and write the soil and calibration files.

use std::path::PathBuf;

use clap::builder::PossibleValue;
use clap::{Args, ValueEnum};

use super::print_json;
use crate::calibration::{CalibrationFile, Targets};
use crate::error::Error;
use crate::fit::{self, Joint, Objective, PARAMETERS};
use crate::output::write_file;
use crate::shoe_targets::ShoeTargets;

impl ValueEnum for Objective {
    fn value_variants<'a>() -> &'a [Self] {
        &[Objective::LeastSquares, Objective::Minimax]
    }

    fn to_possible_value(&self) -> Option<PossibleValue> {
        Some(match self {
            Objective::LeastSquares => PossibleValue::new("least-squares").help("Σ r²"),
            Objective::Minimax => PossibleValue::new("minimax")
                .help("max |r|, started from the least-squares optimum"),
        })
    }
}

/// Flags of `uatv calibrate`.
#[derive(Debug, Args)]
pub struct CalibrateArgs {
    /// Target file; default: the built-in `assets/calibration/table6-targets.toml`.
    #[arg(long)]
    targets: Option<PathBuf>,
    /// Number of Nelder–Mead starting points (Halton sequence).
    #[arg(long, default_value_t = 48)]
    starts: usize,
    /// Fit one sand and one grouser base to Table 6 and the DEM shoe drags together
    /// (`--shoe-rows`), each drag's thrust within the target file's `shoe_thrust_rel`.
    #[arg(long)]
    joint: bool,
    /// DEM shoe drags for `--joint`: the JSON of `uatv soil-bin --dem --table2 --plate-mm L
    /// --json`; default: the built-in `assets/calibration/dem-shoe-table2.json`.
    #[arg(long, requires = "joint")]
    shoe_rows: Option<PathBuf>,
    /// Where to write the fitted soil (a new file unless `--replace`); default:
    /// `out/calibrate/beach-sand.toml`, or `joint-sand.toml` with `--joint`.
    #[arg(long)]
    soil_out: Option<PathBuf>,
    /// Where to write the calibration (grouser base, operating slip, fit summary; a new file
    /// unless `--replace`); default: `out/calibrate/beach-sand.calibration.toml`, or
    /// `joint-sand.calibration.toml` with `--joint`.
    #[arg(long)]
    calibration_out: Option<PathBuf>,
    /// Replace existing output files (such as the shipped `assets/soils/beach-sand.toml`),
    /// and only with a fit that meets every tolerance.
    #[arg(long)]
    replace: bool,
    /// What to minimise over the tolerance-normalised residuals.
    #[arg(long, value_enum, default_value = "minimax")]
    objective: Objective,
    /// Fit and report only; write nothing.
    #[arg(long)]
    dry_run: bool,
    /// Print the fit as JSON.
    #[arg(long)]
    json: bool,
}

/// Runs `uatv calibrate`.
pub fn run(args: &CalibrateArgs) -> Result<(), Error> {
    let targets = match &args.targets {
        Some(p) => Targets::load(p)?,
        None => Targets::builtin()?,
    };
    let shoes = match (&args.shoe_rows, args.joint) {
        (Some(p), _) => Some(ShoeTargets::load(p)?),
        (None, true) => Some(ShoeTargets::builtin()?),
        (None, false) => None,
    };
    let joint = shoes.as_ref().map(|shoes| Joint {
        shoes,
        tolerance_rel: targets.tolerance.shoe_thrust_rel,
    });
    let stem = if args.joint {
        "joint-sand"
    } else {
        "beach-sand"
    };
    let soil_out = args
        .soil_out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("out/calibrate/{stem}.toml")));
    let calibration_out = args
        .calibration_out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("out/calibrate/{stem}.calibration.toml")));
    let outputs = [
        ("--soil-out", soil_out.as_path()),
        ("--calibration-out", calibration_out.as_path()),
    ];
    if !args.dry_run {
        crate::output::check_distinct(&outputs)?;
        for (flag, path) in outputs {
            if path.exists() && !args.replace {
                return Err(Error::Usage(format!(
                    "{flag} {}: the file exists; give a new file, or --replace to overwrite it \
                     (only a fit within every tolerance replaces a file)",
                    path.display()
                )));
            }
            if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
                crate::output::prepare_dir(flag, dir)?;
            }
        }
    }
    let fit = fit::calibrate(&targets, joint, args.starts, args.objective)?;
    let replaces = outputs.iter().any(|(_, p)| p.exists());
    let refused = !args.dry_run && replaces && fit.max_normalised_residual > 1.0;
    if !args.dry_run && !refused {
        let header = match &shoes {
            None => "# Written by `uatv calibrate` (bounded least-squares fit to the paper's Table 6).\n\
                     # Do not edit by hand: change assets/calibration/table6-targets.toml and re-run.\n"
                .to_string(),
            Some(s) => format!(
                "# Written by `uatv calibrate --joint` (one sand and one grouser base fitted to the\n\
                 # paper's Table 6 and to {}).\n\
                 # Do not edit by hand: change the targets or the drags and re-run.\n",
                s.provenance
            ),
        };
        let soil_text =
            toml::to_string(&fit.soil).map_err(|e| Error::serialize("fitted soil", e))?;
        let soil_name = fit.soil.name.clone();
        let cal = CalibrationFile {
            soil: soil_name,
            grouser_base_m: fit.grouser_base_m,
            operating_slip: fit.operating_slip,
            fit: Some(fit.summary()),
        };
        let cal_text = toml::to_string(&cal).map_err(|e| Error::serialize("calibration", e))?;
        write_file(&soil_out, &format!("{header}{soil_text}"))?;
        write_file(&calibration_out, &format!("{header}{cal_text}"))?;
    }
    let refusal = || {
        Error::MissionFailed(format!(
            "the fit misses its tolerances (largest |residual|/tolerance {:.3} > 1): {} and {} \
             were not replaced",
            fit.max_normalised_residual,
            soil_out.display(),
            calibration_out.display()
        ))
    };
    if args.json {
        print_json(&fit)?;
        return if refused { Err(refusal()) } else { Ok(()) };
    }
    let values = fit.parameter_values();
    crate::say!(
        "calibration ({:?}) from {} starts: sum of squared normalised residuals {:.4}, largest |residual|/tolerance {:.3}",
        fit.objective,
        fit.starts,
        fit.cost,
        fit.max_normalised_residual
    );
    for (name, v) in PARAMETERS.iter().zip(values) {
        let flag = if fit.at_bounds.iter().any(|b| b == name) {
            "  (at bound)"
        } else {
            ""
        };
        crate::say!("  {name:<20} {v:>14.6}{flag}");
    }
    crate::say!("  residual                            value   /tolerance");
    for (name, r) in &fit.residuals {
        let n = fit.normalised_residuals[name];
        let ok = if n.abs() <= 1.0 { "ok" } else { "MISSES" };
        crate::say!("  {name:<30} {r:>+10.3} {n:>+10.3}  {ok}");
    }
    if !fit.shoe_rows.is_empty() {
        crate::say!("  DEM drag                         DEM N  analytic N");
        for r in &fit.shoe_rows {
            crate::say!(
                "  {:<30} {:>8.1} {:>10.1}",
                r.name,
                r.dem_thrust_n,
                r.analytic_thrust_n
            );
        }
    }
    if refused {
        return Err(refusal());
    }
    if !args.dry_run {
        crate::say!(
            "wrote {} and {}; to make them built in, write them over \
             assets/soils/{stem}.toml and assets/calibration/{stem}.toml (--replace) \
             and rebuild",
            soil_out.display(),
            calibration_out.display()
        );
    }
    Ok(())
}
