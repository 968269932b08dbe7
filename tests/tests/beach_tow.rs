//! The beach-tow mission over the whole beach: afloat offshore, grounding in the swash, up the
//! wet face, across the dry berm and up the dune; deterministic; the steady towing load on
//! level dry sand against the pipeline's Coulomb friction; path following; stall and timeout;
//! the towing-capacity sweep; clear errors for bad mission files.

use std::path::Path;

use missions::calibration::Calibration;
use missions::mission::beach_tow::{self, RunOptions};
use missions::mission::compare;
use missions::mission::results::{BeachTowResults, Results};
use missions::mission::runner::{self, Outcome};
use missions::mission::spec::{MissionFile, assets_dir};
use missions::progress::Silent;
use vehicle_models::TRACKS;

fn shipped_text() -> String {
    std::fs::read_to_string(assets_dir().join("beach-tow.toml")).unwrap()
}

fn shipped() -> MissionFile {
    MissionFile::load(&assets_dir().join("beach-tow.toml")).unwrap()
}

/// Collects mission events.
#[derive(Default)]
struct Events(Vec<(f64, String)>);

impl sim::Observer for Events {
    fn record(&mut self, _sample: &sim::Sample) {}
    fn event(&mut self, time_s: f64, text: &str) {
        self.0.push((time_s, text.to_string()));
    }
}

fn run_with(m: &MissionFile, vehicle: &str, sink: &mut dyn sim::Observer) -> Outcome {
    let cal = Calibration::builtin().unwrap();
    let v = missions::mission::vehicle(vehicle).unwrap();
    let out = runner::run_observed(m, v, &cal, &Silent, sink).unwrap();
    assert!(out.error.is_none(), "{:?}", out.error);
    out
}

fn results(o: &Outcome) -> &BeachTowResults {
    match &o.results {
        Results::BeachTow(r) => r,
        _ => panic!("not a beach-tow result"),
    }
}

/// The shipped mission on the post vehicle: it starts afloat 20 m offshore, grounds in the
/// swash, crosses every zone in order and arrives inland on its path; the same inputs give the
/// same results; the energy counts the propulsor's input power over the time afloat.
#[test]
fn the_shipped_mission_runs_the_whole_beach_deterministically() {
    let m = shipped();
    let mut events = Events::default();
    let a = run_with(&m, "post", &mut events);
    let b = run_with(&m, "post", &mut sim::Discard);
    let json = |o: &Outcome| serde_json::to_string(&o.results).unwrap();
    assert_eq!(json(&a), json(&b));
    let r = results(&a);
    println!(
        "post: {} after {:.2} s, {:.2} m; tension mean {:.0} N steady {:?} N peak {:.0} N; \
         {:.0} kJ; max cross-track {:.2} m",
        r.outcome,
        r.time_s,
        r.distance_m,
        r.hitch_tension_n.mean,
        r.hitch_tension_n.steady,
        r.hitch_tension_n.peak,
        r.energy_j / 1e3,
        r.max_cross_track_m
    );
    for (t, e) in &events.0 {
        println!("  {t:7.2} s  {e}");
    }
    assert_eq!(r.outcome, "arrived");
    assert!((r.final_x_m - 92.0).abs() < 0.1);
    // Path following: on the final leg (y = 2.5 m) at the end, after the oblique first leg.
    assert!((r.final_y_m - 2.5).abs() < 0.1, "y {}", r.final_y_m);
    assert!(r.max_cross_track_m < 2.0);
    // Every zone in order, from afloat to grounded.
    let texts: Vec<&str> = events.0.iter().map(|(_, e)| e.as_str()).collect();
    let mut expected = vec![
        "start at",
        "enters swash",
        "grounded",
        "enters wet-sand",
        "enters dry-sand",
        "enters dune",
        "enters inland",
        "arrived",
    ]
    .into_iter();
    let mut next = expected.next();
    for t in &texts {
        if let Some(e) = next
            && t.starts_with(e)
        {
            next = expected.next();
        }
    }
    assert!(next.is_none(), "missing event {next:?} in {texts:?}");
    assert!(texts[0].contains("afloat"), "{}", texts[0]);
    // Energy: the run without propulsor power differs by its input power times the time
    // afloat (read from the trace, every 10th step).
    let power = m.beach_tow().unwrap().propulsor.input_power_w;
    let without = MissionFile::parse(
        &shipped_text().replace("input_power_w = 34000.0", "input_power_w = 0.0"),
        Path::new("no-propulsor-power.toml"),
    )
    .unwrap();
    let c = run_with(&without, "post", &mut sim::Discard);
    let weight = 4079.0 * terrain::GRAVITY;
    let samples = &a.traces[0].samples;
    let dt = samples[1].time_s - samples[0].time_s;
    let afloat = samples
        .iter()
        .filter(|s| s.buoyancy_n >= 0.5 * weight)
        .count() as f64
        * dt;
    let propulsor_j = r.energy_j - results(&c).energy_j;
    println!(
        "propulsor energy {propulsor_j:.0} J, {power} W x {afloat:.2} s afloat = {:.0} J",
        power * afloat
    );
    assert!(afloat > 5.0);
    assert!((propulsor_j / (power * afloat) - 1.0).abs() < 0.02);
}

