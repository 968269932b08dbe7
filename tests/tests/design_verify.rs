//! The optimiser's `--verify` and full-vehicle sweeps: the simulated vehicle agrees with the
//! analytic model for designs other than the three shipped ones.

use std::path::Path;

use missions::calibration::Calibration;
use missions::mission::table6::verify_design;
use missions::sweep::{self, Mode, Plan, Shard};
use terrain::performance::{self, Operating};
use vehicle_models::TrackDesign;

fn analytic(cal: &Calibration, d: &TrackDesign) -> (f64, f64) {
    let g = d.geometry(cal.grouser_base_m).unwrap();
    let op = Operating::new(10_000.0, cal.operating_slip, 0.0).unwrap();
    let dp = performance::drawbar_pull(&cal.soil, &g, &op);
    let grade = performance::max_gradability(&cal.soil, &g, 10_000.0, cal.operating_slip).unwrap();
    (dp, grade.to_degrees())
}

#[test]
fn optimum_design_verified_in_the_full_vehicle() {
    let cal = Calibration::builtin().unwrap();
    // The analytic optimum of `uatv optimize` (README): 340 × 870 mm, 11.3 mm grousers at 150 mm, 4.6°.
    let optimum = TrackDesign {
        name: "optimum",
        width_mm: 340.0,
        length_mm: 870.0,
        grouser_height_mm: 11.3,
        grouser_spacing_mm: 150.0,
        v_angle_deg: 4.6,
    };
    let sim = verify_design(&optimum, optimum.name, &cal, &Default::default()).unwrap();
    let (sim_dp, sim_grade) = (sim.drawbar_pull_n, sim.max_gradability_deg);
    let (dp, grade) = analytic(&cal, &optimum);
    assert!(
        (sim_dp / dp - 1.0).abs() <= 0.03,
        "sim {sim_dp:.1} N vs model {dp:.1} N"
    );
    assert!(
        (sim_grade - grade).abs() <= 1.0,
        "sim {sim_grade:.2}° vs model {grade:.2}°"
    );
}

#[test]
fn vehicle_sweep_tracks_the_analytic_sweep() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/sweeps/vehicle-grouser.toml");
    let plan = Plan::load(&path).unwrap();
    assert_eq!(plan.mode, Mode::Vehicle);
    let sim = sweep::run(&plan, Shard { k: 1, n: 1 }, &Default::default(), || {}).unwrap();
    let model = sweep::run(
        &Plan {
            mode: Mode::Analytic,
            ..plan.clone()
        },
        Shard { k: 1, n: 1 },
        &Default::default(),
        || {},
    )
    .unwrap();
    assert_eq!(sim.rows.len(), 4);
    for (s, m) in sim.rows.iter().zip(&model.rows) {
        let (sd, md) = (s.drawbar_pull_n.unwrap(), m.drawbar_pull_n.unwrap());
        assert!(
            (sd / md - 1.0).abs() <= 0.03,
            "h {} mm: sim {sd:.1} N vs model {md:.1} N",
            s.inputs[2]
        );
        let (sg, mg) = (
            s.max_gradability_deg.unwrap(),
            m.max_gradability_deg.unwrap(),
        );
        assert!(
            (sg - mg).abs() <= 1.0,
            "h {} mm: sim {sg:.2}° vs model {mg:.2}°",
            s.inputs[2]
        );
    }
}

#[test]
fn vehicle_sweeps_refuse_other_loads() {
    let dir = tempfile::tempdir().unwrap();
    let text = include_str!("../../assets/sweeps/vehicle-grouser.toml")
        .replace("load_n = [10000.0]", "load_n = [5000.0]");
    let path = dir.path().join("plan.toml");
    std::fs::write(&path, text).unwrap();
    let e = Plan::load(&path).unwrap_err().to_string();
    assert!(e.contains("plan.toml") && e.contains("grid.load_n"), "{e}");
}
