//! The soil-parameter fits recover the parameters of synthetic curves made from known ones,
//! and refuse data that cannot determine them.

use terrain::fit::{PlateData, bekker, hump, janosi, mohr_coulomb, shear_modulus_eq4};
use terrain::shear::{HumpShear, Mobilisation};

/// Pressure–sinkage points of Bekker's law with kc, kφ, n at plate width `b`, z to 60 mm.
fn plate(b: f64, kc: f64, kphi: f64, n: f64) -> PlateData {
    PlateData {
        width_m: b,
        points: (1..=30)
            .map(|k| {
                let z = 2e-3 * k as f64;
                (z, (kc / b + kphi) * z.powf(n))
            })
            .collect(),
    }
}

#[test]
fn bekker_fit_recovers_the_parameters_of_two_plates() {
    // Wong's Table 2.3 LETE sand: kc = 102 kN/m^(n+1), kφ = 5301 kN/m^(n+2), n = 0.79.
    let (kc, kphi, n) = (102e3, 5301e3, 0.79);
    let f = bekker(&[plate(0.1, kc, kphi, n), plate(0.2, kc, kphi, n)]).unwrap();
    assert!((f.kc / kc - 1.0).abs() < 1e-4, "kc {}", f.kc);
    assert!((f.kphi / kphi - 1.0).abs() < 1e-4, "kphi {}", f.kphi);
    assert!((f.n - n).abs() < 1e-5, "n {}", f.n);
    assert!(f.relative_rms < 1e-5 && f.on_bound.is_empty(), "{f:?}");
}

#[test]
fn bekker_fit_holds_a_negative_kc_at_zero_and_says_so() {
    // The narrower plate softer than the wider one: unconstrained kc < 0.
    let f = bekker(&[plate(0.1, 0.0, 1.5e6, 1.0), plate(0.2, 0.0, 2e6, 1.0)]).unwrap();
    assert_eq!(f.kc, 0.0);
    assert_eq!(f.on_bound, vec!["kc"]);
    assert!(f.kphi > 1.5e6 && f.kphi < 2e6, "{f:?}");
}

#[test]
fn bekker_fit_refuses_one_width_and_bad_points() {
    let one = plate(0.1, 1e3, 1e6, 1.0);
    assert_eq!(
        bekker(&[one.clone(), one.clone()]).unwrap_err().field,
        "plate widths"
    );
    let mut bad = plate(0.2, 1e3, 1e6, 1.0);
    bad.points[3].1 = f64::NAN;
    assert_eq!(bekker(&[one, bad]).unwrap_err().field, "pressure_pa");
}

#[test]
fn mohr_coulomb_fit_recovers_c_and_phi() {
    let (c, phi) = (1040.0, 28f64.to_radians());
    let pts: Vec<(f64, f64)> = [5e3, 15e3, 30e3, 50e3]
        .iter()
        .map(|&s| (s, c + s * phi.tan()))
        .collect();
    let f = mohr_coulomb(&pts).unwrap();
    assert!((f.cohesion_pa - c).abs() < 1e-6, "{f:?}");
    assert!((f.friction_angle_rad - phi).abs() < 1e-12, "{f:?}");
    assert!(!f.cohesion_on_bound && f.rms_pa < 1e-6);
    // A negative intercept is held at c = 0: the line through the origin.
    let f = mohr_coulomb(&[(10e3, 4e3), (20e3, 10e3)]).unwrap();
    assert!(f.cohesion_on_bound && f.cohesion_pa == 0.0);
    assert!((f.friction_angle_rad.tan() - 0.48).abs() < 1e-12, "{f:?}");
    assert_eq!(
        mohr_coulomb(&[(10e3, 4e3), (10e3, 5e3)]).unwrap_err().field,
        "normal stresses"
    );
}

#[test]
fn eq4_and_least_squares_recover_k_of_a_janosi_curve() {
    let (k, tau) = (0.012, 20e3);
    let curve: Vec<(f64, f64)> = (0..60)
        .map(|i| {
            let j = 1e-3 * i as f64;
            (j, -tau * (-j / k).exp_m1())
        })
        .collect();
    // eq 4 with the true τmax is exact: ln(1 − τ/τmax) = −j/K at every point.
    let k4 = shear_modulus_eq4(&curve, tau).unwrap();
    assert!((k4 / k - 1.0).abs() < 1e-9, "eq 4 K {k4}");
    let f = janosi(&curve).unwrap();
    assert!((f.k_m / k - 1.0).abs() < 1e-5, "{f:?}");
    assert!((f.tau_max_pa / tau - 1.0).abs() < 1e-5, "{f:?}");
    assert!(!f.on_bound);
    assert_eq!(
        shear_modulus_eq4(&curve, 0.0).unwrap_err().field,
        "tau_max_pa"
    );
    assert_eq!(
        shear_modulus_eq4(&[(0.01, 1.0)], tau).unwrap_err().field,
        "points"
    );
}