/// Once the whole pipeline lies on the level dry berm, the hitch carries its Coulomb friction
/// μ·m·g (drag in air is negligible at 1 m/s), for both vehicles. The measured excess comes
/// from the hitch: its height is set for zero sinkage, so on loose sand, where the tracks sink
/// 17 mm (post) and 27 mm (pre), it presses the pipe's front into the ground.
#[test]
fn steady_tension_on_level_dry_sand_is_mu_times_pipeline_weight() {
    let m = shipped();
    let p = m.beach_tow().unwrap().pipeline.spec();
    let expected = p.friction * p.mass_kg() * terrain::GRAVITY;
    for vehicle in ["pre", "post"] {
        let out = run_with(&m, vehicle, &mut sim::Discard);
        let r = results(&out);
        let steady = r.hitch_tension_n.steady.expect("reached the steady window");
        println!(
            "{vehicle}: steady tension {steady:.0} N, mu m g {expected:.0} N, ratio {:.3}; mean over \
             the whole run {:.0} N",
            steady / expected,
            r.hitch_tension_n.mean
        );
        assert_eq!(r.outcome, "arrived");
        assert!((r.pipeline_friction_n - expected).abs() < 1e-9);
        assert!((steady / expected - 1.0).abs() < 0.10);
        // The whole-run mean is not the steady load (afloat the pipe floats, on the dune it is
        // heavier): the steady window is what the friction check needs.
        assert!((r.hitch_tension_n.mean / expected - 1.0).abs() > 0.10);
    }
}

/// A pipeline far too heavy for the tracks stalls the vehicle on land: the mission ends as
/// stalled, reports where and in which zone, before the time limit.
#[test]
fn a_too_heavy_pipeline_stalls_and_says_where() {
    let text = shipped_text()
        .replace("start_m = [-20.0, 0.0]", "start_m = [40.0, 2.5]")
        .replace("[[10.0, 2.5], [92.0, 2.5]]", "[[92.0, 2.5]]")
        .replace("mass_per_m_kg_m = 50.0", "mass_per_m_kg_m = 400.0");
    let m = MissionFile::parse(&text, Path::new("heavy.toml")).unwrap();
    let mut events = Events::default();
    let out = run_with(&m, "post", &mut events);
    let r = results(&out);
    println!(
        "{} at x = {:?} ({:?}) after {:.2} s",
        r.outcome, r.stalled_at_x_m, r.stalled_zone, r.time_s
    );
    assert_eq!(r.outcome, "stalled");
    let x = r.stalled_at_x_m.unwrap();
    assert!((40.0..45.0).contains(&x), "{x}");
    assert_eq!(r.stalled_zone.as_deref(), Some("dry-sand"));
    assert!(r.time_s < 30.0);
    assert!(events.0.last().unwrap().1.starts_with("stalled at x"));
    // Slipping above the limit: the mean slip of the stalled run is high.
    assert!(r.slip.iter().sum::<f64>() / TRACKS as f64 > 0.3);
}

#[test]
fn the_time_limit_ends_the_run_as_a_timeout() {
    let text = shipped_text().replace("time_limit_s = 240.0", "time_limit_s = 5.0");
    let m = MissionFile::parse(&text, Path::new("short.toml")).unwrap();
    let out = run_with(&m, "post", &mut sim::Discard);
    let r = results(&out);
    assert_eq!(r.outcome, "timeout");
    assert!((r.time_s - 5.0).abs() < 0.01);
}

