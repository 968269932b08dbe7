//! `uatv dp-curve`: drawbar pull against slip for the Table 6 designs.

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::Args;
use terrain::performance::{self, Operating};
use vehicle_models::TRACK_WEIGHT_N;
use vehicle_models::designs::TABLE6;

use super::SoilArgs;
use crate::error::Error;
use crate::output::{create_dir, write_file};
use crate::plot::{self, Chart, Series};

/// Flags of `uatv dp-curve`.
#[derive(Debug, Args)]
pub struct DpCurveArgs {
    #[command(flatten)]
    soil: SoilArgs,
    /// Output folder for dp-slip.csv, dp-slip.png and dp-slip.svg.
    #[arg(long, default_value = "out/dp-curve")]
    out: PathBuf,
    /// Number of slip steps between 0 and 1.
    #[arg(long, default_value_t = 100, value_parser = super::range(2_usize, 100_000, ""))]
    steps: usize,
}

/// Runs `uatv dp-curve`.
pub fn run(args: &DpCurveArgs) -> Result<(), Error> {
    let cal = args.soil.resolve()?;
    crate::output::prepare_dir("--out", &args.out)?;
    let geometries = TABLE6
        .iter()
        .map(|d| d.geometry(cal.grouser_base_m))
        .collect::<Result<Vec<_>, _>>()?;
    let slips: Vec<f64> = (0..=args.steps)
        .map(|k| k as f64 / args.steps as f64)
        .collect();
    let mut series: Vec<Series> = TABLE6
        .iter()
        .map(|d| Series {
            name: d.name.to_string(),
            points: Vec::with_capacity(slips.len()),
        })
        .collect();
    let mut csv = String::from("slip,pre_dp_n,mid_dp_n,post_dp_n\n");
    for &i in &slips {
        let op = Operating::new(TRACK_WEIGHT_N, i, 0.0)?;
        let _ = write!(csv, "{i}");
        for (g, s) in geometries.iter().zip(&mut series) {
            let dp = performance::drawbar_pull(&cal.soil, g, &op);
            s.points.push((i, dp));
            let _ = write!(csv, ",{dp}");
        }
        csv.push('\n');
    }
    create_dir(&args.out)?;
    write_file(&args.out.join("dp-slip.csv"), &csv)?;
    let chart = Chart {
        title: format!(
            "Drawbar pull vs slip, one track, W = 10 kN, {}",
            cal.soil.name()
        ),
        x_label: "slip i".into(),
        y_label: "drawbar pull / N".into(),
        series,
    };
    for ext in ["png", "svg"] {
        plot::write(&args.out.join(format!("dp-slip.{ext}")), &chart)?;
    }
    crate::say!(
        "wrote dp-slip.csv, dp-slip.png, dp-slip.svg to {}",
        args.out.display()
    );
    Ok(())
}
