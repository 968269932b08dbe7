//! `uatv bench [--json]`: real-time factor of the simulated missions on this machine, also
//! with the beach tow streamed live (to a `rerun --serve-grpc` the bench starts, when `rerun`
//! is on the PATH, and to the Foxglove server with the bench's own client).

use std::os::unix::process::CommandExt;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use clap::Args;
use recording::RerunLive;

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

/// A `rerun --serve-grpc` process in a process group of its own (`rerun` on the PATH may be a
/// Python launcher whose child is the server), ended with its group when dropped.
struct RerunServer(Child);

impl Drop for RerunServer {
    fn drop(&mut self) {
        // Ours to end: the group this command started.
        let group = format!("-{}", self.0.id());
        let _ = Command::new("kill").args(["-TERM", "--", &group]).status();
        let _ = self.0.wait();
    }
}

/// Starts `rerun --serve-grpc` on a free port and waits until it listens; `None` (with a note)
/// when `rerun` is not on the PATH or does not start.
fn rerun_server() -> Option<(RerunServer, u16)> {
    let port = bench::free_port().ok()?;
    let child = Command::new("rerun")
        .args([
            "--serve-grpc",
            "--bind",
            "127.0.0.1",
            "--port",
            &port.to_string(),
        ])
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .process_group(0)
        .spawn();
    let Ok(child) = child else {
        eprintln!(
            "bench: no `rerun` on the PATH, so no live Rerun figure (pip install rerun-sdk==0.36.3)"
        );
        return None;
    };
    let server = RerunServer(child);
    let start = Instant::now();
    while std::net::TcpStream::connect(("127.0.0.1", port)).is_err() {
        if start.elapsed() > Duration::from_secs(20) {
            eprintln!(
                "bench: `rerun --serve-grpc` did not listen within 20 s; no live Rerun figure"
            );
            return None;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    Some((server, port))
}

/// Runs `uatv bench`.
pub fn run(args: &BenchArgs) -> Result<(), Error> {
    let cal = args.soil.resolve()?;
    let (drawbar, grade) = table6::shipped()?;
    let beach = crate::mission::spec::default_beach_tow()?;
    let server = rerun_server();
    let mut live = Vec::new();
    if let Some((_, port)) = &server {
        let url = RerunLive::connect(&port.to_string()).map_err(Error::Usage)?;
        live.push(("rerun-grpc", bench::LiveSink::Rerun(url)));
    }
    live.push(("foxglove-ws", bench::LiveSink::Foxglove));
    let b = bench::run(&drawbar, &grade, &beach, &cal, &live)?;
    drop(server);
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
    for (k, v) in &b.rtf_beach_tow_live {
        let m = b.live_messages.get(k).copied().unwrap_or_default();
        crate::say!(
            "  beach-tow      {v:>8.0}× streamed live to {k}, headless otherwise ({:.0} % of headless; {} messages sent, {} dropped{})",
            100.0 * v / beach,
            m.sent,
            m.dropped,
            if m.received > 0 {
                format!(", {} received by the client", m.received)
            } else {
                String::new()
            }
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
    crate::say!(
        "  the same with the whole lane free (no sand held): {:.1} s per simulated second",
        b.dem_patch_all_free_wall_s_per_sim_s
    );
    Ok(())
}
