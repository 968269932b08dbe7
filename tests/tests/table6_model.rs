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