#[test]
fn least_squares_recovers_the_hump_of_a_dense_sand_curve() {
    let truth = HumpShear {
        residual_ratio: 0.65,
        peak_displacement_m: 0.022,
    };
    let m = Mobilisation::Hump(truth);
    let curve: Vec<(f64, f64)> = (0..=120)
        .map(|i| (1e-3 * i as f64, m.at(1e-3 * i as f64)))
        .collect();
    let f = hump(&curve).unwrap();
    assert!(
        (f.residual_ratio / truth.residual_ratio - 1.0).abs() < 1e-5,
        "{f:?}"
    );
    assert!(
        (f.peak_displacement_m / truth.peak_displacement_m - 1.0).abs() < 1e-5,
        "{f:?}"
    );
    assert!(f.rms < 1e-6 && !f.on_bound, "{f:?}");
    // A curve with no drop after its peak is fitted with K_r held at its upper bound, 1, and says so.
    let flat: Vec<(f64, f64)> = curve
        .iter()
        .map(|&(j, _)| (j, -(-j / 0.01f64).exp_m1() * 1.3))
        .collect();
    let g = hump(&flat).unwrap();
    assert!(g.residual_ratio == 1.0 && g.on_bound, "{g:?}");
    assert_eq!(hump(&[(0.01, 1.0)]).unwrap_err().field, "points");
}

/// The shear plate's fit reads c, φ and K off Janosi–Hanamoto curves under the stick–slip the
/// DEM plate shows: ±40 % of the mobilised stress, five whole periods of 24 mm over the 120 mm
/// travel (the DEM's 20–30 mm), which the whole-curve least squares averages out and a peak pick
/// would not. The oscillation is not orthogonal to the mobilisation curve, so the fit is biased
/// (here φ −0.56°, c −11 Pa, K −13 %); the bounds are what matters to the model: 1° of φ moves
/// τmax by about 3 %.
#[test]
fn the_shear_plate_fit_sees_through_stick_slip() {
    use terrain::dem::rigs::shear_box::ShearCurve;
    use terrain::dem::rigs::soil_test::fit_plate_shear;
    let (c, phi, k) = (500.0, 30f64.to_radians(), 8e-3);
    let curves: Vec<ShearCurve> = [5e3, 15e3, 30e3, 50e3]
        .iter()
        .map(|&sigma| {
            let tau_max = c + sigma * phi.tan();
            ShearCurve::from_samples(
                sigma,
                (1..=240).map(|i| {
                    let j = 0.5e-3 * i as f64;
                    let slip = 0.4 * (std::f64::consts::TAU * j / 0.024).sin();
                    [
                        j,
                        tau_max * (1.0 - (-j / k).exp()) * (1.0 + slip),
                        sigma,
                        0.0,
                    ]
                }),
            )
        })
        .collect();
    let f = fit_plate_shear(&curves).unwrap();
    eprintln!("{f:?}");
    let mc = f.mohr_coulomb;
    assert!((mc.cohesion_pa - c).abs() < 200.0, "{mc:?}");
    assert!(
        (mc.friction_angle_rad - phi).abs().to_degrees() < 1.0,
        "{mc:?}"
    );
    assert!(
        (f.k_least_squares.k_m / k - 1.0).abs() < 0.15,
        "{:?}",
        f.k_least_squares
    );
    // Eq 4 reads the oscillation about the plateau as mobilisation still under way (its
    // logarithm weights the points just below τmax): K several times too long, which is why
    // the plate's K is the least-squares one.
    assert!(f.k_eq4_m > 3.0 * k, "{}", f.k_eq4_m);
    // Each curve's largest sample is 1.4 τmax: a peak pick would overstate the strength so.
    assert!(curves[3].peak_pa > 1.3 * f.janosi_by_test[3].tau_max_pa);
}
