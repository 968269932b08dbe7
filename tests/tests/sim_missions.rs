//! The simulated missions against the analytic model, Table 6 from the simulation,
//! determinism, divergence handling and input errors.

use std::path::Path;

use clap::Parser;
use missions::calibration::Calibration;
use missions::commands::{self, Cli};
use missions::mission::results::Results;
use missions::mission::spec::{Mission, MissionFile};
use missions::mission::{runner, table6};
use missions::progress::Silent;
use terrain::performance::{self, Operating};

fn mission(name: &str) -> MissionFile {
    MissionFile::load(&missions::mission::spec::assets_dir().join(name)).unwrap()
}

fn run(m: &MissionFile, vehicle: &str) -> Results {
    let cal = Calibration::builtin().unwrap();
    let v = missions::mission::vehicle(vehicle).unwrap();
    let out = runner::run(m, v, &cal, &Silent).unwrap();
    assert!(out.error.is_none(), "{:?}", out.error);
    out.results
}

#[test]
fn steady_drawbar_pull_matches_the_model_within_three_percent() {
    let mut m = mission("drawbar-pull.toml");
    let Mission::DrawbarPull(d) = &mut m.mission else {
        panic!("the shipped drawbar-pull mission")
    };
    d.slips = vec![0.1, 0.2, 0.3, 0.5];
    let cal = Calibration::builtin().unwrap();
    for name in ["pre", "post"] {
        let Results::DrawbarPull(r) = run(&m, name) else {
            panic!("not a drawbar result")
        };
        let g = vehicle_models::TrackDesign::by_name(name)
            .unwrap()
            .geometry(cal.grouser_base_m)
            .unwrap();
        assert_eq!(r.dp_slip_curve.len(), 4);
        for [i, dp] in r.dp_slip_curve {
            let model = performance::drawbar_pull(
                &cal.soil,
                &g,
                &Operating::new(10_000.0, i, 0.0).unwrap(),
            );
            assert!(
                (dp / model - 1.0).abs() < 0.03,
                "{name} i = {i}: sim {dp:.1} N, model {model:.1} N"
            );
        }
        for (k, z) in r.sinkage_m.iter().enumerate() {
            assert!(
                (z / r.model_sinkage_m - 1.0).abs() < 0.02,
                "{name} point {k}: {z} m"
            );
        }
    }
}

#[test]
fn simulated_gradability_within_one_degree_of_the_model() {
    let m = mission("grade-climb.toml");
    for name in ["pre", "post"] {
        let Results::GradeClimb(r) = run(&m, name) else {
            panic!("not a grade result")
        };
        let sim = r.max_gradability_deg.unwrap();
        assert!(!r.limited_by_ramps);
        assert!(
            (sim - r.model_max_gradability_deg).abs() < 1.0,
            "{name}: sim {sim:.2}°, model {:.2}°",
            r.model_max_gradability_deg
        );
        // Steeper ramps need more slip (on the file's ramps, 5° apart; the bisection's steps of
        // hundredths of a degree are within the ±1e-4 noise of the 1 s slip average).
        let ramps = &m.grade_climb().unwrap().slopes_deg;
        let coarse: Vec<_> = r.climbs.iter().filter(|c| ramps.contains(&c[0])).collect();
        assert!(
            coarse.len() >= 3 && coarse.windows(2).all(|p| p[1][1] > p[0][1]),
            "{coarse:?}"
        );
    }
}

#[test]
fn table6_from_the_simulation_reproduces_the_model_and_the_paper_deltas() {
    let cal = Calibration::builtin().unwrap();
    let table6::Simulated {
        table: sim,
        warnings,
        recordings,
    } = table6::simulated(&cal, &Default::default()).unwrap();
    assert!(warnings.is_empty(), "{warnings:?}");
    assert!(recordings.is_empty(), "none asked for: {recordings:?}");
    let model = missions::table6::model(&cal).unwrap();
    let pairs = [
        (sim.drawbar_pull_n.pre, model.drawbar_pull_n.pre),
        (sim.drawbar_pull_n.mid, model.drawbar_pull_n.mid),
        (sim.drawbar_pull_n.post, model.drawbar_pull_n.post),
        (sim.ground_pressure_pa.pre, model.ground_pressure_pa.pre),
        (sim.ground_pressure_pa.post, model.ground_pressure_pa.post),
        (sim.max_gradability_deg.pre, model.max_gradability_deg.pre),
        (sim.max_gradability_deg.post, model.max_gradability_deg.post),
    ];
    for (s, m) in pairs {
        assert!((s / m - 1.0).abs() < 0.03, "sim {s} vs model {m}");
    }
    // The paper's variations, with the terramechanics issue's 5-point tolerance.
    uatv_tests::assert_paper_deltas(&sim, "sim");
}

