//! Real-time factor of the missions, headless on one core.

use std::collections::BTreeMap;
use std::path::Path;
use std::time::Instant;

use serde::Serialize;
use sim::rigs::{Setup, climb_point, drawbar_point};
use sim::{Discard, TrackSoils};
use terrain::dem::rigs::patch::LaneSize;

use super::spec::MissionFile;
use crate::calibration::Calibration;
use crate::error::Error;

/// Simulated seconds per benchmark run.
pub const RUN_S: f64 = 10.0;

/// What `uatv bench --json` prints.
#[derive(Debug, Clone, Serialize)]
pub struct Bench {
    /// Simulated time / wall time per mission, headless, one thread (`beach-tow`: the whole
    /// shipped mission, 20-segment pipeline, post vehicle).
    pub rtf: BTreeMap<String, f64>,
    /// The same with both recordings on (`--rrd` and `--mcap`, default rates); the simulation
    /// runs on one thread, the recorders' writers on their own threads.
    pub rtf_recording: BTreeMap<String, f64>,
    /// The beach tow with one recording on (`rrd` or `mcap`).
    pub rtf_beach_tow_one_recording: BTreeMap<String, f64>,
    /// The beach tow streamed live and headless otherwise, with a real client at the other
    /// end: `rerun-grpc` (to a `rerun --serve-grpc` process), `foxglove-ws` (the WebSocket
    /// server with a Foxglove WebSocket client subscribed to every channel).
    pub rtf_beach_tow_live: BTreeMap<String, f64>,
    /// What each live stream of the fastest run delivered: messages sent, dropped, and for
    /// Foxglove those its client received.
    pub live_messages: BTreeMap<String, LiveCounts>,
    /// Recording file sizes per simulated minute of the beach tow, bytes (`rrd`, `mcap`).
    pub recording_bytes_per_sim_minute: BTreeMap<String, f64>,
    /// Drawbar-pull real-time factor against contact stations per track, [[stations, rtf], ...].
    pub rtf_drawbar_pull_by_stations: Vec<[f64; 2]>,
    /// Wall time per step of the drawbar-pull run, µs.
    pub step_us: f64,
    /// Fixed step, s.
    pub dt_s: f64,
    /// Rapier solver iterations.
    pub solver_iterations: usize,
    /// Stations per track in the `rtf` figures.
    pub stations: usize,
    /// DEM throughput with the full contact model on all cores, particle-steps/s
    /// (`terrain::dem::rigs::bench::measure` on a settled bed of [`DEM_PARTICLES`] particles, the
    /// fastest of [`REPEATS`] runs).
    pub dem_particle_steps_per_s: f64,
    /// DEM throughput against bed size, [[particles, particle-steps/s], ...] (beds of about
    /// [`DEM_BEDS`] particles; the first is `dem_particle_steps_per_s`).
    pub dem_particle_steps_per_s_by_particles: Vec<[f64; 2]>,
    /// Wall time per simulated second of the post track on a DEM patch of 15 mm particles
    /// (`terrain::dem::rigs::bench::patch_cost` at [`PATCH_SCALE`], [`PATCH_TRAVEL_S`] of travel,
    /// the fill excluded; the far field held still, as by default), s/s.
    pub dem_patch_wall_s_per_sim_s: f64,
    /// The same with the whole lane free (`free_m` = 100 m: no sand held), s/s.
    pub dem_patch_all_free_wall_s_per_sim_s: f64,
    /// Particles of that patch at the end of the run.
    pub dem_patch_particles: usize,
}

/// Messages of a live stream in one bench run.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct LiveCounts {
    /// Handed to the client library.
    pub sent: u64,
    /// Dropped on the way (queue full, client gone).
    pub dropped: u64,
    /// Received by the bench's own client (Foxglove only; 0 for Rerun).
    pub received: u64,
}

/// A live sink the bench streams the beach tow to.
#[derive(Debug, Clone)]
pub enum LiveSink {
    /// A running Rerun viewer or `rerun --serve-grpc`.
    Rerun(recording::RerunLive),
    /// The Foxglove server, with the bench's client connected.
    Foxglove,
}

/// Particle scale of the patch cost (× Table 1's 3 mm: 15 mm particles).
pub const PATCH_SCALE: f64 = 5.0;

/// Travel timed in the patch cost, simulated s.
pub const PATCH_TRAVEL_S: f64 = 0.3;

/// Particles in the headline DEM throughput measurement (its bed fills in a few seconds,
/// untimed).
pub const DEM_PARTICLES: usize = 2000;

/// Bed sizes of the DEM growth measurement, particles (the largest fills in about ten seconds).
pub const DEM_BEDS: [usize; 3] = [DEM_PARTICLES, 8000, 32000];

/// DEM particle-steps timed per bed and repeat (steps = this / particles, at least 200).
const DEM_PARTICLE_STEPS: usize = 2_000_000;

/// Repetitions of each timing; the fastest counts (the machine may be shared).
const REPEATS: usize = 3;

