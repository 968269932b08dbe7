//! Real-time factor of the missions, headless on one core.

use std::collections::BTreeMap;
use std::time::Instant;

use serde::Serialize;
use sim::rigs::{Setup, climb_point, drawbar_point};
use sim::{Discard, TrackSoils};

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
    /// the fill excluded), s/s.
    pub dem_patch_wall_s_per_sim_s: f64,
    /// Particles of that patch at the end of the run.
    pub dem_patch_particles: usize,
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
    Ok(beach_tow_timed(mission, vehicle, cal, repeats, [false; 2])?.0)
}

/// [`beach_tow_rtf`], with the `.rrd` and the `.mcap` recording on as `record` says (to
/// temporary files, deleted after); also returns the file sizes per simulated minute, bytes
/// (.rrd, .mcap; 0 for a file not written).
fn beach_tow_timed(
    mission: &MissionFile,
    vehicle: &str,
    cal: &Calibration,
    repeats: usize,
    record: [bool; 2],
) -> Result<(f64, [f64; 2]), Error> {
    let mut best: f64 = 0.0;
    let mut sizes = [0.0; 2];
    let dir = std::env::temp_dir().join(format!("uatv-bench-{}", std::process::id()));
    let args = crate::record::Recordings {
        rrd: record[0].then(|| dir.join("bench.rrd")),
        mcap: record[1].then(|| dir.join("bench.mcap")),
    };
    for _ in 0..repeats.max(1) {
        let v = super::vehicle(vehicle)?;
        let mut sink = args.open(None, &v, "bench")?;
        let t = Instant::now();
        let out = super::runner::run_observed(mission, v, cal, &crate::progress::Silent, &mut sink);
        sink.finish().map_err(Error::Recording)?;
        let wall = t.elapsed().as_secs_f64();
        let out = out?;
        if let Some(source) = out.error {
            return Err(Error::Run {
                run: format!("benchmark beach tow of {vehicle}"),
                source,
            });
        }
        let simulated = out.traces[0].samples.last().map_or(0.0, |s| s.time_s);
        best = best.max(simulated / wall);
        for (size, path) in sizes.iter_mut().zip([&args.rrd, &args.mcap]) {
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
    Ok((best, sizes))
}

/// Times the shipped missions' runs (post vehicle) for [`RUN_S`] of simulated time each, and
/// the whole shipped beach tow.
pub fn run(
    drawbar: &MissionFile,
    grade: &MissionFile,
    beach: &MissionFile,
    cal: &Calibration,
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
    let (recorded, sizes) = beach_tow_timed(beach, "post", cal, REPEATS, [true; 2])?;
    let rtf_recording = BTreeMap::from([("beach-tow".to_string(), recorded)]);
    let mut rtf_beach_tow_one_recording = BTreeMap::new();
    for (name, record) in [("rrd", [true, false]), ("mcap", [false, true])] {
        let rtf = beach_tow_timed(beach, "post", cal, REPEATS, record)?.0;
        rtf_beach_tow_one_recording.insert(name.to_string(), rtf);
    }
    let dem = DEM_BEDS
        .iter()
        .map(|&n| terrain::dem::rigs::bench::measure(n, (DEM_PARTICLE_STEPS / n).max(200), REPEATS))
        .collect::<Result<Vec<_>, _>>()?;
    let patch = terrain::dem::rigs::bench::patch_cost(PATCH_SCALE, PATCH_TRAVEL_S)?;
    Ok(Bench {
        rtf,
        rtf_recording,
        rtf_beach_tow_one_recording,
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
        dem_patch_particles: patch.particles.1,
    })
}
