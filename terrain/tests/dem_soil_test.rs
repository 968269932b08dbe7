//! The virtual soil tests on the DEM sand at a coarse scale: the plate's pressure rises with
//! sinkage, the shear strength with normal stress; bad input names its field. The
//! multi-scale study is `uatv soil-test --dem --scale S` (README, *Virtual soil tests*).

use terrain::dem::DemParams;
use terrain::dem::rigs::bin::fill;
use terrain::dem::rigs::plate_sinkage::{PlateTest, press};
use terrain::dem::rigs::shear_box::{ShearBox, shear};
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

#[test]
fn shear_strength_rises_with_normal_stress() {
    let sb = ShearBox::STANDARD;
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

/// Table 1's soft grains (G = 11.5 MPa) lose their friction at the track's pressures: the
/// peak stress ratio of the shear box at 50 kPa rises well above Table 1's with grains ten
/// times stiffer (measured at 12 mm: 0.32 against 0.81). Evidence for the README; slow.
#[test]
#[ignore]
fn stiffer_grains_keep_their_friction_at_50_kpa() {
    let sb = ShearBox::STANDARD;
    let bin = sb.bin(12e-3, 11);
    let ratio = |g: f64| {
        let mut params = DemParams::table1(bin.min_radius()).unwrap();
        params.material.shear_modulus_pa *= g;
        // The Rayleigh step scales as 1/√G.
        params.time_step_s /= g.sqrt();
        let c = shear(&fill(&bin, params).unwrap(), &sb, 50e3).unwrap();
        c.peak_pa / c.normal_pa
    };
    let (table1, stiff) = (ratio(1.0), ratio(10.0));
    eprintln!("τ/σ at 50 kPa: Table 1 G {table1:.3}, 10 G {stiff:.3}");
    assert!(stiff > table1 + 0.2, "{table1} vs {stiff}");
}
