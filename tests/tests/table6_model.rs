//! Regression: the analytic model with the calibrated beach sand reproduces the paper's Table 6.
//!
//! Tolerances are the terramechanics issue's: ground pressure within 1 Pa, drawbar pulls
//! within 5 %, gradabilities within 1°, the three deltas within 5 percentage points.

use missions::calibration::{Calibration, Targets};
use missions::fit::{self, Objective};
use missions::table6;

fn model() -> table6::Table6 {
    table6::model(&Calibration::builtin().unwrap()).unwrap()
}

#[test]
fn ground_pressure_within_one_pascal() {
    let m = model();
    assert!(
        (m.ground_pressure_pa.pre - 56_689.0).abs() <= 1.0,
        "{}",
        m.ground_pressure_pa.pre
    );
    assert!(
        (m.ground_pressure_pa.post - 33_807.0).abs() <= 1.0,
        "{}",
        m.ground_pressure_pa.post
    );
    // The paper prints −4.04 %; its own two values give −40.4 %.
    assert!((m.deltas().ground_pressure_pre_post - (-40.36)).abs() < 0.01);
}

#[test]
fn drawbar_pulls_within_five_percent() {
    let dp = model().drawbar_pull_n;
    for (name, got, paper) in [
        ("pre", dp.pre, 2526.0),
        ("mid", dp.mid, 3315.0),
        ("post", dp.post, 3937.0),
    ] {
        let err = (got / paper - 1.0).abs();
        assert!(
            err <= 0.05,
            "{name}: model {got:.1} N vs paper {paper} N ({:.2} %)",
            err * 100.0
        );
    }
}

#[test]
fn gradabilities_within_one_degree() {
    let g = model().max_gradability_deg;
    assert!((g.pre - 15.0).abs() <= 1.0, "pre {:.3}°", g.pre);
    assert!((g.post - 23.6).abs() <= 1.0, "post {:.3}°", g.post);
}

#[test]
fn table6_deltas_within_five_points() {
    uatv_tests::assert_paper_deltas(&model(), "model");
}

#[test]
fn calibration_reproduces_the_committed_preset() {
    let targets = Targets::builtin().unwrap();
    let fit = fit::calibrate(&targets, None, 48, Objective::Minimax).unwrap();
    let committed = Calibration::builtin().unwrap();
    let s = committed.soil.spec();
    let rel = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1e-12);
    assert!(
        rel(fit.soil.cohesion_pa, s.cohesion_pa),
        "re-run `uatv calibrate`: c {} vs {}",
        fit.soil.cohesion_pa,
        s.cohesion_pa
    );
    assert!(rel(fit.soil.friction_angle_deg, s.friction_angle_deg));
    assert!(rel(fit.soil.shear_modulus_k_m, s.shear_modulus_k_m));
    assert!(rel(fit.soil.kc, s.kc) && rel(fit.soil.kphi, s.kphi) && rel(fit.soil.n, s.n));
    assert!(rel(fit.grouser_base_m, committed.grouser_base_m));
    assert!(rel(fit.operating_slip, committed.operating_slip));
    assert!(
        fit.max_normalised_residual <= 1.0,
        "a Table 6 figure is out of tolerance: {:?}",
        fit.normalised_residuals
    );
}

#[test]
fn least_squares_fit_is_deterministic_and_reports_every_residual() {
    let targets = Targets::builtin().unwrap();
    let a = fit::calibrate(&targets, None, 8, Objective::LeastSquares).unwrap();
    let b = fit::calibrate(&targets, None, 8, Objective::LeastSquares).unwrap();
    assert_eq!(
        serde_json::to_string(&a).unwrap(),
        serde_json::to_string(&b).unwrap()
    );
    assert_eq!(a.residuals.len(), fit::RESIDUALS.len());
    // Each normalised residual is its raw residual over the tolerance.
    let dp_pre = a.residuals["drawbar_pull_pre"] / (2526.0 * 0.05);
    assert!((a.normalised_residuals["drawbar_pull_pre"] - dp_pre).abs() < 1e-12);
    // The fit stays within the bounds of the target file.
    let b = &targets.bounds;
    assert!(a.soil.cohesion_pa >= b.cohesion_pa[0] && a.soil.cohesion_pa <= b.cohesion_pa[1]);
    assert!(a.soil.n >= b.n[0] && a.soil.n <= b.n[1]);
}

