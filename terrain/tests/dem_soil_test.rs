//! The virtual soil tests on the DEM sand at a coarse scale: the plate's pressure rises with
//! sinkage, the shear strength with normal stress; bad input names its field. The
//! multi-scale study is `uatv soil-test --dem --scale S` (README, *Virtual soil tests*).

use terrain::dem::DemParams;
use terrain::dem::rigs::bin::fill;
use terrain::dem::rigs::plate_sinkage::{PlateTest, press};
use terrain::dem::rigs::shear_box::{ShearBox, shear};
use terrain::dem::rigs::shear_plate::{self, ShearPlate};
use terrain::dem::rigs::soil_test::SoilTest;
use terrain::dem::{Interaction, rigs::bin::SoilBed};

/// Particle radius of these tests, m: scale 5, the coarsest at which the 0.1 m plate is
/// more than three grains wide.
const RADIUS_M: f64 = 15e-3;

fn bed(bin: &terrain::dem::rigs::bin::BinSpec) -> SoilBed {
    fill(bin, DemParams::table1(bin.min_radius()).unwrap()).unwrap()
}

/// Means of the pressure over the first, middle and last thirds of the fitted sinkage.
fn thirds(points: &[(f64, f64)]) -> [f64; 3] {
    let zmax = points.iter().fold(0.0f64, |a, q| a.max(q.0));
    let mut sum = [(0.0, 0usize); 3];
    for &(z, p) in points {
        let k = ((3.0 * z / zmax) as usize).min(2);
        sum[k].0 += p;
        sum[k].1 += 1;
    }
    sum.map(|(s, n)| s / n.max(1) as f64)
}

#[test]
fn plate_pressure_rises_with_sinkage_to_the_test_pressure() {
    let test = PlateTest::for_width(0.1).unwrap();
    let bed = bed(&test.bin(RADIUS_M, 1));
    let curve = press(&bed, &test, &Interaction::TABLE1_PARTICLE_RUBBER).unwrap();
    let points = curve.points();
    let [a, b, c] = thirds(&points);
    eprintln!(
        "{} points, contact at {:.1} mm; thirds {a:.0} / {b:.0} / {c:.0} Pa",
        points.len(),
        curve.contact_sinkage_m() * 1e3
    );
    assert!(a < b && b < c, "{a} {b} {c}");
    let last = *curve.pressure_pa.last().unwrap();
    assert!(last >= test.max_pressure_pa, "ended at {last} Pa");
}

/// The standard box stopped at 60 mm: enough for the peaks, which these tests are about.
const PEAK_BOX: ShearBox = ShearBox {
    travel_m: 0.06,
    ..ShearBox::STANDARD
};

/// The dense DEM sand softens after its peak, as dense sand does (Wong §2.4.3): over the last
/// quarter of the 120 mm travel at 15 kPa the shear stress is below 0.85 of the peak, and it
/// has not collapsed (above 0.4). The hump fit of the whole curve finds K_r in 0.3–0.85 (0.46
/// at this scale, 0.56 of the peak over the last quarter; a collapse would end K_r on its 0.05 bound).
#[test]
fn dense_sand_softens_after_its_peak() {
    let sb = ShearBox::STANDARD;
    let bed = bed(&sb.bin(RADIUS_M, 11));
    let c = shear(&bed, &sb, 15e3).unwrap();
    let tail = c.residual_pa();
    let h = terrain::fit::hump(&c.normalised()).unwrap();
    eprintln!(
        "peak {:.0} Pa at {:.1} mm, last quarter {tail:.0} Pa ({:.2}); hump {h:?}",
        c.peak_pa,
        c.peak_displacement_m * 1e3,
        tail / c.peak_pa
    );
    assert!(
        tail < 0.85 * c.peak_pa && tail > 0.4 * c.peak_pa,
        "{tail} vs {}",
        c.peak_pa
    );
    assert!(h.residual_ratio < 0.85 && h.residual_ratio > 0.3, "{h:?}");
}

