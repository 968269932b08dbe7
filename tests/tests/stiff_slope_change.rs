//! A very stiff soil at a concave slope change: the post vehicle on the one-sand beach's
//! joint sand (Bekker sinkage micrometres, on the contact's linear toe at the shipped step)
//! crossing the rounded dune toe (x = 67–70 m, joint-dry-sand → joint-sand) without the
//! divergence detector stopping it, at the shipped 4 ms and at 2 ms. There each flat belt
//! bridges the bend on its two end stations only; before the belt kept its whole footprint in
//! its pass, an end station met its own cell as a finished rut and its load chattered.
//! And the same run at the smallest steps the mission file accepts: there the toe bounded by
//! the step alone was so stiff that one f32 spacing of the pose at the berm's height was 5 %
//! of the track's weight (0.5 ms), and the rounding of the pose chattered.

use std::path::Path;

use missions::calibration::Calibration;
use missions::mission::results::Results;
use missions::mission::runner;
use missions::mission::spec::{MissionFile, assets_dir};
use missions::progress::Silent;

/// The one-sand beach tow from the level berm (x = 58 m) over the dune toe at step `dt_s`, s:
/// how far it got, m, and its warnings, or the error that stopped it.
fn over_the_dune_toe(dt_s: f64) -> Result<(f64, Vec<String>), String> {
    let path = assets_dir().join("beach-tow-one-sand.toml");
    let beach = assets_dir().join("../terrain/beach-one-sand.toml");
    let mut text = std::fs::read_to_string(&path).unwrap();
    for (from, to) in [
        ("dt_s = 0.002", format!("dt_s = {dt_s}")),
        (
            "beach = \"../terrain/beach-one-sand.toml\"",
            format!("beach = {:?}", beach.to_str().unwrap()),
        ),
        ("start_m = [-20.0, 0.0]", "start_m = [58.0, 2.5]".into()),
        ("[[10.0, 2.5], [92.0, 2.5]]", "[[92.0, 2.5]]".into()),
        ("time_limit_s = 240.0", "time_limit_s = 20.0".into()),
        ("segments = 20", "segments = 4".into()),
    ] {
        assert!(text.contains(from), "the mission file has no `{from}`");
        text = text.replacen(from, &to, 1);
    }
    let m = MissionFile::parse(&text, Path::new("dune-toe.toml")).unwrap();
    let cal = Calibration::resolve("joint-sand").unwrap();
    let v = missions::mission::vehicle("post").unwrap();
    let out = runner::run_observed(&m, v, &cal, &Silent, &mut sim::Discard).unwrap();
    if let Some(e) = out.error {
        return Err(e.to_string());
    }
    match out.results {
        Results::BeachTow(r) => {
            println!("dt {dt_s} s: {} at x = {:.2} m", r.outcome, r.final_x_m);
            Ok((r.final_x_m, r.warnings))
        }
        _ => panic!("not a beach-tow result"),
    }
}

#[test]
fn joint_sand_crosses_the_dune_toe_at_4_ms_without_chatter() {
    let (x, warnings) = over_the_dune_toe(0.004).unwrap();
    assert!(x > 70.0, "{x}");
    // Both of the beach's joint sands sink micrometres by Bekker, below the toe at 4 ms and
    // below the f32 floor of the beach's heights: the run says so, with the zones, once a soil.
    assert_eq!(warnings.len(), 2, "{warnings:#?}");
    for (zones, soil) in [
        ("zones wet-sand, dune: joint-sand ", "joint-sand"),
        ("zone dry-sand: joint-dry-sand ", "joint-dry-sand"),
    ] {
        assert!(
            warnings
                .iter()
                .any(|w| w.starts_with(zones) && w.contains("too stiff for the f32 pose")),
            "{soil}: {warnings:#?}"
        );
    }
}

#[test]
fn joint_sand_crosses_the_dune_toe_at_2_ms_without_chatter() {
    let (x, _) = over_the_dune_toe(0.002).unwrap();
    assert!(x > 70.0, "{x}");
}

#[test]
fn joint_sand_runs_at_the_smallest_steps_without_chatter() {
    // Before the toe was bounded by the f32 pose's resolution the whole one-sand tow stopped
    // as diverged at 1 ms (x = 64.0 m, on the berm) and 0.5 ms (x = 21.3 m).
    for dt_s in [0.0005, 0.0001] {
        let (x, _) = over_the_dune_toe(dt_s).unwrap();
        assert!(x > 70.0, "dt {dt_s}: {x}");
    }
}
