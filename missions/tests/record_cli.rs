//! `--rrd`/`--mcap` from the command line (`uatv run`, including a run interrupted by SIGINT;
//! `uatv sweep`; `uatv soil-bin --dem`): the files must open in the reference readers (Python
//! `mcap`, `rerun rrd verify`, Python `rerun-sdk`).

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[path = "../../recording/tests/readers/reference.rs"]
mod reference;
use reference::{reader, verify_rrd};
use terrain::dem::rigs::patch::REPOSE_MIN_DEG;

fn uatv() -> Command {
    Command::new(env!("CARGO_BIN_EXE_uatv"))
}

/// Runs `command`, asserting it succeeds.
fn succeed(command: &mut Command) -> std::process::Output {
    let out = command.output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

#[test]
fn a_run_interrupted_by_sigint_leaves_files_both_readers_accept() {
    if !reference::available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let (rrd, mcap) = (dir.path().join("tow.rrd"), dir.path().join("tow.mcap"));
    let mission = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/missions/beach-tow.toml");
    let mut child = uatv()
        .arg("run")
        .arg(&mission)
        .arg("--out")
        .arg(dir.path().join("out"))
        .arg("--rrd")
        .arg(&rrd)
        .arg("--mcap")
        .arg(&mcap)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Let it record for a while (the MCAP writer has written its header and chunks by then).
    let start = Instant::now();
    while std::fs::metadata(&mcap).map_or(0, |m| m.len()) < 200_000 {
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "no data recorded"
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "run ended before the interrupt"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    let pid = child.id().to_string();
    assert!(
        Command::new("kill")
            .args(["-INT", &pid])
            .status()
            .unwrap()
            .success()
    );
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "an interrupted run reports failure");
    assert!(stderr.contains("interrupted"), "{stderr}");

    let m = reader("read_mcap.py", &mcap);
    assert!(
        m["channels"]["/vehicle/state"]["count"].as_u64().unwrap() > 10,
        "{m}"
    );
    assert!(
        m["last_event"].as_str().unwrap().contains("interrupted"),
        "{m}"
    );
    verify_rrd(&rrd);
    let r = reader("read_rrd.py", &rrd);
    assert!(r["entities"].as_array().unwrap().len() > 10, "{r}");
    // Results written so far are kept too.
    let results = std::fs::read_to_string(dir.path().join("out/results.json")).unwrap();
    assert!(results.contains("\"outcome\""), "{results}");
}

/// SIGKILL (the OOM killer, a cluster's time limit) leaves `results.json` with the progress so
/// far, marked incomplete, and an MCAP file that `uatv recover` rewrites for seeking readers,
/// holding the run to within 1 s of simulated time before the kill.
#[test]
fn a_run_killed_outright_leaves_its_progress_and_a_recoverable_recording() {
    if !reference::available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/missions/beach-tow.toml");
    // A finer step slows the run to a few times real time, so that the kill lands mid-run
    // whatever the machine.
    let text = std::fs::read_to_string(shipped)
        .unwrap()
        .replace("dt_s = 0.004", "dt_s = 0.0005");
    let mission = dir.path().join("tow.toml");
    std::fs::write(&mission, text).unwrap();
    let (out, mcap) = (dir.path().join("out"), dir.path().join("tow.mcap"));
    let mut child = uatv()
        .arg("run")
        .arg(&mission)
        .arg("--out")
        .arg(&out)
        .arg("--mcap")
        .arg(&mcap)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let results = out.join("results.json");
    let progress = |path: &Path| -> Option<serde_json::Value> {
        serde_json::from_str(&std::fs::read_to_string(path).ok()?).ok()
    };
    let start = Instant::now();
    // Written when the run starts, then every half second of simulated time.
    while progress(&results)
        .and_then(|p| p["time_s"].as_f64())
        .unwrap_or(0.0)
        < 3.0
    {
        assert!(
            start.elapsed() < Duration::from_secs(300),
            "no progress written"
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "run ended before the kill"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();

    let p = progress(&results).expect("results.json is whole JSON after the kill");
    assert_eq!(p["incomplete"], true, "{p}");
    assert_eq!(p["mission"], "beach-tow", "{p}");
    let checkpoint_s = p["time_s"].as_f64().unwrap();
    assert!(
        p["state"]["position_m"][0].as_f64().unwrap().is_finite(),
        "{p}"
    );

    // The kill came after the last checkpoint and before the next one, 0.5 s later.
    succeed(uatv().arg("recover").arg(&mcap));
    let m = reader("read_mcap_tail.py", &mcap);
    assert_eq!(m["messages"], m["summary_messages"], "{m}");
    let last_s = m["last_vehicle_state_s"].as_f64().unwrap();
    assert!(
        last_s >= checkpoint_s - 0.5,
        "recovered to t = {last_s} s, the last checkpoint was at {checkpoint_s} s: more than \
         1 s of simulated time lost"
    );
}

#[test]
fn a_vehicle_sweep_records_every_case_and_an_analytic_sweep_refuses_to() {
    if !reference::available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let sweeps = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/sweeps");
    let mcap = dir.path().join("s.mcap");
    succeed(
        uatv()
            .arg("sweep")
            .arg(sweeps.join("vehicle-grouser.toml"))
            .arg("--out")
            .arg(dir.path())
            .arg("--mcap")
            .arg(&mcap),
    );
    // Four cases, each through the drawbar-pull rig and the grade climb.
    for case in 0..4 {
        for mission in ["drawbar-pull", "grade-climb"] {
            let file = dir.path().join(format!("s.case{case:05}-{mission}.mcap"));
            let m = reader("read_mcap.py", &file);
            assert!(
                m["channels"]["/vehicle/state"]["count"].as_u64().unwrap() > 0,
                "{m}"
            );
        }
    }
    let out = uatv()
        .arg("sweep")
        .arg(sweeps.join("grouser.toml"))
        .arg("--out")
        .arg(dir.path())
        .arg("--rrd")
        .arg(dir.path().join("a.rrd"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        err.contains("grouser.toml") && err.contains("analytic"),
        "{err}"
    );
}

#[test]
fn a_soil_bin_drag_test_records_its_particles_and_shoe() {
    if !reference::available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let (rrd, mcap) = (dir.path().join("bin.rrd"), dir.path().join("bin.mcap"));
    let out = succeed(
        uatv()
            .args(["soil-bin", "--dem", "--quick", "--json", "--rrd"])
            .arg(&rrd)
            .arg("--mcap")
            .arg(&mcap),
    );
    // The "wrote recording" lines come before the JSON report.
    let stdout = String::from_utf8_lossy(&out.stdout);
    let report: serde_json::Value =
        serde_json::from_str(&stdout[stdout.find('{').unwrap()..]).unwrap();
    let particles = report["particles"].as_u64().unwrap();
    assert_eq!(
        report["rows"][0]["grousers"], 1,
        "one-pitch shoe by default"
    );

    let m = reader("read_mcap.py", &mcap);
    for (topic, schema) in [
        ("/dem/particles", "foxglove.PointCloud"),
        ("/shoe/state", "uatv.ShoeState"),
        ("/tf", "foxglove.FrameTransforms"),
        ("/shoe/model", "foxglove.SceneUpdate"),
    ] {
        assert_eq!(m["channels"][topic]["schema"], schema, "{m}");
    }
    let cloud = &m["last_point_cloud"];
    assert_eq!(cloud["point_stride"], 16);
    assert_eq!(cloud["points"].as_u64().unwrap(), particles, "{cloud}");
    // The sand stays in the 0.1 m bin, heaped at most a shoe's height above it.
    let z = cloud["z_range"].as_array().unwrap();
    assert!(
        z[0].as_f64().unwrap() > 0.0 && z[1].as_f64().unwrap() < 0.2,
        "{cloud}"
    );
    // The sand carries the 1000 N shoe: on average over the report's window (the drag
    // sticks and slips, so one sample swings by half the load), and the recorded state is
    // that of a shoe bearing on it.
    let mean = report["rows"][0]["dem_vertical_n"].as_f64().unwrap();
    assert!(
        (mean - 1000.0).abs() < 200.0,
        "mean vertical reaction {mean} N"
    );
    let vertical = m["last_shoe_state"]["vertical_n"].as_f64().unwrap();
    assert!(
        vertical > 0.0 && vertical < 3000.0,
        "recorded vertical reaction {vertical} N"
    );

    verify_rrd(&rrd);
    let r = reader("read_rrd.py", &rrd);
    let entities = r["entities"].as_array().unwrap();
    for e in [
        "/world/particles",
        "/world/shoe",
        "/world/bin",
        "/plots/force/thrust_n",
    ] {
        assert!(
            entities.iter().any(|v| v == e),
            "{e} missing from {entities:?}"
        );
    }
}

/// `uatv run` of the shipped berm-patch mission (`assets/missions/beach-tow-dem-berm.toml`),
/// its patch's stretch and scale replaced when given, with both recordings; asserts it
/// arrives with one pass of the front-left track over its patch, whose particles are in both
/// files below the undisturbed berm surface (where the terrain mesh is cut out for them), and
/// returns that pass from `results.json`.
fn patched_tow(stretch: Option<([f64; 2], f64)>) -> serde_json::Value {
    let dir = tempfile::tempdir().unwrap();
    let asset =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/missions/beach-tow-dem-berm.toml");
    let mut mission: toml::Table = std::fs::read_to_string(asset).unwrap().parse().unwrap();
    if let Some((x, scale)) = stretch {
        let patch = mission["beach_tow"]["dem_patch"]
            .as_table()
            .cloned()
            .unwrap();
        let mut patch = patch;
        patch.insert("x_m".into(), toml::Value::try_from(x).unwrap());
        patch.insert("scale".into(), toml::Value::Float(scale));
        mission["beach_tow"]
            .as_table_mut()
            .unwrap()
            .insert("dem_patch".into(), patch.into());
    }
    let file = dir.path().join("mission.toml");
    std::fs::write(&file, toml::to_string(&mission).unwrap()).unwrap();
    let (rrd, mcap, out) = (
        dir.path().join("t.rrd"),
        dir.path().join("t.mcap"),
        dir.path().join("out"),
    );
    succeed(
        uatv()
            .arg("run")
            .arg(&file)
            .arg("--out")
            .arg(&out)
            .arg("--rrd")
            .arg(&rrd)
            .arg("--mcap")
            .arg(&mcap),
    );
    let results: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    assert_eq!(results["outcome"], "arrived", "{results}");
    let visits = results["dem_patch"].as_array().unwrap();
    assert_eq!(visits.len(), 1, "{visits:?}");
    let v = visits[0].clone();
    let [from, to] = [0, 1].map(|k| v["stretch_x_m"][k].as_f64().unwrap());
    let num = |key: &str| v[key].as_f64().unwrap();
    assert_eq!(v["track"], "fl");
    assert!(
        num("entry_x_m") >= from && num("entry_x_m") < from + 0.05,
        "{v}"
    );
    assert!(num("exit_x_m") >= to && num("exit_x_m") < to + 0.05, "{v}");
    assert!(v["particles_max"].as_u64().unwrap() > 1000, "{v}");
    // The hand-over kept the track on the sand: laid a few centimetres down, carrying a
    // share of the vehicle's weight like the analytic track before it, not drifting sideways.
    assert!(
        num("laid_depth_m") > 0.0 && num("laid_depth_m") < 0.1,
        "{v}"
    );
    let (normal, before) = (
        v["patch"]["normal_n"].as_f64().unwrap(),
        v["analytic_before"]["normal_n"].as_f64().unwrap(),
    );
    assert!(normal > 0.5 * before && normal < 1.5 * before, "{v}");
    assert!(num("max_lateral_drift_m") < 0.05, "{v}");
    assert!(num("max_slope_deg") < 0.1, "the berm is level: {v}");
    if !reference::available() {
        return v;
    }
    let [behind, ahead] = [0, 1].map(|k| v["lane_reach_m"][k].as_f64().unwrap());
    let grain = 2.0 * num("particle_radius_m");
    let floor = 1.2 - num("laid_depth_m") - num("lane_depth_m");
    let m = reader("read_mcap.py", &mcap);
    assert_eq!(
        m["channels"]["/dem/particles"]["schema"], "foxglove.PointCloud",
        "{m}"
    );
    verify_rrd(&rrd);
    let r = reader("read_rrd.py", &rrd);
    let frames = r["particle_frames"].as_array().unwrap();
    // Recorded at 5 Hz over the pass (the blend out included).
    let pass_s = to - from;
    assert!(
        frames.len() as f64 >= 4.0 * pass_s,
        "{} frames",
        frames.len()
    );
    for fr in frames {
        let x = fr[3]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect::<Vec<_>>();
        let z = fr[4]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect::<Vec<_>>();
        // Round the front-left ground run, within the lane's reach of it, on the berm at
        // z = 1.2 m: the sand laid below its undisturbed surface and above the lane's floor.
        // The lane's rear end is a free face, which slumps back at most its run-out at the
        // sand's lowest angle of repose; a grain is left for the lane's yaw.
        let run_out = num("lane_depth_m") / REPOSE_MIN_DEG.to_radians().tan();
        assert!(
            x[0] > num("entry_x_m") - behind - run_out - grain
                && x[1] < num("exit_x_m") + ahead + grain,
            "{fr} {v}"
        );
        assert!(z[1] < 1.2 && z[1] > 1.05 && z[0] > floor, "{fr} {v}");
    }
    v
}

#[test]
fn a_beach_tow_with_a_patch_on_the_berm_arrives_and_records_its_particles() {
    // 2 m of the berm at 48 mm particles: about 20 s of wall clock here.
    let v = patched_tow(Some(([33.0, 35.0], 16.0)));
    assert_eq!(v["scale"], 16.0);
}

#[test]
#[ignore = "the shipped berm-patch mission, about a minute (6 m at 36 mm particles)"]
fn the_shipped_berm_patch_mission_arrives_and_records_its_particles() {
    let v = patched_tow(None);
    eprintln!("{}", serde_json::to_string_pretty(&v).unwrap());
}
