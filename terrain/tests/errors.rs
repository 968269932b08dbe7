//! Bad soil and geometry parameters get errors that name the field and its allowed range.

use std::path::Path;

use terrain::soil::{PRESET_NAMES, SoilSpec};
use terrain::{GrouserGeometry, Operating, Soil, TrackGeometry};

fn spec() -> SoilSpec {
    Soil::preset("dry-sand").unwrap().spec().clone()
}

fn soil_error(spec: SoilSpec) -> String {
    Soil::new(spec).unwrap_err().to_string()
}

#[test]
fn negative_nan_and_out_of_range_soil_fields_are_named() {
    let e = soil_error(SoilSpec {
        cohesion_pa: -5.0,
        ..spec()
    });
    assert!(
        e.contains("soil 'dry-sand'")
            && e.contains("`cohesion_pa` = -5")
            && e.contains("0 ..= 200000 Pa"),
        "{e}"
    );
    let e = soil_error(SoilSpec {
        friction_angle_deg: f64::NAN,
        ..spec()
    });
    assert!(
        e.contains("`friction_angle_deg` = NaN") && e.contains("0.5 ..= 50 deg"),
        "{e}"
    );
    let e = soil_error(SoilSpec { n: 3.0, ..spec() });
    assert!(e.contains("`n` = 3"), "{e}");
    let e = soil_error(SoilSpec {
        shear_modulus_k_m: 0.0,
        ..spec()
    });
    assert!(e.contains("shear_modulus_k_m"), "{e}");
    let e = soil_error(SoilSpec {
        bulk_density_kg_m3: f64::INFINITY,
        ..spec()
    });
    assert!(e.contains("bulk_density_kg_m3"), "{e}");
    let e = soil_error(SoilSpec {
        kc: 0.0,
        kphi: 0.0,
        ..spec()
    });
    assert!(
        e.contains("`kphi` = 0") && e.contains("> 0 N/m^(n+2) when kc = 0"),
        "{e}"
    );
}

#[test]
fn blank_soil_name_or_source_is_refused() {
    let text = include_str!("../../assets/soils/dry-sand.toml");
    for (key, blank) in [("name", "\"\""), ("source", "\"  \"")] {
        let edited: Vec<String> = text
            .lines()
            .map(|l| {
                if l.starts_with(&format!("{key} =")) {
                    format!("{key} = {blank}")
                } else {
                    l.to_string()
                }
            })
            .collect();
        let e = Soil::from_toml_str(&edited.join("\n"), Path::new("s.toml"))
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("s.toml:") && e.contains(&format!("`{key}` is empty")),
            "{e}"
        );
    }
}

/// Bekker's k = kc/b + kφ (Wong eq 2.1) at the post track's width b = 0.34 m and its ground
/// pressure W/(bL) = 10 kN/(0.34 m · 0.87 m) = 33.8 kPa: Wong's dry sand sinks
/// (33 807/(990/0.34 + 1 528 430))^(1/1.1) = 3.1 cm; the same sand without kφ sinks
/// (33 807/2 912)^(1/1.1) = 9.29 m and is refused against a 0.2 m bound.
#[test]
fn sinkage_modulus_is_checked_at_the_track_width() {
    let (b, p) = (0.34, 10_000.0 / (0.34 * 0.87));
    let dry = Soil::preset("dry-sand").unwrap();
    let k = dry.check_sinkage_modulus(b, p, 0.2).unwrap();
    assert!((k - (990.0 / 0.34 + 1_528_430.0)).abs() < 1e-6, "{k}");
    let z = terrain::bekker::sinkage(&dry, b, p);
    assert!((z - 0.0312).abs() < 5e-4, "{z}");

    let soft = Soil::new(SoilSpec {
        kphi: 0.0,
        ..spec()
    })
    .unwrap();
    let z = terrain::bekker::sinkage(&soft, b, p);
    assert!((z - 9.29).abs() < 0.01, "{z}");
    let e = soft
        .check_sinkage_modulus(b, p, 0.2)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("soil 'dry-sand'")
            && e.contains("`kc/b + kphi` = 2911.7")
            && e.contains("sinks 9.291"),
        "{e}"
    );
    // Without a bound the modulus need only be positive, which it is.
    assert!(soft.check_sinkage_modulus(b, p, f64::INFINITY).is_ok());
    for (width, pressure, max, field) in [
        (0.0, p, 0.2, "`width_m` = 0"),
        (f64::NAN, p, 0.2, "`width_m` = NaN"),
        (b, -1.0, 0.2, "`pressure_pa` = -1"),
        (b, p, 0.0, "`max_sinkage_m` = 0"),
    ] {
        let e = dry
            .check_sinkage_modulus(width, pressure, max)
            .unwrap_err()
            .to_string();
        assert!(e.contains(field), "{field}: {e}");
    }
}

