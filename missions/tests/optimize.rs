//! Track design optimisation: feasibility, optimality against Table 5, cross-check, determinism.

use missions::calibration::Calibration;
use missions::optimize::search::{Algo, optimize};
use missions::optimize::woa::WoaSettings;
use missions::optimize::{TrackProblem, default_max_ground_pressure};
use terrain::constraints::PowerLimit;
use vehicle_models::design_space::TABLE4;

fn problem() -> TrackProblem {
    TrackProblem {
        calibration: Calibration::builtin().unwrap(),
        space: TABLE4,
        power: PowerLimit::default(),
        weight_n: 10_000.0,
        max_ground_pressure_pa: default_max_ground_pressure(),
    }
}

const SETTINGS: WoaSettings = WoaSettings {
    whales: 30,
    iterations: 500,
    seed: 1,
};

#[test]
fn optimum_is_feasible_beats_table5_and_agrees_with_the_grid() {
    let (r, histories) = optimize(&problem(), Algo::Woa, &SETTINGS, 4).unwrap();
    assert!(
        r.constraints.values().all(|c| c.satisfied),
        "{:?}",
        r.constraints
    );
    assert_eq!(r.constraints.len(), 4);
    assert!(r.table5.feasible);
    assert!(
        r.drawbar_pull_n >= r.table5.drawbar_pull_n,
        "optimum {} N < Table 5 {} N",
        r.drawbar_pull_n,
        r.table5.drawbar_pull_n
    );
    assert!(
        r.cross_check.agrees,
        "WOA {} N vs grid {} N",
        r.drawbar_pull_n, r.cross_check.drawbar_pull_n
    );
    // Every bound is respected.
    let o = &r.optimum;
    assert!(
        o.track_width_mm <= 340.0 && o.track_length_mm <= 870.0 && o.grouser_spacing_mm >= 50.0
    );
    // The best-so-far never gets worse.
    assert!(histories.iter().all(|h| h.windows(2).all(|w| w[1] >= w[0])));
}

#[test]
fn same_seed_same_optimum_bit_for_bit() {
    let a = optimize(&problem(), Algo::Woa, &SETTINGS, 2).unwrap().0;
    let b = optimize(&problem(), Algo::Woa, &SETTINGS, 2).unwrap().0;
    assert_eq!(a.optimum, b.optimum);
    assert_eq!(a.drawbar_pull_n.to_bits(), b.drawbar_pull_n.to_bits());
}

#[test]
fn infeasible_designs_score_below_feasible_ones() {
    let p = problem();
    // A 100 mm wide track exceeds the ground-pressure limit (10 kN/(0.1·0.87) = 115 kPa).
    let narrow = [100.0, 870.0, 10.0, 120.0, 10.0];
    let e = p.evaluate(&narrow);
    assert!(!e.feasible && !e.constraints["ground_pressure"].satisfied);
    assert!(p.fitness(&narrow) < 0.0);
    // 75 mm grousers on 50 mm spacing violate eq 30: 2·75/tan(45° − φ/2) ≫ 50 mm.
    let tall = [340.0, 870.0, 75.0, 50.0, 0.0];
    assert!(!p.evaluate(&tall).constraints["grouser_height_eq30"].satisfied);
    assert!(p.fitness(&tall) < p.fitness(&[340.0, 870.0, 4.0, 113.0, 17.0]));
}
