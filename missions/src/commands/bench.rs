//! `uatv bench [--json]`: real-time factor of the simulated missions on this machine.

use clap::Args;

use super::{SoilArgs, print_json};
use crate::error::CliError;
use crate::mission::{bench, table6};

/// Flags of `uatv bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    #[command(flatten)]
    soil: SoilArgs,
    /// Print JSON `{"rtf": {"drawbar-pull": x, "grade-climb": x}, ...}`.
    #[arg(long)]
    json: bool,
}

/// Runs `uatv bench`.
pub fn run(args: &BenchArgs) -> Result<(), CliError> {
    let cal = args.soil.resolve()?;
    let (drawbar, grade) = table6::shipped()?;
    let b = bench::run(&drawbar, &grade, &cal)?;
    if args.json {
        return print_json(&b);
    }
    println!(
        "real-time factor, headless, one thread (dt {} s, {} solver iterations, {} stations/track):",
        b.dt_s, b.solver_iterations, b.stations
    );
    for (k, v) in &b.rtf {
        println!("  {k:<14} {v:>8.0}×");
    }
    println!("  drawbar-pull step: {:.1} µs", b.step_us);
    println!("  drawbar-pull against stations per track:");
    for p in &b.rtf_drawbar_pull_by_stations {
        println!("    {:>4} stations {:>8.0}×", p[0], p[1]);
    }
    println!(
        "DEM, full contact model, all cores, {} particles: {:.2} M particle-steps/s",
        crate::mission::bench::DEM_PARTICLES,
        b.dem_particle_steps_per_s / 1e6
    );
    Ok(())
}