#[test]
fn shear_strength_rises_with_normal_stress() {
    let sb = PEAK_BOX;
    let bed = bed(&sb.bin(RADIUS_M, 11));
    let low = shear(&bed, &sb, 5e3).unwrap();
    let high = shear(&bed, &sb, 30e3).unwrap();
    eprintln!(
        "σ {:.0} Pa: peak {:.0} Pa; σ {:.0} Pa: peak {:.0} Pa",
        low.normal_pa, low.peak_pa, high.normal_pa, high.peak_pa
    );
    // The servo holds the platen load: the normal stress on the plane is the applied
    // pressure plus the upper half's weight (ρ g h/2 ≈ 1.6 kPa), within 10 %.
    for (c, applied) in [(&low, 5e3), (&high, 30e3)] {
        assert!(
            (c.normal_pa - applied - 1.6e3).abs() < 0.1 * applied,
            "{} at {applied}",
            c.normal_pa
        );
    }
    // At least a tenth of the added normal stress is carried as strength (the secant line
    // of the scale-6 run rises 0.35 Pa per Pa between these stresses).
    assert!(
        high.peak_pa > low.peak_pa + 0.1 * (high.normal_pa - low.normal_pa),
        "{} vs {}",
        high.peak_pa,
        low.peak_pa
    );
}

/// The grousered shear plate, by the difference of its two plates: the interior carries the
/// applied pressure (σ within 10 %: the end and flank forces cancel vertically too), and its
/// whole-curve strength rises with σ as a frictional sand's does, τmax/σ between tan 17° and
/// tan 45° over 5 → 30 kPa (0.5–0.6 at scales 4 to 2.5).
#[test]
fn the_shear_plate_interior_carries_its_pressure_by_friction() {
    let sp = ShearPlate::STANDARD;
    let bed = bed(&sp.bin(RADIUS_M, 31));
    let run = |p: f64| {
        let c = shear_plate::shear(&bed, &sp, p, &Interaction::TABLE1_PARTICLE_RUBBER).unwrap();
        (
            c.mean_normal_pa(),
            terrain::fit::janosi(&c.points()).unwrap(),
        )
    };
    let ((s_lo, f_lo), (s_hi, f_hi)) = (run(5e3), run(30e3));
    eprintln!("σ {s_lo:.0}: {f_lo:?}\nσ {s_hi:.0}: {f_hi:?}");
    for (s, applied) in [(s_lo, 5e3), (s_hi, 30e3)] {
        assert!((s - applied).abs() < 0.1 * applied, "σ {s} at {applied}");
    }
    let slope = (f_hi.tau_max_pa - f_lo.tau_max_pa) / (s_hi - s_lo);
    assert!(
        slope > 17f64.to_radians().tan() && slope < 1.0,
        "dτmax/dσ {slope}"
    );
}

#[test]
fn bad_soil_test_input_names_the_field() {
    assert_eq!(SoilTest::at_scale(0.5).unwrap_err().field, "scale");
    assert_eq!(PlateTest::for_width(-0.1).unwrap_err().field, "width_m");
    let mut sb = ShearBox::STANDARD;
    sb.travel_m = 0.2;
    assert_eq!(sb.validate().unwrap_err().field, "travel_m");
    let bin = ShearBox::STANDARD.bin(0.02, 1);
    let bed = bed(&bin);
    assert_eq!(
        shear(&bed, &ShearBox::STANDARD, 0.0).unwrap_err().field,
        "pressure_pa"
    );
    let plate = PlateTest::for_width(0.2).unwrap();
    assert_eq!(
        press(&bed, &plate, &Interaction::TABLE1_PARTICLE_RUBBER)
            .unwrap_err()
            .field,
        "length_m"
    );
}

/// The shear strength does not depend on the time step: the peak τ/σ of the box at 50 kPa
/// at the default step and at half of it agree within 15 % (the peak of one test, seed to
/// seed, moves by about ±10 %). At twice the default step it did not (0.67 against 1.03:
/// the grains' spins outran the step, `RAYLEIGH_SAFETY`), nor with EDEM's constant rolling
/// torque applied along the spin at the start of each kick (0.37, then 0.93, 0.99, 1.27 and
/// 1.47 as the step was halved four times; `verlet::spin_kick`).
#[test]
fn shear_strength_does_not_depend_on_the_time_step() {
    let sb = PEAK_BOX;
    let bin = sb.bin(RADIUS_M, 11);
    let ratio = |fraction: f64| {
        let mut params = DemParams::table1(bin.min_radius()).unwrap();
        params.time_step_s *= fraction;
        let c = shear(&fill(&bin, params).unwrap(), &sb, 50e3).unwrap();
        c.peak_pa / c.normal_pa
    };
    let (full, half) = (ratio(1.0), ratio(0.5));
    eprintln!("peak τ/σ at 50 kPa: step {full:.3}, half step {half:.3}");
    assert!((full - half).abs() < 0.15 * half, "{full} vs {half}");
}
