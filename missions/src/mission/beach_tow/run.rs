//! The beach tow's run loop: set the vehicle afloat or aground at the start, hitch the
//! pipeline, then guide, step and watch until it arrives, stalls or runs out of time.

use std::path::Path;

use sim::pipeline::PipelineNumerics;
use sim::rigs::Setup;
use sim::soil::station::bodies_height_m;
use sim::water::{BoxHull, Water};
use sim::{Observer, Recorder, Sim, SimError, Tee};
use terrain::heightfield::Heightfield;

use super::dem_patch;
use super::guidance::{PathFollower, SkidSteer};
use super::schema::{BeachTowSection, PipelineSection};
use super::statistics::TowStatistics;
use crate::error::Error;
use crate::mission::results::{BeachTowResults, Header, Results, RunTrace};
use crate::mission::runner::{Outcome, TRACE_EVERY, toe_warning};
use crate::progress::Progress;

/// How the mission ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum End {
    /// Passed the last waypoint.
    Arrived,
    /// Slip above the stall limit for the stall time.
    Stalled,
    /// Reached the time limit.
    Timeout,
}

impl End {
    /// The results spelling.
    pub fn name(self) -> &'static str {
        match self {
            End::Arrived => "arrived",
            End::Stalled => "stalled",
            End::Timeout => "timeout",
        }
    }
}

/// What a beach-tow run needs besides the mission section.
pub struct RunOptions<'a> {
    /// The mission file (names it in errors).
    pub mission_path: &'a Path,
    /// The soil of every zone in place of the beach's (the mission's `soil` or `--soil`).
    pub soil: Option<&'a str>,
    /// Start (x, y), m, in place of the section's; the path is then the section's waypoints
    /// inland of it.
    pub start_m: Option<[f64; 2]>,
    /// Pipeline segments in place of the section's.
    pub segments: Option<usize>,
}

/// Steps between progress reports.
const PROGRESS_EVERY: usize = 100;