/// Best wall time of [`REPEATS`] runs of `f`, s (includes the 0.75 s settling, which is not
/// counted as simulated time, so the factors are slightly conservative).
fn timed(f: impl Fn() -> Result<(), sim::SimError>) -> Result<f64, Error> {
    let mut best = f64::INFINITY;
    for _ in 0..REPEATS {
        let t = Instant::now();
        f().map_err(|source| Error::Run {
            run: "benchmark run".into(),
            source,
        })?;
        best = best.min(t.elapsed().as_secs_f64());
    }
    Ok(best)
}

/// Real-time factor of a whole beach-tow mission on `vehicle`, headless: simulated time to
/// the mission's end over wall time (the best of [`REPEATS`]; the 0.75 s settling is not
/// counted as simulated time). Fails if the run diverges.
pub fn beach_tow_rtf(
    mission: &MissionFile,
    vehicle: &str,
    cal: &Calibration,
    repeats: usize,
) -> Result<f64, Error> {
    Ok(beach_tow_timed(mission, vehicle, cal, repeats, [false; 2], None)?.0)
}

/// A free local port (the OS's pick; free again when this returns).
pub fn free_port() -> Result<u16, Error> {
    let l = std::net::TcpListener::bind("127.0.0.1:0")
        .map_err(|e| Error::io(Path::new("127.0.0.1:0"), e))?;
    l.local_addr()
        .map(|a| a.port())
        .map_err(|e| Error::io(Path::new("127.0.0.1:0"), e))
}

/// The bench's Foxglove client on `address`: connects as soon as the server is up, subscribes
/// to everything and counts the messages until the server closes.
fn foxglove_client(address: String) -> std::thread::JoinHandle<Result<u64, String>> {
    std::thread::spawn(move || {
        let url = format!("ws://{address}");
        let mut c = recording::foxglove_client::FoxgloveClient::connect(
            &url,
            std::time::Duration::from_secs(30),
        )?;
        c.subscribe_all()?;
        let mut n = 0;
        while c.receive()?.is_some() {
            n += 1;
        }
        Ok(n)
    })
}

/// The result of timed beach tows: the best real-time factor, the file sizes per simulated
/// minute, bytes (.rrd, .mcap; 0 for a file not written), and the live stream's messages in the
/// fastest run.
type Timed = (f64, [f64; 2], LiveCounts);

/// [`beach_tow_rtf`], with the `.rrd` and the `.mcap` recording on as `record` says (to
/// temporary files, deleted after) and streaming to `live`.
fn beach_tow_timed(
    mission: &MissionFile,
    vehicle: &str,
    cal: &Calibration,
    repeats: usize,
    record: [bool; 2],
    live: Option<&LiveSink>,
) -> Result<Timed, Error> {
    let mut best: f64 = 0.0;
    let mut sizes = [0.0; 2];
    let mut counts = LiveCounts::default();
    let dir = std::env::temp_dir().join(format!("uatv-bench-{}", std::process::id()));
    let mut args = crate::record::Recordings {
        asked: recording::Targets {
            rerun_live: match live {
                Some(LiveSink::Rerun(r)) => Some(r.clone()),
                _ => None,
            },
            ..recording::Targets::files(
                record[0].then(|| dir.join("bench.rrd")).as_deref(),
                record[1].then(|| dir.join("bench.mcap")).as_deref(),
            )
        },
    };
    for _ in 0..repeats.max(1) {
        let client = match live {
            Some(LiveSink::Foxglove) => {
                let address = format!("127.0.0.1:{}", free_port()?);
                args.asked.foxglove = Some(address.clone());
                Some(foxglove_client(address))
            }
            _ => None,
        };
        let v = super::vehicle(vehicle)?;
        let mut sink = args.open(None, &v, "bench")?;
        let t = Instant::now();
        let out = super::runner::run_observed(mission, v, cal, &crate::progress::Silent, &mut sink);
        sink.finish().map_err(Error::Recording)?;
        let wall = t.elapsed().as_secs_f64();
        let received = match client.map(|c| c.join()) {
            Some(Ok(Ok(n))) => n,
            Some(Ok(Err(why))) => {
                return Err(Error::NoFigure(format!("bench Foxglove client: {why}")));
            }
            Some(Err(_)) => return Err(Error::NoFigure("bench Foxglove client panicked".into())),
            None => 0,
        };
        let report = args.asked.log.take().pop();
        let out = out?;
        if let Some(source) = out.error {
            return Err(Error::Run {
                run: format!("benchmark beach tow of {vehicle}"),
                source,
            });
        }
        let simulated = out.traces[0].samples.last().map_or(0.0, |s| s.time_s);
        if simulated / wall > best {
            counts = report.map_or(LiveCounts::default(), |r| LiveCounts {
                sent: r.sent,
                dropped: r.dropped,
                received,
            });
        }
        best = best.max(simulated / wall);
        for (size, path) in sizes.iter_mut().zip([&args.asked.rrd, &args.asked.mcap]) {
            if let Some(p) = path {
                let bytes = std::fs::metadata(p).map_err(|e| Error::io(p, e))?.len();
                *size = bytes as f64 / (simulated / 60.0);
            }
        }
    }
    if record.contains(&true) {
        // Best effort: a leftover temporary file is harmless.
        let _ = std::fs::remove_dir_all(&dir);
    }
    Ok((best, sizes, counts))
}

