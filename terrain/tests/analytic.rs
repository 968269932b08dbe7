//! The paper's model against independent hand calculations.
//!
//! Test soil: c = 1 kPa, φ = 30°, K = 20 mm, kc = 1000 N/m², kφ = 1 MN/m³, n = 1,
//! ρ = 1600 kg/m³ (γ = 1600 · 9.80665 = 15 690.64 N/m³). Test track: b = 0.3 m, L = 0.6 m,
//! h = 20 mm, l = 100 mm, α = 30°, d = 20 mm, W = 9 kN, i = 0.2. n = 1 and φ = 30° make the
//! arithmetic checkable by hand: tan 30° = 0.577 350, Kp = tan² 60° = 3.

use terrain::performance::{self, Operating};
use terrain::soil::SoilSpec;
use terrain::{Soil, TrackGeometry, bekker, earth_pressure, grouser, resistance, shear, track};

fn soil() -> Soil {
    Soil::new(SoilSpec {
        name: "hand".into(),
        source: "test".into(),
        cohesion_pa: 1000.0,
        friction_angle_deg: 30.0,
        shear_modulus_k_m: 0.02,
        kc: 1000.0,
        kphi: 1.0e6,
        n: 1.0,
        bulk_density_kg_m3: 1600.0,
        hump_shear: None,
    })
    .unwrap()
}

fn track_geometry() -> TrackGeometry {
    TrackGeometry::from_mm_deg(300.0, 600.0, 20.0, 100.0, 30.0, 20.0).unwrap()
}

fn close(actual: f64, expected: f64, rel: f64) {
    assert!(
        (actual - expected).abs() <= rel * expected.abs(),
        "got {actual}, expected {expected} (rel tol {rel})"
    );
}

const W: f64 = 9000.0;
const SLIP: f64 = 0.2;

#[test]
fn bekker_pressure_and_sinkage() {
    // kc/b + kφ = 1000/0.3 + 1e6 = 1 003 333.33; p = W/(bL) = 9000/0.18 = 50 000 Pa;
    // n = 1 so z = p/(kc/b + kφ) = 0.049 833 9 m.
    let s = soil();
    close(bekker::stiffness(&s, 0.3), 1_003_333.333, 1e-9);
    close(
        track::ground_pressure(&track_geometry(), W),
        50_000.0,
        1e-12,
    );
    close(bekker::sinkage(&s, 0.3, 50_000.0), 0.049_833_887, 1e-7);
    close(bekker::pressure(&s, 0.3, 0.049_833_887), 50_000.0, 1e-7);
    // Eq 2: p₂ = 1 003 333.33 · (0.033 223 + 0.02) = 53 400 Pa.
    close(
        bekker::grouser_tip_pressure(&s, 0.3, 0.033_222_591, 0.02),
        53_400.0,
        1e-7,
    );
}

#[test]
fn janosi_hanamoto_shear() {
    // τ = (1000 + 50 000 · 0.577 35)(1 − e^(−10/20)) = 29 867.51 · 0.393 469 = 11 751.9 Pa.
    let s = soil();
    close(
        shear::stress(&s, 50_000.0, 0.010),
        29_867.513 * 0.393_469_34,
        1e-7,
    );
    // Mean over L at iL/K = 0.2·0.6/0.02 = 6: 1 − (1 − e^−6)/6 = 0.833 746 46.
    close(shear::mean_mobilisation(&s, 0.6, 0.2), 0.833_746_46, 1e-8);
    assert_eq!(shear::mean_mobilisation(&s, 0.6, 0.0), 0.0);
}

#[test]
fn rankine_and_terzaghi_factors() {
    close(
        earth_pressure::rankine_passive(30f64.to_radians()),
        3.0,
        1e-12,
    );
    // A passive wedge 0.1 m deep at φ = 30° fails on a plane at 30° to the horizontal: it
    // reaches 0.1/tan 30° = 0.173 205 m ahead.
    close(
        earth_pressure::rankine_passive_reach(0.1, 30f64.to_radians()),
        0.1 * 3f64.sqrt(),
        1e-12,
    );
    // Terzaghi's tabulated general-shear factors (Terzaghi 1943; e.g. Das, Principles of
    // Foundation Engineering, Table 3.1): φ = 30°: Nc 37.16, Nq 22.46; φ = 20°: Nc 17.69, Nq 7.44.
    let f30 = earth_pressure::terzaghi(30f64.to_radians());
    close(f30.nc, 37.16, 5e-4);
    close(f30.nq, 22.46, 5e-4);
    let f20 = earth_pressure::terzaghi(20f64.to_radians());
    close(f20.nc, 17.69, 5e-4);
    close(f20.nq, 7.44, 5e-4);
    // Coduto's Nγ at 30°: 2(22.456 + 1)·0.577 35/(1 + 0.4 sin 120°) = 27.085/1.346 41 = 20.116.
    close(f30.ngamma, 20.116, 5e-4);
    // Local shear at φ = 30°: tan φ′ = 0.384 90, φ′ = 21.0517°.
    close(
        earth_pressure::local_shear_angle(30f64.to_radians()).to_degrees(),
        21.051_72,
        1e-6,
    );
}