fn cli(args: &[&str]) -> Result<(), missions::Error> {
    commands::run(Cli::try_parse_from(args).unwrap())
}

#[test]
fn same_mission_twice_gives_identical_results_json() {
    let dir = tempfile::tempdir().unwrap();
    let m = missions::mission::spec::assets_dir().join("drawbar-pull.toml");
    let m = m.to_str().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    for out in [&a, &b] {
        cli(&[
            "uatv",
            "run",
            m,
            "--vehicle",
            "pre",
            "--out",
            out.to_str().unwrap(),
        ])
        .unwrap();
    }
    let ja = std::fs::read(a.join("results.json")).unwrap();
    assert_eq!(ja, std::fs::read(b.join("results.json")).unwrap());
    let json: serde_json::Value = serde_json::from_slice(&ja).unwrap();
    assert!(json["drawbar_pull_n"].as_f64().unwrap() > 0.0);
    assert!(
        json["dp_slip_curve"]
            .as_array()
            .unwrap()
            .iter()
            .all(|p| p.as_array().unwrap().len() == 2)
    );
    for f in ["timeseries.csv", "dp-slip.png", "drawbar-force.png"] {
        assert!(a.join(f).metadata().unwrap().len() > 0, "{f}");
    }
}

#[test]
fn a_diverging_run_stops_with_a_clear_error_and_keeps_partial_results() {
    let dir = tempfile::tempdir().unwrap();
    // Every soil and step the mission files accept is stable for the shipped vehicles. A real
    // blow-up: the post vehicle with track modules of 1/500 of their pitch inertia, far too
    // light in rotation for the soil contact the step allows (`sim::world`).
    let vehicles = vehicle_models::urdf::assets_dir();
    let urdf = std::fs::read_to_string(vehicles.join("post.urdf"))
        .unwrap()
        .replace(
            r#"ixx="7.936667" ixy="0" ixz="0" iyy="49.713333" iyz="0" izz="49.483333""#,
            r#"ixx="0.015873" ixy="0" ixz="0" iyy="0.099427" iyz="0" izz="0.098967""#,
        );
    std::fs::write(dir.path().join("light.urdf"), urdf).unwrap();
    std::fs::copy(
        vehicles.join("post.tracks.toml"),
        dir.path().join("post.tracks.toml"),
    )
    .unwrap();
    let text =
        std::fs::read_to_string(missions::mission::spec::assets_dir().join("drawbar-pull.toml"))
            .unwrap()
            .replace(
                r#"vehicle = "post""#,
                &format!(
                    "vehicle = {:?}",
                    dir.path().join("light.urdf").display().to_string()
                ),
            );
    let file = dir.path().join("unstable.toml");
    std::fs::write(&file, text).unwrap();
    let out = dir.path().join("out");
    let err = cli(&[
        "uatv",
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ])
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("unstable.toml")
            && err.contains("diverged")
            && err.contains("partial results"),
        "{err}"
    );
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("results.json")).unwrap()).unwrap();
    assert!(json["error"].as_str().unwrap().contains("diverged"));
    // The time series is written (this vehicle diverges while it settles, before the first
    // recorded sample, so it holds only its header).
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    assert!(csv.starts_with("slip,time_s"), "{csv}");
}

#[test]
fn run_without_a_mission_runs_the_default_beach_tow() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("default");
    cli(&["uatv", "run", "--out", out.to_str().unwrap()]).unwrap();
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("results.json")).unwrap()).unwrap();
    assert_eq!(json["mission"], "beach-tow");
    assert_eq!(json["outcome"], "arrived");
}

fn mission_error(text: &str) -> String {
    MissionFile::parse(text, Path::new("bad.toml"))
        .unwrap_err()
        .to_string()
}

