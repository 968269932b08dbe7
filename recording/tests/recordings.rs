//! Recordings read back by the reference tools, not by our code: the Python `mcap` reader,
//! the Python `rerun-sdk` and `rerun rrd verify` (`.ci/run` installs both with pip).

use std::path::Path;

#[path = "readers/reference.rs"]
mod reference;

use recording::{Rates, Recorders, Targets};
use reference::{reader, verify_rrd};
use sim::rigs::Setup;
use sim::{Observer, Recorder, SimConfig, TrackCommand};
use terrain::Soil;
use vehicle_models::TRACKS;

/// The calibrated grouser base d of `assets/calibration/beach-sand.toml`, m.
const GROUSER_BASE_M: f64 = 0.049991439760705435;
/// Simulated seconds recorded.
const RUN_S: f64 = 4.0;

fn setup() -> Setup {
    let soil = Soil::preset("beach-sand").unwrap();
    let vehicle = vehicle_models::urdf::resolve("post").unwrap();
    Setup::new(vehicle, soil, GROUSER_BASE_M, SimConfig::default()).unwrap()
}

/// The drawbar rig at 20 % slip for `RUN_S`, fed to `observer`; returns the kept samples.
fn run(observer: &mut dyn Observer) -> Vec<sim::Sample> {
    let s = setup();
    let mut sim = s.sim(RUN_S + 2.0, 0.0).unwrap();
    sim.command([TrackCommand::Speed(1.0); TRACKS]);
    sim.attach_rig(0.8);
    observer.event(0.0, "rig attached at 0.8 m/s (slip 0.2)");
    let mut kept = Recorder::new(1);
    sim.run(RUN_S, &mut sim::Tee(&mut kept, observer)).unwrap();
    observer.event(sim.time(), "done");
    kept.samples
}

