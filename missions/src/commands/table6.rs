//! `uatv table6`: the paper's Table 6 beside the analytic model.

use clap::Args;
use serde::Serialize;

use super::{SoilArgs, print_json};
use crate::calibration::Targets;
use crate::error::Error;
use crate::table6::{self, Table6};

/// Flags of `uatv table6`.
#[derive(Debug, Args)]
pub struct Table6Args {
    #[command(flatten)]
    soil: SoilArgs,
    /// Print JSON `{"paper": M, "model": M, "sim": M}`.
    #[arg(long)]
    json: bool,
    /// Recordings of the five simulated runs (`FILE.<vehicle>-<mission>.rrd`).
    #[command(flatten)]
    record: super::record_args::RecordArgs,
}

#[derive(Debug, Serialize)]
struct Table6Report {
    paper: Table6,
    model: Table6,
    /// From the simulated drawbar-pull and grade-climb missions.
    sim: Table6,
    /// What the simulated runs warn of: their `sim` figures are then not the model's case.
    warnings: Vec<String>,
}

/// Runs `uatv table6`.
pub fn run(args: &Table6Args) -> Result<(), Error> {
    let cal = args.soil.resolve()?;
    let record = args.record.recordings();
    let sim = crate::mission::table6::simulated(&cal, &record)?;
    super::record_args::print_written(&sim.recordings)?;
    super::record_args::print_live(&record)?;
    let report = Table6Report {
        paper: Targets::builtin()?.paper,
        model: table6::model(&cal)?,
        sim: sim.table,
        warnings: sim.warnings,
    };
    if args.json {
        return print_json(&report);
    }
    crate::say!(
        "Table 6 on {} (slip {:.3}, grouser base d {:.1} mm, W 10 kN per track)",
        cal.soil.name(),
        cal.operating_slip,
        cal.grouser_base_m * 1e3
    );
    compare(("paper", &report.paper), ("model", &report.model), true)?;
    compare(("model", &report.model), ("sim", &report.sim), false)?;
    for w in &report.warnings {
        crate::say!("  warning: {w}");
    }
    Ok(())
}

/// Prints table `b` beside table `a`: each metric with its relative error, then the variation
/// column with the difference in percentage points. The paper gives pressure directly, so its
/// rows appear only when `with_pressure`.
fn compare(
    (name_a, a): (&str, &Table6),
    (name_b, b): (&str, &Table6),
    with_pressure: bool,
) -> Result<(), Error> {
    crate::say!(
        "  {:<34} {name_a:>10} {name_b:>10} {:>8}",
        "metric",
        "error"
    );
    let mut rows = Vec::new();
    if with_pressure {
        rows.push((
            "ground pressure pre / Pa",
            a.ground_pressure_pa.pre,
            b.ground_pressure_pa.pre,
        ));
        rows.push((
            "ground pressure post / Pa",
            a.ground_pressure_pa.post,
            b.ground_pressure_pa.post,
        ));
    }
    rows.extend([
        (
            "drawbar pull pre / N",
            a.drawbar_pull_n.pre,
            b.drawbar_pull_n.pre,
        ),
        (
            "drawbar pull mid / N",
            a.drawbar_pull_n.mid,
            b.drawbar_pull_n.mid,
        ),
        (
            "drawbar pull post / N",
            a.drawbar_pull_n.post,
            b.drawbar_pull_n.post,
        ),
        (
            "max gradability pre / deg",
            a.max_gradability_deg.pre,
            b.max_gradability_deg.pre,
        ),
        (
            "max gradability post / deg",
            a.max_gradability_deg.post,
            b.max_gradability_deg.post,
        ),
    ]);
    for (name, x, y) in rows {
        crate::say!(
            "  {name:<34} {x:>10.2} {y:>10.2} {:>+7.2}%",
            (y / x - 1.0) * 100.0
        );
    }
    let (da, db) = (a.deltas(), b.deltas());
    crate::say!(
        "  {:<34} {name_a:>10} {name_b:>10} {:>8}",
        "variation / %",
        "diff/pp"
    );
    let mut deltas = Vec::new();
    if with_pressure {
        deltas.push((
            "ground pressure pre→post",
            da.ground_pressure_pre_post,
            db.ground_pressure_pre_post,
        ));
    }
    deltas.extend([
        (
            "drawbar pull pre→post",
            da.drawbar_pull_pre_post,
            db.drawbar_pull_pre_post,
        ),
        (
            "drawbar pull mid→post",
            da.drawbar_pull_mid_post,
            db.drawbar_pull_mid_post,
        ),
        (
            "max gradability pre→post",
            da.gradability_pre_post,
            db.gradability_pre_post,
        ),
    ]);
    for (name, x, y) in deltas {
        crate::say!("  {name:<34} {x:>+10.2} {y:>+10.2} {:>+8.2}", y - x);
    }
    Ok(())
}
