//! One track of the drawbar-pull rig on a moving DEM sand patch (`sim::track_soil`), the
//! other three on the analytic station model.

use sim::experiment::{Setup, drawbar_point};
use sim::track_soil::dem_drawbar_point;
use sim::{Discard, Recorder};
use vehicle_models::{TRACKS, Track};

mod fixtures;

fn setup() -> Setup {
    fixtures::setup("post")
}

fn env(name: &str, default: f64) -> f64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// The comparison the patch is for, sized by `DEM_PATCH_SLIP`, `DEM_PATCH_SETTLE_S`,
/// `DEM_PATCH_MEASURE_S` and `DEM_PATCH_SCALE`; prints the patched and analytic tracks.
#[test]
#[ignore = "experiment, run explicitly (minutes)"]
fn patched_track_against_analytic_experiment() {
    let s = setup();
    let slip = env("DEM_PATCH_SLIP", 0.1);
    let settle = env("DEM_PATCH_SETTLE_S", 2.0);
    let measure = env("DEM_PATCH_MEASURE_S", 1.0);
    let scale = env("DEM_PATCH_SCALE", 5.0);
    let t0 = std::time::Instant::now();
    let mut rec = Recorder::new(1);
    let base = drawbar_point(&s, slip, 1.0, settle, measure, &mut rec).unwrap();
    let t_base = t0.elapsed().as_secs_f64();
    let window: Vec<_> = rec.samples.iter().filter(|x| x.time_s > settle).collect();
    let fl = |f: fn(&sim::observer::TrackSample) -> f64| {
        window.iter().map(|x| f(&x.tracks[Track::Fl])).sum::<f64>() / window.len() as f64
    };
    eprintln!(
        "analytic-only FL track: tractive {:.0} N, normal {:.0} N, sinkage {:.1} mm",
        fl(|t| t.tractive_n),
        fl(|t| t.normal_n),
        fl(|t| t.sinkage_m) * 1e3
    );
    let t0 = std::time::Instant::now();
    let p = dem_drawbar_point(
        &s,
        slip,
        1.0,
        settle,
        measure,
        Track::Fl,
        scale,
        &mut Discard,
    )
    .unwrap();
    let t_dem = t0.elapsed().as_secs_f64();
    eprintln!(
        "slip {slip}: analytic-only rig DP/track {:.0} N ({t_base:.1} s wall); patched rig \
         DP/track {:.0} N, patched track tractive {:.0} N, normal {:.0} N, sinkage {:.1} mm; \
         analytic RL track tractive {:.0} N, normal {:.0} N; {} particles, {} substeps/step, {t_dem:.1} s wall \
         for {:.2} s simulated + 0.75 s settling",
        base.drawbar_pull_n,
        p.point.drawbar_pull_n,
        p.patch_tractive_n,
        p.patch_normal_n,
        p.patch_sinkage_m * 1e3,
        p.analytic_tractive_n,
        p.analytic_normal_n,
        p.particles,
        p.substeps,
        settle + measure
    );
}

/// The coupling's plumbing: with the front-left track on coarse DEM sand (24 mm particles)
/// the rig runs without diverging, and the four tracks' normal loads, the patched one
/// included, carry the vehicle's weight (vertical momentum balance of the whole vehicle).
#[test]
fn patched_vehicle_stays_in_vertical_equilibrium() {
    let s = setup();
    let p = dem_drawbar_point(&s, 0.2, 1.0, 0.25, 0.25, Track::Fl, 8.0, &mut Discard).unwrap();
    let weight = s.vehicle.mass_kg() * terrain::GRAVITY;
    let carried = TRACKS as f64 * p.point.normal_n;
    eprintln!(
        "patched track: normal {:.0} N, tractive {:.0} N, sinkage {:.1} mm; analytic rear-left: \
         normal {:.0} N, tractive {:.0} N; all four carry {carried:.0} N of {weight:.0} N; \
         {} particles, {} sub-steps per step",
        p.patch_normal_n,
        p.patch_tractive_n,
        p.patch_sinkage_m * 1e3,
        p.analytic_normal_n,
        p.analytic_tractive_n,
        p.particles,
        p.substeps
    );
    assert!(
        (carried - weight).abs() < 0.05 * weight,
        "tracks carry {carried} N of {weight} N"
    );
    assert!(
        p.patch_normal_n > 0.1 * weight / TRACKS as f64,
        "{} N",
        p.patch_normal_n
    );
    assert!(
        p.substeps >= 10,
        "{} DEM sub-steps per vehicle step",
        p.substeps
    );
}
