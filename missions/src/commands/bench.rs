//! `uatv bench [--json]`: real-time factor of the simulated missions on this machine.

use clap::Args;

use super::{SoilArgs, print_json};
use crate::error::Error;
use crate::mission::{bench, table6};

/// Flags of `uatv bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    #[command(flatten)]
    soil: SoilArgs,
    /// Print JSON `{"rtf": {"drawbar-pull": x, "grade-climb": x, "beach-tow": x}, ...}`.
    #[arg(long)]
    json: bool,
}

/// Runs `uatv bench`.
pub fn run(args: &BenchArgs) -> Result<(), Error> {
    let cal = args.soil.resolve()?;
    let (drawbar, grade) = table6::shipped()?;
    let beach = crate::mission::spec::default_beach_tow()?;
    let b = bench::run(&drawbar, &grade, &beach, &cal)?;
    if args.json {
        return print_json(&b);
    }
    crate::say!(
        "real-time factor, headless, one thread (dt {} s, {} solver iterations, {} stations/track):",
        b.dt_s,
        b.solver_iterations,
        b.stations
    );
    for (k, v) in &b.rtf {
        crate::say!("  {k:<14} {v:>8.0}×");
    }
    for (k, v) in &b.rtf_recording {
        let off = b.rtf.get(k).copied().unwrap_or(f64::NAN);
        crate::say!(
            "  {k:<14} {v:>8.0}× with .rrd and .mcap on ({:.0} % of headless)",
            100.0 * v / off
        );
    }
    let beach = b.rtf.get("beach-tow").copied().unwrap_or(f64::NAN);
    for (k, v) in &b.rtf_beach_tow_one_recording {
        crate::say!(
            "  beach-tow      {v:>8.0}× with only .{k} on ({:.0} % of headless)",
            100.0 * v / beach
        );
    }
    for (k, v) in &b.recording_bytes_per_sim_minute {
        crate::say!("  .{k} size: {:.1} MB per simulated minute", v / 1e6);
    }
    crate::say!("  drawbar-pull step: {:.1} µs", b.step_us);
    crate::say!("  drawbar-pull against stations per track:");
    for p in &b.rtf_drawbar_pull_by_stations {
        crate::say!("    {:>4} stations {:>8.0}×", p[0], p[1]);
    }
    crate::say!("DEM, full contact model, all cores:");
    for [n, rate] in &b.dem_particle_steps_per_s_by_particles {
        crate::say!("  {n:>8} particles {:>8.2} M particle-steps/s", rate / 1e6);
    }
    crate::say!(
        "  post track on a DEM patch of 15 mm particles ({} particles): {:.1} s of wall clock per simulated second",
        b.dem_patch_particles,
        b.dem_patch_wall_s_per_sim_s
    );
    Ok(())
}
