//! The drawbar-pull rig (slips 0 to 0.9) and the grade climb, pre and post, at the shipped
//! missions' step on every soil preset and on further terrains of Wong's Table 2.3
//! (`assets/soils/wong/`): no divergence, steady windows, and the analytic model's drawbar pull
//! and gradability.

use std::path::PathBuf;

use missions::calibration::Calibration;
use missions::mission::results::Results;
use missions::mission::runner;
use missions::mission::spec::{Mission, MissionFile, assets_dir};
use missions::progress::Silent;
use rayon::prelude::*;

/// Largest normal-load variation allowed in a measurement window (standard deviation / mean).
const CV_LIMIT: f64 = 0.02;
/// Drawbar pull against the model: 3 % of the model's value, and where the pull is a small
/// difference of large terms (DP = H − R near zero: clay, pre, slip 0.05 gives −58 N) at least
/// 0.5 % of the model's gross thrust H, so that a vanishing denominator does not judge it.
const DP_TOLERANCE: f64 = 0.03;
const DP_THRUST_FLOOR: f64 = 0.005;
/// Maximum gradability against the model, degrees.
const GRADE_TOLERANCE_DEG: f64 = 0.5;

/// Every soil preset by name and every Wong terrain file by path.
fn soils() -> Vec<String> {
    let mut all: Vec<String> = terrain::soil::PRESET_NAMES
        .iter()
        .map(|s| s.to_string())
        .collect();
    let dir = assets_dir().join("../soils/wong");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    assert!(files.len() >= 12, "{}", dir.display());
    all.extend(files.iter().map(|p| p.display().to_string()));
    all
}

/// Slips of the rig: the shipped mission's 0.05–0.7 and the ends of the range, 0 and 0.9.
const SLIPS: [f64; 10] = [0.0, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.9];

/// A soil so soft that the model refuses the pre vehicle before anything runs, its static
/// sinkage (eq 1 at W/(bL)) deeper than the belly clearance: the Bekker law the DEM sand gave
/// before the rolling fix of 17 Dec (README, *The rolling resistance and the time step*),
/// which sinks pre 0.27 m. No shipped soil does this since.
const SOFT_SAND: &str = r#"
name = "soft-sand"
source = "test: the pre-fix DEM sand"
cohesion_pa = 5466.0
friction_angle_deg = 12.7
shear_modulus_k_m = 0.015
kc = 17411.0
kphi = 31244.0
n = 0.378
bulk_density_kg_m3 = 1639.0
"#;

/// The mission `name` on `soil` with `vehicle`, as `uatv run` would start it.
fn start(name: &str, soil: &str, vehicle: &str) -> Result<runner::Outcome, missions::Error> {
    start_at(name, soil, vehicle, None)
}

/// [`start`] with the mission's step replaced by `dt_s`, s.
fn start_at(
    name: &str,
    soil: &str,
    vehicle: &str,
    dt_s: Option<f64>,
) -> Result<runner::Outcome, missions::Error> {
    let mut m = MissionFile::load(&assets_dir().join(name)).unwrap();
    m.soil = Some(soil.to_string());
    if let Some(dt) = dt_s {
        m.sim.dt_s = dt;
    }
    if let Mission::DrawbarPull(d) = &mut m.mission {
        d.slips = SLIPS.to_vec();
    }
    let cal = Calibration::builtin().unwrap();
    let v = missions::mission::vehicle(vehicle).unwrap();
    runner::run(&m, v, &cal, &Silent)
}

fn outcome(name: &str, soil: &str, vehicle: &str) -> Results {
    outcome_at(name, soil, vehicle, None)
}

fn outcome_at(name: &str, soil: &str, vehicle: &str, dt_s: Option<f64>) -> Results {
    let out = start_at(name, soil, vehicle, dt_s).unwrap();
    assert!(
        out.error.is_none(),
        "{name} {soil} {vehicle}: {:?}",
        out.error
    );
    out.results
}

/// Every soil with pre and post.
fn cases() -> Vec<(String, &'static str)> {
    soils()
        .into_iter()
        .flat_map(|s| [(s.clone(), "pre"), (s, "post")])
        .collect()
}

#[test]
fn a_soil_that_immobilises_the_vehicle_is_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("soft-sand.toml");
    std::fs::write(&file, SOFT_SAND).unwrap();
    let soil = file.to_str().unwrap();
    for mission in ["drawbar-pull.toml", "grade-climb.toml"] {
        let e = start(mission, soil, "pre")
            .err()
            .unwrap_or_else(|| panic!("{mission} on the soft sand with pre ran"))
            .to_string();
        assert!(e.contains("soft-sand") && e.contains("immobilised"), "{e}");
    }
}