#[test]
fn track_thrust_terms() {
    let (s, g) = (soil(), track_geometry());
    // F1 = (bLc + W tan φ)·0.833 746 = (180 + 5196.152)·0.833 746 = 4482.348 N (eq 21).
    close(track::base_shear(&s, &g, W, SLIP), 4482.348, 1e-6);
    // F2 = (½·0.3·15 690.64·0.02²·3 + 9000·0.02·3/0.6 + 1000·0.02·0.3·tan 30°)(1 + 6·0.0493)
    //    = (2.824 + 900 + 3.464)·1.2958 = 1174.369 N (eq 22).
    close(track::grouser_thrust(&s, &g, W), 1174.3685, 1e-6);
    // F3 = 9000·0.02/(π·0.3)·atan(0.02/0.3) = 190.986·0.066 568 = 12.7136 N (eq 23).
    close(track::flank_shear(&g, W), 12.713_58, 1e-6);
    let [f1, f2, f3, h] = track::thrust(&s, &g, W, SLIP);
    close(h, f1 + f2 + f3, 1e-15);
}

#[test]
fn resistances() {
    let (s, g) = (soil(), track_geometry());
    let z = 0.049_833_887;
    // φ′ = 21.05°: Nq′ = 8.3098, Nc′ = (Nq′ − 1)/tan φ′ = 18.991, Nγ′ = 5.1265;
    // K′pc = (18.991 − 0.3849)·cos²φ′ = 16.2056, K′pγ = (2·5.1265/0.3849 + 1)·cos²φ′ = 24.0720;
    // F_rb = 0.3(0.67·1000·z·16.2056 + 0.5·z²·15 690.64·24.0720) = 303.025 N (eq 26).
    close(resistance::bulldozing(&s, 0.3, z), 303.0254, 1e-5);
    // d/(l cos α) = 0.02/(0.1·0.866 03) = 0.230 940;
    // F_rc = (1000 + 1e6·0.3)/2·[z²(1 − 0.230 94) + 0.230 94(z + 0.02)²] = 456.939 N (eq 27).
    close(g.grouser_tip_fraction(), 0.230_940_1, 1e-7);
    close(resistance::compaction(&s, &g, z), 456.9388, 1e-5);
    close(resistance::rolling(W, 0.0), 1350.0, 1e-12);
    close(resistance::grade(W, 30f64.to_radians()), 4500.0, 1e-12);
}

#[test]
fn drawbar_pull_and_gradability() {
    let (s, g) = (soil(), track_geometry());
    let op = Operating::new(W, SLIP, 0.0).unwrap();
    // DP = 4482.348 + 1174.369 + 12.714 − 456.939 − 303.025 − 1350 = 3559.466 N (eq 28).
    let b = performance::evaluate(&s, &g, &op);
    close(b.drawbar_pull_n, 3559.466, 1e-6);
    close(
        b.drawbar_pull_n,
        b.h_n - b.compaction_n - b.bulldozing_n - b.rolling_n - b.grade_n,
        1e-14,
    );
    // Bisection on DP(θ) with W cos θ in every load term (independent script): 21.8429°.
    let theta = performance::max_gradability(&s, &g, W, SLIP).unwrap();
    close(theta.to_degrees(), 21.8429, 1e-5);
    let at = |t: f64| performance::drawbar_pull(&s, &g, &Operating::new(W, SLIP, t).unwrap());
    assert!(
        at(theta).abs() < 1e-6,
        "DP at the gradability is {}",
        at(theta)
    );
    assert!(at(theta - 0.01) > 0.0 && at(theta + 0.01) < 0.0);
}

#[test]
fn gradability_is_zero_when_the_track_cannot_pull_on_the_flat() {
    let s = soil();
    // No grousers, tiny slip: F1 ≈ 0, so DP(0) = −W f < 0.
    let g = TrackGeometry::from_mm_deg(300.0, 600.0, 0.0, 100.0, 0.0, 0.0).unwrap();
    assert_eq!(performance::max_gradability(&s, &g, W, 1e-9).unwrap(), 0.0);
}

#[test]
fn single_shoe_terms() {
    // Shoe b = 0.3 m, l = 0.1 m, h = 20 mm, α = 0, d = 20 mm, w = 1000 N, i = 1.
    // p = 1000/0.03 = 33 333.3 Pa, z = 0.033 222 6 m, p₂ = 1 003 333.3·0.053 222 6 = 53 400 Pa.
    let s = soil();
    let shoe = TrackGeometry::from_mm_deg(300.0, 100.0, 20.0, 100.0, 0.0, 20.0).unwrap();
    let t = grouser::shoe_thrust(&s, &shoe, 1000.0, 1.0);
    close(t.pressure_pa, 1000.0 / 0.03, 1e-12);
    close(t.sinkage_m, 0.033_222_59, 1e-7);
    // T1 = 0.3·0.08·(1000 + 33 333.3·0.577 35)·(1 − (1 − e^−4)/4) = 0.024·20 245.0·0.754 579 = 366.635 N.
    close(t.t1, 366.635, 1e-5);
    // T2 = 0.3·0.02·(1000 + 53 400·0.577 35)·e^−1 = 0.006·31 830.4·0.367 879 = 70.2587 N.
    close(t.t2, 70.2587, 1e-5);
    // T3 + T4 = 1000·0.02/(π·0.3)·atan(0.0667) = 1.412 62 N (eq 13).
    close(t.t3_t4, 1.412_62, 1e-5);
    // T5 = ½·0.3·15 690.64·0.0004·3 + 0.3·0.02·33 333.3·3 + 0 = 2.8243 + 600 = 602.824 N (eq 17).
    close(t.t5, 602.8243, 1e-6);
    close(t.thrust_n, 1041.1306, 1e-6);
    // b[(l − d)p + d p₂] = 0.3(0.08·33 333.3 + 0.02·53 400) = 1120.4 N.
    close(t.equilibrium_load_n, 1120.4, 1e-9);
}