/// Runs the beach tow of `b` with the vehicle, track geometry and numerics of `setup` (the
/// soils are the beach's), feeding every step and mission event to `sink` as well.
pub fn run(
    setup: &Setup,
    b: &BeachTowSection,
    mut header: Header,
    progress: &dyn Progress,
    options: &RunOptions<'_>,
    sink: &mut dyn Observer,
) -> Result<Outcome, Error> {
    let beach = b.load_beach(options.mission_path, options.soil)?;
    header.soil = beach.spec().name.clone();
    let start = options.start_m.unwrap_or(b.start_m);
    let pipeline = PipelineSection {
        segments: options.segments.unwrap_or(b.pipeline.segments),
        ..b.pipeline
    };
    let vehicle = &setup.vehicle;
    let bed = Heightfield::from_beach(&beach, b.cell_m);
    let warnings = stiff_soils(
        setup,
        &beach,
        bodies_height_m(bed.max_abs_height_m(), vehicle),
    );
    let water = Water::sea(beach.water_level());
    let hull = BoxHull::new(b.hull_size_m);
    let mut sim = Sim::new(vehicle, setup.geometry, bed, 0.0, start, setup.config)
        .with_water(water, hull)
        .with_propulsor(b.propulsor());
    // Afloat where the water is deeper than the floating draft m/(ρ·L·B) (Archimedes, the
    // track modules carrying no buoyancy): lift the vehicle to that draft.
    let draft = vehicle.mass_kg() / (water.density_kg_m3 * b.hull_size_m[0] * b.hull_size_m[1]);
    let bottom =
        beach.height(start[0], start[1]) + vehicle.ground_depth_m() - 0.5 * b.hull_size_m[2];
    let lift = water.level_m - draft - bottom;
    if lift > 0.0 {
        sim.lift(lift);
    }
    let sim = sim
        .with_pipeline(pipeline.spec(), PipelineNumerics::default(), b.hitch_m)
        .map_err(|e| Error::field(options.mission_path, "beach_tow.pipeline", e))?;
    let (mut sim, patches) = match &b.dem_patch {
        Some(p) => {
            let stretch = p.stretch(options.mission_path, &beach)?;
            let idler = vehicle.sidecar.drivetrain.sprocket_radius_m;
            p.install(sim, stretch, idler)
        }
        None => (sim, Vec::new()),
    };
    sim.command_propulsor(1.0);
    let weight = vehicle.mass_kg() * terrain::GRAVITY;
    let dt = setup.config.dt_s;
    progress.start((b.time_limit_s / dt).ceil() as u64);
    let mut rec = Recorder::new(TRACE_EVERY);
    let mut error = sim.settle(0.5, 0.25).err();
    let mut out = Tee(&mut rec, sink);
    let mut stats = TowStatistics::new(b, &beach, sim.sample(), weight, dt);
    let x0 = sim.sample().position_m;
    // From another start (the capacity sweep) the path is the waypoints inland of it.
    let waypoints: Vec<[f64; 2]> = match options.start_m {
        Some(p) => b
            .waypoints_m
            .iter()
            .copied()
            .filter(|w| w[0] > p[0])
            .collect(),
        None => b.waypoints_m.clone(),
    };
    let mut path = PathFollower::new(start, &waypoints, b.lookahead_m);
    let steer = SkidSteer {
        belt_speed_m_s: b.belt_speed_m_s,
        heading_gain_m_s_rad: b.heading_gain_m_s_rad,
    };
    out.event(
        0.0,
        &format!(
            "start at x = {:.2} m, y = {:.2} m ({}, {}), pipeline {} m",
            x0[0],
            x0[1],
            stats.zone(),
            if stats.afloat() { "afloat" } else { "aground" },
            pipeline.spec().length_m()
        ),
    );
    let (mut end, mut steps) = (End::Timeout, 0usize);
    while error.is_none() && sim.time() < b.time_limit_s {
        let s = sim.sample();
        let g = path.update([s.position_m[0], s.position_m[1]]);
        if g.passed {
            end = End::Arrived;
            break;
        }
        stats.cross_track(g.cross_track_m);
        sim.command(steer.commands(g.heading_rad, s.yaw_rad));
        error = sim.step(&mut Tee(&mut stats, &mut out)).err();
        for (t, text) in stats.take_events() {
            out.event(t, &text);
        }
        steps += 1;
        if steps.is_multiple_of(PROGRESS_EVERY) {
            progress.advance(PROGRESS_EVERY as u64);
        }
        if stats.stalled_at().is_some() {
            end = End::Stalled;
            break;
        }
    }
    progress.finish();
    let s = sim.sample().clone();
    let t = sim.time();
    header.error = error.as_ref().map(ToString::to_string);
    let outcome = match &error {
        Some(SimError::Stopped { .. }) => "interrupted",
        Some(_) => "diverged",
        None => end.name(),
    };
    let why = match (&error, end) {
        (Some(e @ SimError::Stopped { .. }), _) => e.to_string(),
        (Some(e), _) => format!("diverged: {e}"),
        (None, End::Arrived) => format!("arrived at x = {:.2} m", s.position_m[0]),
        (None, End::Stalled) => format!(
            "stalled at x = {:.2} m ({}): mean slip above {} for {} s",
            s.position_m[0],
            stats.zone(),
            b.stall_slip,
            b.stall_s
        ),
        (None, End::Timeout) => format!(
            "timeout at x = {:.2} m after {} s",
            s.position_m[0], b.time_limit_s
        ),
    };
    out.event(t, &why);
    let dem_patch = dem_patch::visits(&patches);
    for v in &dem_patch {
        out.event(t, &visit_text(v));
    }
    let spec = pipeline.spec();
    let stalled_at = stats.stalled_at();
    let results = BeachTowResults {
        header,
        outcome: outcome.into(),
        time_s: t,
        distance_m: stats.distance_m(),
        final_x_m: s.position_m[0],
        final_y_m: s.position_m[1],
        max_cross_track_m: stats.max_cross_track_m(),
        pipeline_length_m: spec.length_m(),
        pipeline_friction_n: spec.friction * spec.mass_kg() * terrain::GRAVITY,
        hitch_tension_n: stats.tension(),
        energy_j: stats.energy_j(),
        slip: stats.slip(),
        sinkage_m: stats.sinkage_m(),
        stalled_at_x_m: stalled_at,
        stalled_zone: stalled_at.map(|x| stats.zone_at(x)),
        dem_patch,
        warnings,
    };
    Ok(Outcome {
        results: Results::BeachTow(results),
        traces: vec![RunTrace {
            label: 0.0,
            samples: rec.samples,
        }],
        error,
    })
}

/// The toe warning (`runner::toe_warning`) of each soil of `beach` too stiff for the step or
/// for the f32 pose of bodies up to `height_m` (m) from the origin, with the zones it lies in.
fn stiff_soils(setup: &Setup, beach: &terrain::beach::Beach, height_m: f64) -> Vec<String> {
    let zones = &beach.spec().zones;
    let mut out: Vec<(String, Vec<&str>, String)> = Vec::new();
    for (soil, zone) in beach.soils().iter().zip(zones) {
        if let Some(seen) = out.iter_mut().find(|(name, ..)| name == soil.name()) {
            seen.1.push(&zone.name);
        } else if let Some(w) = toe_warning(setup, soil, height_m) {
            out.push((soil.name().to_string(), vec![&zone.name], w));
        }
    }
    out.into_iter()
        .map(|(_, zones, w)| {
            let label = if zones.len() == 1 { "zone" } else { "zones" };
            format!("{label} {}: {w}", zones.join(", "))
        })
        .collect()
}

/// A visit to a patch in one line, for the events.
fn visit_text(v: &sim::soil::patch_stretch::PatchVisit) -> String {
    let exit = v
        .exit_x_m
        .map_or("still on it at the end".to_string(), |x| {
            format!("left at x = {x:.2} m")
        });
    format!(
        "DEM patch under {} (scale {}): entered at x = {:.2} m, {exit}; tractive {:.0} N, \
         sinkage {:.1} mm on the patch against {:.0} N, {:.1} mm analytic before; {} particles, \
         {:.1} s wall per simulated second",
        v.track,
        v.scale,
        v.entry_x_m,
        v.patch.tractive_n,
        v.patch.sinkage_m * 1e3,
        v.analytic_before.tractive_n,
        v.analytic_before.sinkage_m * 1e3,
        v.particles_max,
        v.wall_s_per_sim_s
    )
}
