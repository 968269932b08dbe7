//! `uatv table6`: the paper's Table 6 beside the analytic model.

use clap::Args;
use serde::Serialize;

use super::{SoilArgs, print_json};
use crate::calibration::Targets;
use crate::error::CliError;
use crate::table6::{self, Table6};

/// Flags of `uatv table6`.
#[derive(Debug, Args)]
pub struct Table6Args {
    #[command(flatten)]
    soil: SoilArgs,
    /// Print JSON `{"paper": M, "model": M, "sim": M}`.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Serialize)]
struct Table6Report {
    paper: Table6,
    model: Table6,
    /// From the simulated drawbar-pull and grade-climb missions.
    sim: Table6,
}

/// Runs `uatv table6`.
pub fn run(args: &Table6Args) -> Result<(), CliError> {
    let cal = args.soil.resolve()?;
    let report = Table6Report {
        paper: Targets::builtin()?.paper,
        model: table6::model(&cal)?,
        sim: crate::mission::table6::simulated(&cal)?,
    };
    if args.json {
        return print_json(&report);
    }
    let (p, m) = (&report.paper, &report.model);
    println!(
        "Table 6 on {} (slip {:.3}, grouser base d {:.1} mm, W 10 kN per track)",
        cal.soil.name(),
        cal.operating_slip,
        cal.grouser_base_m * 1e3
    );
    println!(
        "  {:<34} {:>10} {:>10} {:>8}",
        "metric", "paper", "model", "error"
    );
    let rows = [
        (
            "ground pressure pre / Pa",
            p.ground_pressure_pa.pre,
            m.ground_pressure_pa.pre,
        ),
        (
            "ground pressure post / Pa",
            p.ground_pressure_pa.post,
            m.ground_pressure_pa.post,
        ),
        (
            "drawbar pull pre / N",
            p.drawbar_pull_n.pre,
            m.drawbar_pull_n.pre,
        ),
        (
            "drawbar pull mid / N",
            p.drawbar_pull_n.mid,
            m.drawbar_pull_n.mid,
        ),
        (
            "drawbar pull post / N",
            p.drawbar_pull_n.post,
            m.drawbar_pull_n.post,
        ),
        (
            "max gradability pre / deg",
            p.max_gradability_deg.pre,
            m.max_gradability_deg.pre,
        ),
        (
            "max gradability post / deg",
            p.max_gradability_deg.post,
            m.max_gradability_deg.post,
        ),
    ];
    for (name, a, b) in rows {
        println!(
            "  {name:<34} {a:>10.2} {b:>10.2} {:>+7.2}%",
            (b / a - 1.0) * 100.0
        );
    }
    let (dp, dm) = (p.deltas(), m.deltas());
    println!(
        "  {:<34} {:>10} {:>10} {:>8}",
        "variation / %", "paper", "model", "diff/pp"
    );
    for (name, a, b) in [
        (
            "ground pressure pre→post",
            dp.ground_pressure_pre_post,
            dm.ground_pressure_pre_post,
        ),
        (
            "drawbar pull pre→post",
            dp.drawbar_pull_pre_post,
            dm.drawbar_pull_pre_post,
        ),
        (
            "drawbar pull mid→post",
            dp.drawbar_pull_mid_post,
            dm.drawbar_pull_mid_post,
        ),
        (
            "max gradability pre→post",
            dp.gradability_pre_post,
            dm.gradability_pre_post,
        ),
    ] {
        println!("  {name:<34} {a:>+10.2} {b:>+10.2} {:>+8.2}", b - a);
    }
    sim_rows(m, &report.sim);
    Ok(())
}

/// The simulated missions beside the model.
fn sim_rows(m: &Table6, s: &Table6) {
    println!(
        "  {:<34} {:>10} {:>10} {:>8}",
        "simulated missions", "model", "sim", "error"
    );
    let rows = [
        (
            "drawbar pull pre / N",
            m.drawbar_pull_n.pre,
            s.drawbar_pull_n.pre,
        ),
        (
            "drawbar pull mid / N",
            m.drawbar_pull_n.mid,
            s.drawbar_pull_n.mid,
        ),
        (
            "drawbar pull post / N",
            m.drawbar_pull_n.post,
            s.drawbar_pull_n.post,
        ),
        (
            "max gradability pre / deg",
            m.max_gradability_deg.pre,
            s.max_gradability_deg.pre,
        ),
        (
            "max gradability post / deg",
            m.max_gradability_deg.post,
            s.max_gradability_deg.post,
        ),
    ];
    for (name, a, b) in rows {
        println!(
            "  {name:<34} {a:>10.2} {b:>10.2} {:>+7.2}%",
            (b / a - 1.0) * 100.0
        );
    }
    let (dm, ds) = (m.deltas(), s.deltas());
    for (name, a, b) in [
        (
            "drawbar pull pre→post / %",
            dm.drawbar_pull_pre_post,
            ds.drawbar_pull_pre_post,
        ),
        (
            "drawbar pull mid→post / %",
            dm.drawbar_pull_mid_post,
            ds.drawbar_pull_mid_post,
        ),
        (
            "max gradability pre→post / %",
            dm.gradability_pre_post,
            ds.gradability_pre_post,
        ),
    ] {
        println!("  {name:<34} {a:>+10.2} {b:>+10.2} {:>+7.2}pp", b - a);
    }
}