#[test]
fn unknown_and_missing_toml_keys_name_the_file_and_key() {
    let origin = Path::new("soils/typo.toml");
    let text = include_str!("../../assets/soils/dry-sand.toml").replace("cohesion_pa", "cohesion");
    let e = Soil::from_toml_str(&text, origin).unwrap_err().to_string();
    assert!(
        e.starts_with("soils/typo.toml:") && e.contains("cohesion"),
        "{e}"
    );
    let text =
        include_str!("../../assets/soils/dry-sand.toml").to_string() + "colour = \"yellow\"\n";
    let e = Soil::from_toml_str(&text, origin).unwrap_err().to_string();
    assert!(e.contains("unknown field `colour`"), "{e}");
    let text = include_str!("../../assets/soils/dry-sand.toml").replace("n = 1.1", "n = -1.1");
    let e = Soil::from_toml_str(&text, origin).unwrap_err().to_string();
    assert!(
        e.starts_with("soils/typo.toml:") && e.contains("`n` = -1.1"),
        "{e}"
    );
}

#[test]
fn missing_files_and_unknown_presets_are_reported() {
    let e = Soil::from_toml_file(Path::new("/nonexistent/soil.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("/nonexistent/soil.toml") && e.contains("cannot read"),
        "{e}"
    );
    let e = Soil::resolve("quicksand").unwrap_err().to_string();
    assert!(
        e.contains("unknown soil `quicksand`") && e.contains("dry-sand"),
        "{e}"
    );
}

#[test]
fn every_preset_loads() {
    for name in PRESET_NAMES {
        let s = Soil::preset(name).unwrap();
        assert_eq!(s.name(), name);
    }
}

#[test]
fn bad_geometry_and_operating_point() {
    let e = TrackGeometry::from_mm_deg(-280.0, 630.0, 15.0, 75.0, 45.0, 10.0)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("track geometry")
            && e.contains("`width_mm` = -280")
            && e.contains("1 ..= 5000 mm"),
        "{e}"
    );
    let e = TrackGeometry::from_mm_deg(280.0, 630.0, 15.0, 75.0, 90.0, 10.0)
        .unwrap_err()
        .to_string();
    // In the units given: degrees.
    assert!(
        e.contains("`v_angle_deg` = 90") && e.contains("0 ..= 89 deg"),
        "{e}"
    );
    // d/(l cos α) = 60/(75·cos 45°) = 1.13 > 1: grouser tips would cover more than the track.
    let e = TrackGeometry::from_mm_deg(280.0, 630.0, 15.0, 75.0, 45.0, 60.0)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("grouser_base_m / (grouser_spacing_m * cos v_angle)"),
        "{e}"
    );
    let g = GrouserGeometry {
        height_m: f64::NAN,
        spacing_m: 0.1,
        v_angle_rad: 0.0,
        base_m: 0.0,
    };
    assert!(
        TrackGeometry::new(0.3, 0.6, g)
            .unwrap_err()
            .to_string()
            .contains("grouser_height_m")
    );
    assert!(
        Operating::new(1e4, 1.5, 0.0)
            .unwrap_err()
            .to_string()
            .contains("`slip` = 1.5")
    );
    assert!(
        Operating::new(-1.0, 0.1, 0.0)
            .unwrap_err()
            .to_string()
            .contains("weight_n")
    );
}

#[test]
fn a_hump_shear_table_is_read_and_its_fields_checked() {
    let base = toml::to_string(&spec()).unwrap();
    let with = |table: &str| {
        Soil::from_toml_str(
            &format!("{base}\n[hump_shear]\n{table}"),
            Path::new("h.toml"),
        )
    };
    let s = with("residual_ratio = 0.6\npeak_displacement_m = 0.03").unwrap();
    assert_eq!(
        s.mobilisation(),
        terrain::shear::Mobilisation::Hump(terrain::shear::HumpShear {
            residual_ratio: 0.6,
            peak_displacement_m: 0.03
        })
    );
    let e = with("residual_ratio = 1.5\npeak_displacement_m = 0.03")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("h.toml")
            && e.contains("`hump_shear.residual_ratio` = 1.5")
            && e.contains("0.05 ..= 1"),
        "{e}"
    );
    let e = with("residual_ratio = 0.6\npeak_displacement_m = -1")
        .unwrap_err()
        .to_string();
    assert!(e.contains("`hump_shear.peak_displacement_m` = -1"), "{e}");
    let e = with("residual_ratio = 0.6\npeak_displacement_m = 0.03\nkw = 1")
        .unwrap_err()
        .to_string();
    assert!(e.contains("unknown field `kw`"), "{e}");
    let e = with("residual_ratio = 0.6").unwrap_err().to_string();
    assert!(e.contains("missing field `peak_displacement_m`"), "{e}");
}