#[test]
fn both_files_open_in_the_reference_readers_with_the_recorded_data() {
    if !reference::available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let (rrd, mcap) = (dir.path().join("rig.rrd"), dir.path().join("rig.mcap"));
    let s = setup();
    let mut rec = Recorders::open(
        &Targets::files(Some(&rrd), Some(&mcap)),
        &s.vehicle,
        "rig-test",
        Rates::default(),
    )
    .unwrap();
    let samples = run(&mut rec);
    let written = rec.finish().unwrap();
    assert_eq!(written, vec![rrd.clone(), mcap.clone()]);

    // MCAP: schemas, channels, message counts at the stated rates, a decoded message.
    let m = reader("read_mcap.py", &mcap);
    let schemas: Vec<&str> = m["schemas"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    for name in [
        "foxglove.FrameTransforms",
        "foxglove.SceneUpdate",
        "foxglove.Log",
        "uatv.VehicleState",
        "uatv.TrackState",
    ] {
        assert!(schemas.contains(&name), "{name} missing from {schemas:?}");
    }
    let count = |topic: &str| m["channels"][topic]["count"].as_u64().unwrap_or(0);
    // 4 s at the MCAP's 25 Hz state and 10 Hz scenes (the first sample is at t = dt, so ±1).
    assert!(count("/vehicle/state").abs_diff(100) <= 1, "{m}");
    assert!(count("/tracks/fl").abs_diff(100) <= 1, "{m}");
    assert!(count("/tf").abs_diff(40) <= 1, "{m}");
    assert!(count("/scene").abs_diff(40) <= 1, "{m}");
    assert!(count("/vehicle/model").abs_diff(4) <= 1, "{m}");
    assert_eq!(count("/events"), 2);
    assert!(count("/terrain") >= 1);
    assert_eq!(m["channels"]["/tf"]["message_encoding"], "json");
    assert_eq!(m["channels"]["/tf"]["schema_encoding"], "jsonschema");
    assert_eq!(m["compression"], "zstd");
    // The last vehicle-state message is the state the simulation had then.
    let last = &m["last_vehicle_state"];
    let t = last["timestamp"]["sec"].as_f64().unwrap()
        + last["timestamp"]["nsec"].as_f64().unwrap() * 1e-9;
    let at = samples
        .iter()
        .min_by(|a, b| (a.time_s - t).abs().total_cmp(&(b.time_s - t).abs()))
        .unwrap();
    assert!((at.time_s - t).abs() < 1e-6, "{t} vs {}", at.time_s);
    let dp = last["drawbar_pull_n"].as_f64().unwrap();
    assert_eq!(dp, at.terrain_force_x_n);
    assert_eq!(m["last_event"], "done");

    // Rerun: the file verifies, lists the entities, and its drawbar-pull series is ours.
    verify_rrd(&rrd);
    let r = reader("read_rrd.py", &rrd);
    let entities: Vec<&str> = r["entities"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    for e in [
        "/world/vehicle/hull",
        "/world/vehicle/fl",
        "/world/contact/rr",
        "/world/load/rig",
        "/plots/force/drawbar_pull_n",
        "/plots/slip/fl",
        "/events",
    ] {
        assert!(entities.contains(&e), "{e} missing from {entities:?}");
    }
    assert!(
        entities
            .iter()
            .any(|e| e.starts_with("/world/terrain/tile_")),
        "{entities:?}"
    );
    let series = r["drawbar_pull_n"].as_array().unwrap();
    assert!(series.len().abs_diff(200) <= 1, "{} points", series.len());
    for p in series {
        let (t, v) = (p[0].as_f64().unwrap(), p[1][0].as_f64().unwrap());
        let s = samples
            .iter()
            .find(|s| (s.time_s - t).abs() < 1e-6)
            .unwrap_or_else(|| panic!("no sample at t = {t}"));
        assert_eq!(v, s.terrain_force_x_n, "t = {t}");
    }
    // Scenes at 25 Hz: the hull's recorded position is the simulation's at that time (f32).
    let hull = r["hull_translation"].as_array().unwrap();
    assert!(hull.len().abs_diff(100) <= 1, "{} hull poses", hull.len());
    for p in hull {
        let t = p[0].as_f64().unwrap();
        let s = samples
            .iter()
            .find(|s| (s.time_s - t).abs() < 1e-6)
            .unwrap_or_else(|| panic!("no sample at t = {t}"));
        for (k, c) in p[1][0].as_array().unwrap().iter().enumerate() {
            let c = c.as_f64().unwrap();
            assert!(
                (c - s.position_m[k]).abs() < 1e-5,
                "t = {t}: {c} vs {:?}",
                s.position_m
            );
        }
    }
    // One arrow per belt station in every scene row, pointing up out of the soil under load.
    let stations = s.config.stations;
    let arrows = r["arrows_fl"].as_array().unwrap();
    assert_eq!(arrows.len(), hull.len());
    for p in arrows {
        let row = p[1].as_array().unwrap();
        assert_eq!(row.len(), stations, "t = {}", p[0]);
    }
    let last = arrows.last().unwrap()[1].as_array().unwrap();
    let up: f64 = last.iter().map(|v| v[2].as_f64().unwrap()).sum();
    assert!(up > 0.0, "net vertical arrow {up}");
}

#[test]
fn recording_does_not_change_the_physics() {
    let dir = tempfile::tempdir().unwrap();
    let s = setup();
    let mut rec = Recorders::open(
        &Targets::files(
            Some(&dir.path().join("a.rrd")),
            Some(&dir.path().join("a.mcap")),
        ),
        &s.vehicle,
        "same",
        Rates::default(),
    )
    .unwrap();
    let recorded = run(&mut rec);
    rec.finish().unwrap();
    let plain = run(&mut sim::Discard);
    assert_eq!(recorded, plain);
}

#[test]
fn an_unwritable_path_names_the_file() {
    let s = setup();
    let bad = Path::new("/nonexistent-dir/x.mcap");
    let err = Recorders::open(
        &Targets::files(None, Some(bad)),
        &s.vehicle,
        "t",
        Rates::default(),
    )
    .err()
    .expect("cannot create");
    assert!(err.to_string().contains("/nonexistent-dir/x.mcap"), "{err}");
}
