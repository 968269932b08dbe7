//! Limits and trends of the paper's model over random soils and tracks (proptest).

use proptest::prelude::*;
use terrain::constraints;
use terrain::soil::SoilSpec;
use terrain::{GrouserGeometry, Soil, TrackGeometry, bekker, track};

fn soil_strategy() -> impl Strategy<Value = Soil> {
    (
        0.0..5000.0,
        20.0..42.0,
        0.005..0.05,
        0.0..1e5,
        1e5..2e7,
        0.5..1.5,
    )
        .prop_map(|(c, phi, k, kc, kphi, n)| {
            Soil::new(SoilSpec {
                name: "random".into(),
                source: "proptest".into(),
                cohesion_pa: c,
                friction_angle_deg: phi,
                shear_modulus_k_m: k,
                kc,
                kphi,
                n,
                bulk_density_kg_m3: 1638.0,
                hump_shear: None,
            })
            .unwrap()
        })
}

fn track_strategy() -> impl Strategy<Value = TrackGeometry> {
    (0.1..0.6, 0.3..1.5, 0.0..0.03, 0.05..0.15, 0.0..60.0).prop_map(|(b, l, h, s, v)| {
        TrackGeometry::new(
            b,
            l,
            GrouserGeometry {
                height_m: h,
                spacing_m: s,
                v_angle_rad: f64::to_radians(v),
                base_m: 0.2 * s,
            },
        )
        .unwrap()
    })
}

proptest! {
    #[test]
    fn base_shear_vanishes_at_zero_slip(s in soil_strategy(), g in track_strategy(), w in 1e3..2e4) {
        let full = g.contact_area() * s.cohesion() + w * s.friction_angle().tan();
        prop_assert_eq!(track::base_shear(&s, &g, w, 0.0), 0.0);
        // F1 ≈ (bLc + W tan φ)·iL/(2K) for small i.
        let i = 1e-9;
        let f1 = track::base_shear(&s, &g, w, i);
        let linear = full * i * g.length_m / (2.0 * s.shear_modulus_k());
        prop_assert!((f1 - linear).abs() <= 1e-6 * linear + 1e-12, "{f1} vs {linear}");
    }

    #[test]
    fn base_shear_tends_to_full_strength(s in soil_strategy(), g in track_strategy(), w in 1e3..2e4) {
        let full = g.contact_area() * s.cohesion() + w * s.friction_angle().tan();
        // 1 − K/(iL) at i → ∞: within 1e-5 once iL/K ≥ 1e5.
        let i = 1e5 * s.shear_modulus_k() / g.length_m;
        let f1 = track::base_shear(&s, &g, w, i);
        prop_assert!((f1 - full).abs() <= 1.01e-5 * full, "{f1} vs {full}");
    }

    #[test]
    fn base_shear_rises_with_slip(s in soil_strategy(), g in track_strategy(), i in 0.001..0.99) {
        let w = 1e4;
        prop_assert!(track::base_shear(&s, &g, w, i + 0.01) > track::base_shear(&s, &g, w, i));
    }

    #[test]
    fn sinkage_falls_with_width(s in soil_strategy(), b in 0.1..0.5, extra in 0.01..0.3, w in 1e3..2e4) {
        // Same load on a wider track of equal length: p = W/(bL) falls as 1/b while kc/b + kφ
        // falls more slowly (kφ does not fall), so z = (p/(kc/b + kφ))^(1/n) falls.
        let l = 0.8;
        let z = |b: f64| bekker::sinkage(&s, b, w / (b * l));
        prop_assert!(z(b + extra) < z(b));
    }

    #[test]
    fn thrust_rises_with_grouser_height(s in soil_strategy(), g in track_strategy(), dh in 1e-4..0.01, i in 0.05..0.5) {
        let w = 1e4;
        let taller = g.with_grouser(GrouserGeometry { height_m: g.grouser.height_m + dh, ..g.grouser }).unwrap();
        prop_assert!(track::thrust(&s, &taller, w, i)[3] > track::thrust(&s, &g, w, i)[3]);
    }

    #[test]
    fn grouser_height_constraint_matches_eq30(s in soil_strategy(), h in 0.0..0.1, l in 0.05..0.15) {
        let g = TrackGeometry::new(0.3, 0.8, GrouserGeometry { height_m: h, spacing_m: l, v_angle_rad: 0.0, base_m: 0.0 }).unwrap();
        let c = constraints::grouser_height(&s, &g);
        let wedge = 2.0 * h / (45f64.to_radians() - s.friction_angle() / 2.0).tan();
        prop_assert_eq!(c.satisfied, wedge <= l);
        prop_assert!((c.value - wedge).abs() < 1e-12 && c.limit == l);
        prop_assert_eq!(c.slack() >= 0.0, c.satisfied);
    }
}

#[test]
fn grouser_height_constraint_rejects_tall_grousers() {
    // φ = 30°: 2h/tan 30° ≤ l → h ≤ l·tan 30°/2 = 0.075·0.288 675 = 21.65 mm for l = 75 mm.
    let s = Soil::preset("dry-sand").unwrap();
    let s = Soil::new(SoilSpec {
        friction_angle_deg: 30.0,
        ..s.spec().clone()
    })
    .unwrap();
    let at = |h_mm: f64| {
        let g = TrackGeometry::from_mm_deg(280.0, 630.0, h_mm, 75.0, 45.0, 10.0).unwrap();
        constraints::grouser_height(&s, &g).satisfied
    };
    assert!(at(21.6));
    assert!(!at(21.7));
}

#[test]
fn power_constraint_counts_resistance_power() {
    // (F_rc + F_rb + W f) v ≤ η P_max: with no grousers and a rigid soil only W f remains:
    // 10 000 · 0.15 · 1.5 m/s = 2250 W against 0.85 · 7500 = 6375 W.
    let s = Soil::preset("lete-sand").unwrap();
    let g = TrackGeometry::from_mm_deg(340.0, 870.0, 0.0, 113.0, 0.0, 0.0).unwrap();
    let op = terrain::Operating::new(10_000.0, 0.1, 0.0).unwrap();
    let c = constraints::power(&s, &g, &op, &constraints::PowerLimit::default());
    let t = terrain::performance::evaluate(&s, &g, &op);
    assert!((c.value - (t.compaction_n + t.bulldozing_n + 1500.0) * 1.5).abs() < 1e-9);
    assert_eq!(c.limit, 0.85 * 7500.0);
    assert!(c.satisfied);
    let weak = constraints::PowerLimit::new(0.85, 2000.0, 1.5).unwrap();
    assert!(!constraints::power(&s, &g, &op, &weak).satisfied);
}