#[test]
fn drawbar_pull_is_steady_and_the_models_on_every_soil() {
    let failures: Vec<String> = cases()
        .par_iter()
        .flat_map(|(soil, vehicle)| {
            let drawbar = |dt_s| {
                let Results::DrawbarPull(r) = outcome_at("drawbar-pull.toml", soil, vehicle, dt_s)
                else {
                    panic!("not a drawbar result")
                };
                r
            };
            let shipped = drawbar(None);
            let bad = drawbar_misses(soil, vehicle, &shipped);
            // A soil too stiff for the shipped step is warned of, with the step that keeps
            // Bekker's sinkage, or where none does (Bekker's below what the f32 pose resolves)
            // the step that gives the least (the runner's `toe_warning`). Where the shipped
            // step misses the model, that advice is what the test holds the sim to: at the
            // advised step the model must be met (joint-sand with pre: 99 N below it at 4 ms;
            // Bekker's 7.9 µm is under the rig's 15.3 µm, advice 1.25 ms, within 0.2 % there).
            // The shipped step's misses are kept when there is no such advice.
            match advised_step(&shipped.warnings) {
                Some(dt) if !bad.is_empty() => drawbar_misses(soil, vehicle, &drawbar(Some(dt)))
                    .into_iter()
                    .map(|m| format!("{m} (at the advised dt_s = {dt:.2e} s)"))
                    .collect(),
                _ => bad,
            }
        })
        .collect();
    assert!(failures.is_empty(), "{failures:#?}");
}

/// The step the runner's warning gives for a soil too stiff for the mission's step, s
/// ("… dt_s ≤ 8.98e-4 s keeps Bekker's sinkage", "… dt_s ≤ 1.25e-3 s gives the least"), if
/// it warned.
fn advised_step(warnings: &[String]) -> Option<f64> {
    warnings.iter().find_map(|w| {
        let rest = w.split("dt_s ≤ ").nth(1)?;
        rest.split(' ').next()?.parse().ok()
    })
}

/// Where a drawbar-pull sweep on `soil` with `vehicle` is unsteady or misses the model.
fn drawbar_misses(
    soil: &str,
    vehicle: &str,
    r: &missions::mission::results::DrawbarResults,
) -> Vec<String> {
    let mut bad = Vec::new();
    assert_eq!(r.normal_load_cv.len(), r.dp_slip_curve.len());
    let soil_model = terrain::Soil::resolve(soil).unwrap();
    let cal = Calibration::builtin().unwrap();
    let geometry = vehicle_models::TrackDesign::by_name(vehicle)
        .unwrap()
        .geometry(cal.grouser_base_m)
        .unwrap();
    // Where the motors cannot hold the imposed slip (their torque or power limit, as on
    // the hard clays: the rig warns), the belts slow through the window and the slip is
    // not steady: the model's assumption does not hold, and only steadiness is checked.
    for ((s, i), cv) in r
        .dp_slip_curve
        .iter()
        .zip(&r.measured_slip)
        .zip(&r.normal_load_cv)
    {
        if *cv > CV_LIMIT {
            bad.push(format!("{soil} {vehicle} i {}: cv {cv:.4}", s[0]));
        }
        if (i - s[0]).abs() > 0.01 {
            assert!(r.warnings.iter().any(|w| w.contains("drivetrain")));
            continue;
        }
        // At zero slip the model counts the grouser and flank thrust (F2 + F3) in full;
        // the sim mobilises it with the shear displacement, so there is none without
        // slip: the model's assumption does not hold, and only steadiness is checked.
        if s[0] == 0.0 {
            continue;
        }
        let op = terrain::performance::Operating::new(10_000.0, *i, 0.0).unwrap();
        let model = terrain::performance::evaluate(&soil_model, &geometry, &op);
        let allowed = (DP_TOLERANCE * model.drawbar_pull_n.abs()).max(DP_THRUST_FLOOR * model.h_n);
        if (s[1] - model.drawbar_pull_n).abs() > allowed {
            bad.push(format!(
                "{soil} {vehicle} i {}: sim {:.1} N, model {:.1} N",
                s[0], s[1], model.drawbar_pull_n
            ));
        }
    }
    if r.warnings.iter().any(|w| w.contains("not a steady result")) {
        bad.push(format!("{soil} {vehicle}: {:?}", r.warnings));
    }
    bad
}

#[test]
fn gradability_is_steady_and_the_models_on_every_soil() {
    let failures: Vec<String> = cases()
        .par_iter()
        .filter_map(|(soil, vehicle)| {
            let Results::GradeClimb(r) = outcome("grade-climb.toml", soil, vehicle) else {
                panic!("not a grade result")
            };
            let cv = r.normal_load_cv.iter().copied().fold(0.0, f64::max);
            // Where the vehicle climbs the mission's steepest ramp (the hard clays), the figure is
            // a lower bound: the model must then not give less.
            let ok = r.max_gradability_deg.is_some_and(|sim| {
                if r.limited_by_ramps {
                    r.model_max_gradability_deg >= sim
                } else {
                    (sim - r.model_max_gradability_deg).abs() <= GRADE_TOLERANCE_DEG
                }
            }) && cv <= CV_LIMIT;
            (!ok).then(|| {
                format!(
                    "{soil} {vehicle}: sim {:?}°, model {:.2}°, worst cv {cv:.4}, warnings {:?}",
                    r.max_gradability_deg, r.model_max_gradability_deg, r.warnings
                )
            })
        })
        .collect();
    assert!(failures.is_empty(), "{failures:#?}");
}