/// The towing-capacity sweep from the berm up the dune: the post track tows a longer pipeline
/// than the pre track, and a pipeline between the two capacities stalls pre on the dune while
/// post arrives.
#[test]
fn post_tows_a_longer_pipeline_up_the_dune_than_pre() {
    let m = shipped();
    let cal = Calibration::builtin().unwrap();
    let pre = compare::capacity(&m, "pre", &cal, &|| {}).unwrap();
    let post = compare::capacity(&m, "post", &cal, &|| {}).unwrap();
    for (name, c) in [("pre", &pre), ("post", &post)] {
        println!(
            "{name}: {} segments ({} m); runs {:?}",
            c.segments,
            c.length_m,
            c.runs
                .iter()
                .map(|r| (r.segments, r.outcome.as_str(), r.stalled_zone.clone()))
                .collect::<Vec<_>>()
        );
        assert!(!c.limited_by_max_segments && c.segments > 0);
    }
    assert!(post.segments > pre.segments);
    // The bisection ran pre at one more segment than its capacity: it stalled, and post tows
    // that pipeline to arrival.
    let stalls = pre
        .runs
        .iter()
        .find(|r| r.segments == pre.segments + 1)
        .unwrap();
    assert_eq!(stalls.outcome, "stalled");
    assert!(pre.segments < post.segments);
    let b = m.beach_tow().unwrap();
    let (setup, header) =
        runner::prepare(&m, missions::mission::vehicle("post").unwrap(), &cal).unwrap();
    let out = beach_tow::run(
        &setup,
        b,
        header,
        &Silent,
        &RunOptions {
            mission_path: &m.path,
            soil: None,
            start_m: Some(b.capacity.unwrap().start_m),
            segments: Some(pre.segments + 1),
        },
        &mut sim::Discard,
    )
    .unwrap();
    assert_eq!(results(&out).outcome, "arrived");
}

fn mission_error(text: &str) -> String {
    MissionFile::parse(text, Path::new("bad.toml"))
        .unwrap_err()
        .to_string()
}

#[test]
fn bad_beach_tow_files_name_the_file_field_and_range() {
    let good = shipped_text();
    let cases = [
        // Unknown key.
        (
            good.replace("stall_s = 3.0", "stall_s = 3.0\nspeed = 2"),
            vec!["speed"],
        ),
        (
            good.replace("stall_slip = 0.6", "stall_slip = 1.5"),
            vec!["stall_slip", "0.05 ..= 1"],
        ),
        (
            good.replace("segments = 20", "segments = 0"),
            vec!["segments", "1 ..= 500"],
        ),
        // Impossible geometry: a waypoint off the strip, a zero-length leg, a start at sea
        // beyond the beach, a steady window outside it.
        (
            good.replace("[92.0, 2.5]]", "[92.0, 9.0]]"),
            vec!["waypoints_m[1]", "off the beach", "|y| <= 4.5"],
        ),
        (
            good.replace("[[10.0, 2.5], [92.0, 2.5]]", "[[-20.0, 0.5], [92.0, 2.5]]"),
            vec!["waypoints_m[0]", "allowed legs >= 1 m"],
        ),
        (
            good.replace("start_m = [-20.0, 0.0]", "start_m = [-80.0, 0.0]"),
            vec!["start_m", "allowed x -60 ..= 100 m"],
        ),
        (
            good.replace("steady_x_m = [60.0, 65.5]", "steady_x_m = [65.5, 60.0]"),
            vec!["steady_x_m", "from < to"],
        ),
        // A pipeline longer than the beach behind the start.
        (
            good.replace("segments = 20", "segments = 40"),
            vec![
                "beach_tow.pipeline",
                "60 m",
                "allowed total length <= 38.4 m",
            ],
        ),
        (
            good.replace("max_segments = 60", "max_segments = 80"),
            vec!["capacity.start_m", "allowed total length <= 113.4 m"],
        ),
        (
            good.replace(
                "waypoints_m = [[10.0, 2.5], [92.0, 2.5]]",
                "waypoints_m = []",
            ),
            vec!["waypoints_m", "at least one"],
        ),
    ];
    for (text, expect) in cases {
        let e = mission_error(&text);
        assert!(e.starts_with("bad.toml:"), "{e}");
        for x in expect {
            assert!(e.contains(x), "{x}: {e}");
        }
    }
    let i = good.find("[beach_tow]").unwrap();
    let e = mission_error(&good[..i]);
    assert!(e.contains("needs a [beach_tow] section"), "{e}");
    // A beach file with a bad field is named with the field.
    let dir = tempfile::tempdir().unwrap();
    let beach = dir.path().join("beach.toml");
    std::fs::write(
        &beach,
        include_str!("../../assets/terrain/beach.toml")
            .replace("rounding_m = 3.0", "rounding_m = 30.0"),
    )
    .unwrap();
    let e = mission_error(&good.replace(
        "cell_m = 0.1",
        &format!("cell_m = 0.1\nbeach = {:?}", beach),
    ));
    assert!(e.contains("beach.toml") && e.contains("rounding_m"), "{e}");
}
