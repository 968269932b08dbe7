//! The triaxial compression test on the DEM sand (`terrain::dem::rigs::triaxial`) at a coarse
//! scale: the side walls hold σ3, the dense sand peaks and dilates, and its friction angles sit
//! where the other tests put them; bad input names its field.

use terrain::dem::DemParams;
use terrain::dem::rigs::bin::fill;
use terrain::dem::rigs::triaxial::{Triaxial, TriaxialCurve, compress, envelope};

/// Particle radius, m: scale 4 (the sample's cost is the same at every scale: its side is ten
/// largest grains).
const RADIUS_M: f64 = 12e-3;

fn run(confining: &[f64]) -> Vec<TriaxialCurve> {
    let spec = Triaxial::for_grains(RADIUS_M, confining[0]).unwrap();
    let bin = spec.bin(RADIUS_M, 41);
    let bed = fill(&bin, DemParams::table1(bin.min_radius()).unwrap()).unwrap();
    eprintln!(
        "sample {:.3} × {:.3} m, {} particles, strain rate {:.3}/s",
        spec.side_m,
        spec.height_m,
        bed.world.particles.len(),
        spec.strain_rate_per_s
    );
    confining
        .iter()
        .map(|&p| compress(&bed, &spec, p).unwrap())
        .collect()
}

/// Secant deviator stiffness between 1 % and 5 % axial strain, Pa.
fn stiffness(c: &TriaxialCurve) -> f64 {
    let at = |e: f64| {
        let k = c.axial_strain.iter().position(|&a| a >= e).unwrap();
        (c.axial_strain[k], c.deviator_pa[k])
    };
    let ((e1, q1), (e5, q5)) = (at(0.01), at(0.05));
    (q5 - q1) / (e5 - e1)
}

/// At the paper's 100 and 300 kPa: consolidation reaches σ3 within 3 % and the side walls keep
/// it within 5 % while the platen shears. The soft Table 1 grains make the sample a Hertzian
/// medium: its stiffness grows with confinement as σ3^(1/3) at fixed fabric and up to σ3^(1/2)
/// as contacts are added (module docs), so from 100 to 300 kPa by 3^(1/3) = 1.44 to 3^(1/2) =
/// 1.73 (asserted 1.3–1.9). At 100 kPa the strength peaks inside the test, at a friction
/// angle of a sand (28–45°: Das, *Principles of geotechnical engineering*, Table 11.1), and the
/// sample dilates after its contraction; at 300 kPa the test ends before the peak and says so,
/// and the envelope through the two is flagged a lower bound.
#[test]
fn the_sample_holds_its_confinement_stiffens_as_hertz_and_peaks_at_100_kpa() {
    let curves = run(&[100e3, 300e3]);
    for c in &curves {
        let s3 = c.confining_pa;
        for k in (0..c.axial_strain.len()).step_by(c.axial_strain.len() / 15) {
            eprintln!(
                "  ε_a {:.4}  q {:7.1} kPa  σ3 {:6.1} kPa  ε_v {:.4}",
                c.axial_strain[k],
                c.deviator_pa[k] * 1e-3,
                c.lateral_pa[k] * 1e-3,
                c.volumetric_strain[k]
            );
        }
        let worst = c
            .lateral_pa
            .iter()
            .skip(c.lateral_pa.len() / 10)
            .fold(0.0f64, |a, &p| a.max((p - s3).abs() / s3));
        eprintln!(
            "σ3 {:.0} kPa: consolidated {:.1} kPa (ε_v {:.4}), σ3 off by ≤ {:.1} %; E {:.2} MPa; \
             peak q {:.1} kPa at ε_a {:.3} (reached: {}), σ1/σ3 {:.2}, φ peak {:.1}°, last \
             quarter {:.1}°",
            s3 * 1e-3,
            c.consolidated_pa * 1e-3,
            c.consolidation_volumetric_strain,
            worst * 100.0,
            stiffness(c) * 1e-6,
            c.peak_deviator_pa * 1e-3,
            c.peak_axial_strain,
            c.peak_reached,
            c.peak_ratio,
            c.peak_friction_angle_deg,
            c.residual_friction_angle_deg,
        );
        assert!(
            (c.consolidated_pa - s3).abs() < 0.03 * s3,
            "consolidated {} Pa",
            c.consolidated_pa
        );
        assert!(worst < 0.05, "σ3 drifted by {worst}");
    }
    let (low, high) = (&curves[0], &curves[1]);
    let ratio = stiffness(high) / stiffness(low);
    assert!((1.3..1.9).contains(&ratio), "stiffness ratio {ratio}");
    assert!(
        high.consolidation_volumetric_strain > low.consolidation_volumetric_strain,
        "{} vs {}",
        high.consolidation_volumetric_strain,
        low.consolidation_volumetric_strain
    );
    assert!(
        low.peak_reached,
        "no peak at 100 kPa by {}",
        low.peak_axial_strain
    );
    assert!(
        (28.0..45.0).contains(&low.peak_friction_angle_deg),
        "{}",
        low.peak_friction_angle_deg
    );
    let vmax = low
        .volumetric_strain
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    let last = *low.volumetric_strain.last().unwrap();
    assert!(
        vmax > 0.0 && last < vmax,
        "no dilation after contraction: {last} vs {vmax}"
    );
    assert!(
        !high.peak_reached,
        "peak at 300 kPa at ε_a {}",
        high.peak_axial_strain
    );
    let env = envelope(&curves).unwrap();
    eprintln!(
        "envelope: c {:.1} kPa, φ {:.1}° (rms {:.1} kPa), lower bound {}",
        env.fit.cohesion_pa * 1e-3,
        env.fit.friction_angle_rad.to_degrees(),
        env.fit.rms_pa * 1e-3,
        env.lower_bound
    );
    assert!(env.lower_bound);
}

#[test]
fn bad_triaxial_input_names_its_field() {
    let err = Triaxial::for_grains(f64::NAN, 100e3)
        .unwrap_err()
        .to_string();
    assert!(err.contains("radius_m"), "{err}");
    let err = Triaxial::for_grains(RADIUS_M, -5.0)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("min_confining_pa") && err.contains("Pa"),
        "{err}"
    );
    let spec = Triaxial {
        axial_strain_end: 0.9,
        ..Triaxial::for_grains(RADIUS_M, 100e3).unwrap()
    };
    let err = spec.validate().unwrap_err().to_string();
    assert!(
        err.contains("axial_strain_end") && err.contains("0.5"),
        "{err}"
    );
}