#[test]
fn bad_mission_files_name_file_field_and_range() {
    let good =
        std::fs::read_to_string(missions::mission::spec::assets_dir().join("grade-climb.toml"))
            .unwrap();
    let e = mission_error(&good.replace("tolerance_deg = 0.05", "tolerance_deg = 0.05\nspeed = 3"));
    assert!(e.contains("bad.toml") && e.contains("speed"), "{e}");
    let e = mission_error(&good.replace("operating_slip = 0.1", "operating_slip = 1.5"));
    assert!(
        e.contains("bad.toml") && e.contains("operating_slip") && e.contains("0.9"),
        "{e}"
    );
    let e = mission_error(&good.replace("stations = 10", "stations = 1"));
    assert!(e.contains("stations") && e.contains("400"), "{e}");
    let e = mission_error(&good.replace("[0.0, 5.0, 10.0", "[0.0, 10.0, 5.0"));
    assert!(e.contains("slopes_deg must increase"), "{e}");
    let e = mission_error(&good.replace("kind = \"grade-climb\"", "kind = \"drawbar-pull\""));
    assert!(e.contains("[drawbar_pull]"), "{e}");
    let e = mission_error(&good.replace("kind = \"grade-climb\"", "kind = \"beach\""));
    assert!(e.contains("kind") && e.contains("drawbar-pull"), "{e}");
    // A section of another kind beside the file's own is refused, not ignored.
    let dp =
        std::fs::read_to_string(missions::mission::spec::assets_dir().join("drawbar-pull.toml"))
            .unwrap();
    let rig = &dp[dp.find("[drawbar_pull]").unwrap()..];
    let rig = &rig[..rig.find("\n[sim]").unwrap_or(rig.len())];
    let e = mission_error(&format!("{good}\n{rig}"));
    assert!(
        e.contains("bad.toml") && e.contains("[drawbar_pull] does not belong"),
        "{e}"
    );
}

fn vehicle_error(urdf: &str, sidecar: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("v.urdf"), urdf).unwrap();
    std::fs::write(dir.path().join("pre.tracks.toml"), sidecar).unwrap();
    missions::mission::vehicle(dir.path().join("v.urdf").to_str().unwrap())
        .unwrap_err()
        .to_string()
}

#[test]
fn bad_vehicle_files_name_file_and_element() {
    let assets = vehicle_models::urdf::assets_dir();
    let urdf = std::fs::read_to_string(assets.join("pre.urdf")).unwrap();
    let sidecar = std::fs::read_to_string(assets.join("pre.tracks.toml")).unwrap();
    // The shipped pair loads.
    assert!(vehicle_models::urdf::resolve("pre").is_ok());
    let no_mass = urdf.replacen("<mass value=\"400.000000\"/>", "<mass value=\"0\"/>", 1);
    let e = vehicle_error(&no_mass, &sidecar);
    assert!(
        e.contains("v.urdf") && e.contains("track_fl") && e.contains("<mass>"),
        "{e}"
    );
    let e = vehicle_error(
        &urdf.replacen("<axis xyz=\"0 1 0\"/>", "<axis xyz=\"1 0 0\"/>", 1),
        &sidecar,
    );
    assert!(e.contains("pitch_fl") && e.contains("<axis>"), "{e}");
    let e = vehicle_error(
        &urdf.replace("<uatv_tracks file=\"pre.tracks.toml\"/>", ""),
        &sidecar,
    );
    assert!(e.contains("<uatv_tracks>"), "{e}");
    let e = vehicle_error(
        &urdf,
        &sidecar.replace("efficiency = 0.9", "efficiency = 1.5"),
    );
    assert!(
        e.contains("pre.tracks.toml") && e.contains("efficiency") && e.contains("1"),
        "{e}"
    );
    let e = vehicle_error(
        &urdf,
        &sidecar.replace("[drivetrain]", "[drivetrain]\ngear = 3"),
    );
    assert!(e.contains("pre.tracks.toml") && e.contains("gear"), "{e}");
    let e = missions::mission::vehicle("/nonexistent/x.urdf")
        .unwrap_err()
        .to_string();
    assert!(e.contains("/nonexistent/x.urdf"), "{e}");
}
