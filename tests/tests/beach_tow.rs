//! The beach-tow mission: deterministic to an outcome, the towing load on dry sand against
//! Coulomb friction of the pipeline, and clear errors for bad mission files.

use std::path::Path;
use std::time::Instant;

use indicatif::ProgressBar;
use missions::calibration::Calibration;
use missions::mission::results::Results;
use missions::mission::runner::{self, Outcome};
use missions::mission::spec::{MissionFile, assets_dir};

fn shipped_text() -> String {
    std::fs::read_to_string(assets_dir().join("beach-tow.toml")).unwrap()
}

fn run(m: &MissionFile, vehicle: &str) -> Outcome {
    let cal = Calibration::builtin().unwrap();
    let v = missions::mission::vehicle(vehicle).unwrap();
    let out = runner::run(m, v, &cal, &ProgressBar::hidden()).unwrap();
    assert!(out.error.is_none(), "{:?}", out.error);
    out
}

#[test]
fn the_shipped_mission_arrives_deterministically() {
    let m = MissionFile::load(&assets_dir().join("beach-tow.toml")).unwrap();
    let start = Instant::now();
    let a = run(&m, "post");
    let wall = start.elapsed().as_secs_f64();
    let b = run(&m, "post");
    let json = |o: &Outcome| serde_json::to_string(&o.results).unwrap();
    assert_eq!(json(&a), json(&b));
    let Results::BeachTow(r) = &a.results else {
        panic!("not a beach-tow result")
    };
    println!(
        "post: {} after {:.2} s, {:.2} m; tension mean {:.0} N peak {:.0} N; RTF {:.1}",
        r.outcome,
        r.time_s,
        r.distance_m,
        r.hitch_tension_n.mean,
        r.hitch_tension_n.peak,
        r.time_s / wall
    );
    assert_eq!(r.outcome, "arrived");
    assert!(r.final_x_m >= 24.0 && r.hitch_tension_n.mean > 0.0 && r.energy_j > 0.0);
}

/// On a flat dry-sand beach, once steady the hitch carries the pipeline's Coulomb friction
/// μ·m·g (its drag in air is negligible at 1 m/s).
#[test]
fn steady_tension_on_dry_sand_is_mu_times_pipeline_weight() {
    let dir = tempfile::tempdir().unwrap();
    let beach = dir.path().join("dry.toml");
    std::fs::write(
        &beach,
        "name = \"dry-flat\"\nwater_level_m = 0.0\nwidth_m = 12.0\n\
         profile = [[0.0, 1.0], [80.0, 1.0]]\n\n\
         [[zones]]\nname = \"dry-sand\"\nsoil = \"dry-sand\"\nfrom_x_m = 0.0\n",
    )
    .unwrap();
    let text = shipped_text()
        .replace("start_x_m = 6.0", "start_x_m = 35.0")
        .replace("target_x_m = 24.0", "target_x_m = 50.0")
        .replace(
            "cell_m = 0.1",
            &format!("cell_m = 0.1\nbeach = {:?}", beach),
        );
    let m = MissionFile::parse(&text, Path::new("dry.toml")).unwrap();
    let out = run(&m, "post");
    let Results::BeachTow(r) = &out.results else {
        panic!("not a beach-tow result")
    };
    assert_eq!(r.outcome, "arrived");
    let p = m.beach_tow.as_ref().unwrap().pipeline.spec();
    let expected = p.friction * p.mass_kg() * terrain::GRAVITY;
    // Steady: the second half of the run.
    let samples = &out.traces[0].samples;
    let steady = &samples[samples.len() / 2..];
    let tension = steady.iter().map(|s| s.hitch_tension_n).sum::<f64>() / steady.len() as f64;
    println!(
        "dry sand: tension {tension:.0} N, mu W {expected:.0} N, ratio {:.3}",
        tension / expected
    );
    assert!((tension / expected - 1.0).abs() < 0.10);
}

fn mission_error(text: &str) -> String {
    MissionFile::parse(text, Path::new("bad.toml"))
        .unwrap_err()
        .to_string()
}

#[test]
fn bad_beach_tow_files_name_the_file_and_field() {
    let good = shipped_text();
    let e = mission_error(&good.replace("stall_s = 3.0", "stall_s = 3.0\nspeed = 2"));
    assert!(e.contains("bad.toml") && e.contains("speed"), "{e}");
    let e = mission_error(&good.replace("stall_slip = 0.6", "stall_slip = 1.5"));
    assert!(e.contains("bad.toml") && e.contains("stall_slip"), "{e}");
    let e = mission_error(&good.replace("segments = 20", "segments = 0"));
    assert!(e.contains("bad.toml") && e.contains("segments"), "{e}");
    let e = mission_error(&good.replace("target_x_m = 24.0", "target_x_m = 0.0"));
    assert!(e.contains("target_x_m"), "{e}");
    let i = good.find("[beach_tow]").unwrap();
    let e = mission_error(&good[..i]);
    assert!(e.contains("needs a [beach_tow] section"), "{e}");
}