/// Times the shipped missions' runs (post vehicle) for [`RUN_S`] of simulated time each, and
/// the whole shipped beach tow.
/// Also streams the beach tow to each of `live`, named.
pub fn run(
    drawbar: &MissionFile,
    grade: &MissionFile,
    beach: &MissionFile,
    cal: &Calibration,
    live: &[(&str, LiveSink)],
) -> Result<Bench, Error> {
    let vehicle = super::vehicle("post")?;
    let setup = |m: &MissionFile, stations: usize| {
        let config = sim::SimConfig {
            stations,
            ..m.sim.config()
        };
        Setup::new(
            vehicle.clone(),
            cal.soil.clone(),
            cal.grouser_base_m,
            config,
        )
        .map_err(Error::from)
    };
    let d = drawbar.drawbar_pull()?;
    let g = grade.grade_climb()?;
    let stations = drawbar.sim.stations;
    let dp_rtf = |n: usize| -> Result<f64, Error> {
        let s = setup(drawbar, n)?;
        let wall = timed(|| {
            drawbar_point(
                &s,
                TrackSoils::analytic(),
                d.operating_slip,
                d.belt_speed_m_s,
                RUN_S - 1.0,
                1.0,
                &mut Discard,
            )
            .map(|_| ())
        })?;
        Ok(RUN_S / wall)
    };
    let s = setup(grade, grade.sim.stations)?;
    let slope = g.slopes_deg[g.slopes_deg.len() / 2];
    let grade_wall = timed(|| {
        climb_point(
            &s,
            TrackSoils::analytic(),
            slope,
            g.belt_speed_m_s,
            RUN_S - 1.0,
            1.0,
            &mut Discard,
        )
        .map(|_| ())
    })?;
    let dp = dp_rtf(stations)?;
    let mut by_stations = Vec::new();
    for n in [5, 10, 20, 40, 80] {
        by_stations.push([n as f64, dp_rtf(n)?]);
    }
    let mut rtf = BTreeMap::new();
    rtf.insert("drawbar-pull".to_string(), dp);
    rtf.insert("grade-climb".to_string(), RUN_S / grade_wall);
    rtf.insert(
        "beach-tow".to_string(),
        beach_tow_rtf(beach, "post", cal, REPEATS)?,
    );
    let (recorded, sizes, _) = beach_tow_timed(beach, "post", cal, REPEATS, [true; 2], None)?;
    let rtf_recording = BTreeMap::from([("beach-tow".to_string(), recorded)]);
    let mut rtf_beach_tow_one_recording = BTreeMap::new();
    for (name, record) in [("rrd", [true, false]), ("mcap", [false, true])] {
        let rtf = beach_tow_timed(beach, "post", cal, REPEATS, record, None)?.0;
        rtf_beach_tow_one_recording.insert(name.to_string(), rtf);
    }
    let mut rtf_beach_tow_live = BTreeMap::new();
    let mut live_messages = BTreeMap::new();
    for (name, sink) in live {
        let (rtf, _, counts) =
            beach_tow_timed(beach, "post", cal, REPEATS, [false; 2], Some(sink))?;
        rtf_beach_tow_live.insert(name.to_string(), rtf);
        live_messages.insert(name.to_string(), counts);
    }
    let dem = DEM_BEDS
        .iter()
        .map(|&n| terrain::dem::rigs::bench::measure(n, (DEM_PARTICLE_STEPS / n).max(200), REPEATS))
        .collect::<Result<Vec<_>, _>>()?;
    let patch_cost = |free_m| {
        let lane = LaneSize {
            free_m,
            ..LaneSize::default()
        };
        terrain::dem::rigs::bench::patch_cost(PATCH_SCALE, PATCH_TRAVEL_S, lane)
    };
    let patch = patch_cost(None)?;
    let all_free = patch_cost(Some(100.0))?;
    Ok(Bench {
        rtf,
        rtf_recording,
        rtf_beach_tow_one_recording,
        rtf_beach_tow_live,
        live_messages,
        recording_bytes_per_sim_minute: BTreeMap::from([
            ("rrd".to_string(), sizes[0]),
            ("mcap".to_string(), sizes[1]),
        ]),
        rtf_drawbar_pull_by_stations: by_stations,
        step_us: drawbar.sim.dt_s / dp * 1e6,
        dt_s: drawbar.sim.dt_s,
        solver_iterations: drawbar.sim.solver_iterations,
        stations,
        dem_particle_steps_per_s: dem[0].particle_steps_per_s,
        dem_particle_steps_per_s_by_particles: dem
            .iter()
            .map(|d| [d.particles as f64, d.particle_steps_per_s])
            .collect(),
        dem_patch_wall_s_per_sim_s: patch.wall_s_per_sim_s(),
        dem_patch_all_free_wall_s_per_sim_s: all_free.wall_s_per_sim_s(),
        dem_patch_particles: patch.particles.1,
    })
}
