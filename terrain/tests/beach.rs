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
    assert_eq!(b.profile_height(-100.0), -3.0);
    assert_eq!(b.profile_height(120.0), 3.7);
    // Shoreline where the profile crosses z = 0: x = -10 + 0.8·15/1.1 = 0.909 09 m.
    close(b.shoreline_x().unwrap(), -10.0 + 0.8 * 15.0 / 1.1, 1e-12);
    // Level berm, then the dune face: atan(2.5/10) = 14.036°.
    close(b.slope(50.0).to_degrees(), 0.0, 1e-9);
    close(b.slope(75.0).to_degrees(), 14.036_243, 1e-5);
    // Undulation 0.05 m at y = λ/4 = 2 m.
    close(b.height(90.0, 2.0), 3.75, 1e-12);
    close(b.water_depth(-60.0, 0.0), 3.0, 1e-12);
    assert_eq!(b.water_depth(30.0, 0.0), 0.0);
    let names: Vec<&str> = [-20.0, -10.0, 0.0, 10.0, 30.0, 75.0, 90.0]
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
        (
            base.replace("water_level_m = 0.0", "water_level_m = 1e300"),
            "`water_level_m` = 1000000000000000000",
        ),
        (
            base.replace("[100.0, 3.7]", "[1e6, 3.7]"),
            "`profile[6]` = [1000000, 3.7]",
        ),
        (
            base.replace("from_x_m = -60.0", "from_x_m = -inf"),
            "`zones[0].from_x_m` = -inf",
        ),
        (
            base.replace("name = \"swash\"", "name = \"\""),
            "`zones[1].name` is empty",
        ),
        // 2πy/λ overflows to infinity and sin(∞) is NaN: the surface would be NaN.
        (
            base.replace("wavelength_m = 8.0", "wavelength_m = 1e-300"),
            "`undulation.wavelength_m` = 0.000",
        ),
        (
            base.replace("amplitude_m = 0.05", "amplitude_m = nan"),
            "`undulation.amplitude_m` = NaN",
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
        (75.0, 0.0),
        (90.0, 1.0),
    ] {
        let (z, [gx, _]) = bed.surface(x, y);
        close(z, b.height(x, y), 2e-3);
        close(gx.atan().to_degrees(), b.slope(x).to_degrees(), 0.05);
    }
    assert_eq!(bed.soil_at(-20.0, 0.0).name(), "saturated-sand");
    assert_eq!(bed.soil_at(10.0, 0.0).name(), "beach-sand");
    assert_eq!(bed.soil_at(90.0, 0.0).name(), "sandy-loam");
}

/// Across a graded zone edge the Bekker law is the two soils' geometric blend: at the edge
/// k = √(k_A·k_B) and n = (n_A + n_B)/2, the pure soils a half-band either side, and the
/// pressure at a given sinkage moves monotonically between them.
#[test]
fn graded_zone_edges_blend_the_pressure_law() {
    let b = Beach::builtin().unwrap();
    let w = b.spec().transition_m;
    assert_eq!(w, 2.0);
    let bed = terrain::heightfield::Heightfield::from_beach(&b, 0.25);
    let sharp = terrain::heightfield::Heightfield::from_beach(&b, 0.25).with_transition(0.0);
    let (wet, dry) = (
        terrain::Soil::preset("beach-sand").unwrap(),
        terrain::Soil::preset("dry-sand").unwrap(),
    );
    let width = 0.34;
    let k = |s: &terrain::Soil| s.kc() / width + s.kphi();
    // The berm edge at x = 25 m.
    let (ke, ne) = bed.bekker_law(25.0, 0.0, width);
    close(ke, (k(&wet) * k(&dry)).sqrt(), 1e-6 * ke);
    close(ne, 0.5 * (wet.n() + dry.n()), 1e-12);
    // Outside the band each soil's own law, as on a sharp bed.
    assert_eq!(
        bed.bekker_law(25.0 - 0.5 * w - 0.01, 0.0, width),
        sharp.bekker_law(24.0, 0.0, width)
    );
    let (kd, nd) = bed.bekker_law(25.0 + 0.5 * w + 0.01, 0.0, width);
    close(kd, k(&dry), 1e-9 * kd);
    close(nd, dry.n(), 1e-12);
    // Monotonic from wet (stiff) to dry (soft) at 10 mm sinkage.
    let mut last = f64::INFINITY;
    for i in 0..=40 {
        let x = 23.5 + 3.0 * i as f64 / 40.0;
        let p = bed.pressure(x, 0.0, width, 0.01).pressure_pa;
        assert!(p <= last * (1.0 + 1e-12), "x {x}: {p} after {last}");
        last = p;
    }
    // The shear soil switches at the edge itself.
    assert_eq!(bed.soil_at(24.99, 0.0).name(), "beach-sand");
    assert_eq!(bed.soil_at(25.0, 0.0).name(), "dry-sand");
}

#[test]
fn a_band_wider_than_a_zone_is_refused() {
    let base = include_str!("../../assets/terrain/beach.toml");
    let e = Beach::from_toml_str(
        &base.replace("transition_m = 2.0", "transition_m = 12.0"),
        Path::new("beach.toml"),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("transition_m") && e.contains("allowed 0 ..= 10"),
        "{e}"
    );
}

/// Rounded vertices: outside ±h of a vertex the profile is the straight segments; inside, the
/// parabola meets both with the same height and slope (no kink), and at the vertex it lies
/// (s2 − s1)·h/4 off the corner.
#[test]
fn rounded_vertices_are_slope_continuous() {
    let b = Beach::builtin().unwrap();
    let h = b.spec().rounding_m;
    assert_eq!(h, 3.0);
    let sharp = Beach::new(
        terrain::beach::BeachSpec {
            rounding_m: 0.0,
            ..b.spec().clone()
        },
        Path::new("sharp.toml"),
    )
    .unwrap();
    // The dune toe at x = 70 m: slope 0 → 0.25.
    for x in [60.0, 66.9, 73.1, 75.0] {
        close(b.profile_height(x), sharp.profile_height(x), 1e-12);
    }
    close(b.profile_height(70.0), 1.2 + 0.25 * h / 4.0, 1e-12);
    for edge in [67.0, 73.0] {
        close(b.profile_height(edge), sharp.profile_height(edge), 1e-12);
        let (l, r) = (b.slope(edge - 1e-2), b.slope(edge + 1e-2));
        assert!((l - r).abs() < 2e-3, "slope jumps at {edge}: {l} vs {r}");
    }
    // The sharp profile kinks there.
    assert!((sharp.slope(70.01) - sharp.slope(69.99)).abs() > 0.2);
}