#[test]
fn joint_fit_reproduces_the_shipped_joint_sand_and_scores_each_drag() {
    use missions::fit::Joint;
    use missions::shoe_targets::ShoeTargets;
    let targets = Targets::builtin().unwrap();
    let shoes = ShoeTargets::builtin().unwrap();
    // Table 2's repeated 15 mm / 100 mm / 0° / 1000 N shoe counts once: 12 rows, 10 drags.
    assert_eq!(shoes.rows.len(), 10);
    let joint = Joint {
        shoes: &shoes,
        tolerance_rel: targets.tolerance.shoe_thrust_rel,
    };
    let fit = fit::calibrate(&targets, Some(joint), 48, Objective::Minimax).unwrap();
    assert_eq!(fit.residuals.len(), fit::RESIDUALS.len() + 10);
    assert_eq!(fit.shoe_rows.len(), 10);
    // d fits every drag's pitch: 90 mm at 60° leaves 45 mm.
    assert!(
        fit.grouser_base_m <= 0.045 + 1e-12,
        "{}",
        fit.grouser_base_m
    );
    // Each drag's residual is (analytic − DEM)/(15 % DEM), recomputed independently here.
    let soil = terrain::Soil::new(fit.soil.clone()).unwrap();
    let again = shoes.analytic_thrusts(&soil, fit.grouser_base_m).unwrap();
    for ((row, t), target) in fit.shoe_rows.iter().zip(&again).zip(&shoes.rows) {
        assert!((row.analytic_thrust_n - t).abs() < 1e-9);
        let r = (t - target.dem_thrust_n) / (0.15 * target.dem_thrust_n);
        assert!((fit.normalised_residuals[&row.name] - r).abs() < 1e-12);
    }
    // The shipped preset and calibration are this fit (regenerate with `uatv calibrate --joint`).
    let shipped = Calibration::resolve("joint-sand").unwrap();
    let s = shipped.soil.spec();
    for (name, a, b) in [
        ("c", s.cohesion_pa, fit.soil.cohesion_pa),
        ("phi", s.friction_angle_deg, fit.soil.friction_angle_deg),
        ("K", s.shear_modulus_k_m, fit.soil.shear_modulus_k_m),
        ("kc", s.kc, fit.soil.kc),
        ("kphi", s.kphi, fit.soil.kphi),
        ("n", s.n, fit.soil.n),
        ("d", shipped.grouser_base_m, fit.grouser_base_m),
    ] {
        assert!((a / b - 1.0).abs() < 1e-9, "{name}: shipped {a}, fit {b}");
    }
}

#[test]
fn joint_fit_drags_refuse_a_report_without_plates_and_bad_rows() {
    use missions::shoe_targets::ShoeTargets;
    let dir = tempfile::tempdir().unwrap();
    let good: serde_json::Value = serde_json::from_str(include_str!(
        "../../assets/calibration/dem-shoe-table2.json"
    ))
    .unwrap();
    let write = |name: &str, v: &serde_json::Value| {
        let p = dir.path().join(name);
        std::fs::write(&p, v.to_string()).unwrap();
        p
    };
    let mut no_plate = good.clone();
    no_plate.as_object_mut().unwrap().remove("plate_mm");
    let e = ShoeTargets::load(&write("a.json", &no_plate))
        .unwrap_err()
        .to_string();
    assert!(e.contains("a.json") && e.contains("plate_mm"), "{e}");
    let mut bad_row = good.clone();
    bad_row["rows"][3]["dem_thrust_n"] = serde_json::json!(-1.0);
    let e = ShoeTargets::load(&write("b.json", &bad_row))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("rows[3].dem_thrust_n") && e.contains("> 0"),
        "{e}"
    );
    let e = ShoeTargets::load(&dir.path().join("missing.json"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("missing.json"), "{e}");
}
