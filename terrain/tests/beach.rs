//! The beach definition: profile interpolation, zones, water, and errors for bad files.

use std::path::Path;

use terrain::beach::Beach;

fn close(a: f64, b: f64, tol: f64) {
    assert!((a - b).abs() <= tol, "{a} vs {b}");
}

#[test]
fn builtin_profile_zones_and_water() {
    let b = Beach::builtin().unwrap();
    // Between (-10, -0.8) and (5, 0.3): z(0) = -0.8 + 1.1·10/15 = -0.066 67 m.
    close(b.profile_height(0.0), -0.8 + 1.1 * 10.0 / 15.0, 1e-12);
    // Level beyond the ends.
    assert_eq!(b.profile_height(-100.0), -2.5);
    assert_eq!(b.profile_height(100.0), 4.0);
    // Shoreline where the profile crosses z = 0: x = -10 + 0.8·15/1.1 = 0.909 09 m.
    close(b.shoreline_x().unwrap(), -10.0 + 0.8 * 15.0 / 1.1, 1e-12);
    // Dune face: atan(2.5/10) = 14.036°.
    close(b.slope(40.0).to_degrees(), 14.036_243, 1e-5);
    // Undulation 0.05 m at y = λ/4 = 2 m.
    close(b.height(50.0, 2.0), 4.05, 1e-12);
    close(b.water_depth(-40.0, 0.0), 2.5, 1e-12);
    assert_eq!(b.water_depth(30.0, 0.0), 0.0);
    let names: Vec<&str> = [-20.0, -10.0, 0.0, 10.0, 30.0, 40.0, 50.0]
        .iter()
        .map(|&x| b.zone_at(x).1)
        .collect();
    assert_eq!(
        names,
        [
            "offshore", "swash", "swash", "wet-sand", "dry-sand", "dune", "inland"
        ]
    );
    assert_eq!(b.soil_at(10.0).name(), "beach-sand");
    assert_eq!(b.soil_at(-30.0).name(), "saturated-sand");
}

#[test]
fn bad_beach_files_name_the_field() {
    let base = include_str!("../../assets/terrain/beach.toml");
    let origin = Path::new("beach.toml");
    for (text, expect) in [
        (base.replace("[5.0, 0.3]", "[-20.0, 0.3]"), "profile[2]"),
        (
            base.replace("width_m = 12.0", "width_m = -1.0"),
            "`width_m` = -1",
        ),
        (
            base.replace("from_x_m = 25.0", "from_x_m = 2.0"),
            "zones[3].from_x_m",
        ),
        (
            base.replace(
                "soil = \"dry-sand\"\nfrom_x_m = 25.0",
                "soil = \"lava\"\nfrom_x_m = 25.0",
            ),
            "zones[3].soil",
        ),
        (
            base.replace("wavelength_m = 8.0", "wavelength_m = 0.0"),
            "undulation",
        ),
        (
            base.replace("water_level_m = 0.0", "water_level_m = 0.0\ntide_m = 1.0"),
            "unknown field `tide_m`",
        ),
    ] {
        let e = Beach::from_toml_str(&text, origin).unwrap_err().to_string();
        assert!(
            e.starts_with("beach.toml:") && e.contains(expect),
            "{expect}: {e}"
        );
    }
}

#[test]
fn heightfield_over_the_beach_follows_profile_and_zones() {
    let b = Beach::builtin().unwrap();
    let bed = terrain::heightfield::Heightfield::from_beach(&b, 0.25);
    // Bilinear interpolation of a piecewise-linear profile is exact between kinks at grid nodes.
    for &(x, y) in &[
        (-30.0, 0.0),
        (0.0, 1.0),
        (12.5, -3.0),
        (40.0, 2.0),
        (55.0, 0.0),
    ] {
        let (z, [gx, _]) = bed.surface(x, y);
        close(z, b.height(x, y), 2e-3);
        close(gx.atan().to_degrees(), b.slope(x).to_degrees(), 0.05);
    }
    assert_eq!(bed.soil_at(-20.0, 0.0).name(), "saturated-sand");
    assert_eq!(bed.soil_at(10.0, 0.0).name(), "beach-sand");
    assert_eq!(bed.soil_at(50.0, 0.0).name(), "sandy-loam");
}
