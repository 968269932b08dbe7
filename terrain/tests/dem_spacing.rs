//! Investigation of the Table 2 spacing trend (ignored: minutes to an hour; run with
//! `cargo test -p terrain --test dem_spacing -- --ignored --nocapture`). Prints per-shoe
//! thrust, thrust per metre of shoe, the vertical reaction and the sinkage of the 50, 75 and
//! 100 mm shoes of the spacing set (15 mm grousers, 1000 N).
//!
//! Environment: `DEM_SPACING_LENGTH_MM` — a plate of that length carrying L/l grousers (the
//! paper's eq. 22 shoe) instead of the one-pitch, one-grouser shoe (unset);
//! `DEM_SPACING_PAPER=1` — the paper's timeline (settle 0.6 s, 0.2 m/s from 0.7 s, mean over
//! 1.4–2.0 s) instead of the quick one; `DEM_SPACING_DEPTH_M` — bin depth (default 0.1 m on
//! the quick timeline, the paper's 0.2 m on its own); `DEM_SPACING_SCALE` — the particles'
//! coarse graining (default the quick bin's 2.5; at 1.5 the 40 mm gap between grousers 50 mm
//! apart is 4.4 grain diameters, at 2.5 it is 2.7); `DEM_SPACING_SEED` — the packing (default 1).

use terrain::dem::rigs::shoe::ShoeSpec;
use terrain::dem::rigs::shoe_drag::{DragTest, Timeline};

fn env(name: &str) -> Option<f64> {
    std::env::var(name).ok().and_then(|v| v.parse().ok())
}

#[test]
#[ignore = "investigation, run explicitly with --release"]
fn spacing_trend() {
    let mut test = match env("DEM_SPACING_SCALE") {
        Some(scale) => DragTest::quick_at(scale).unwrap(),
        None => DragTest::quick(),
    };
    let paper = env("DEM_SPACING_PAPER") == Some(1.0);
    if paper {
        test.timeline = Timeline::PAPER;
    }
    test.bin.depth_m = env("DEM_SPACING_DEPTH_M").unwrap_or(if paper { 0.2 } else { 0.1 });
    if let Some(seed) = env("DEM_SPACING_SEED") {
        test.bin.seed = seed as u64;
    }
    let length_mm = env("DEM_SPACING_LENGTH_MM");
    let spacings = [50.0, 75.0, 100.0];
    let shoes: Vec<ShoeSpec> = spacings
        .iter()
        .map(|&l| {
            let shoe = ShoeSpec::from_mm_deg(280.0, 15.0, l, 0.0, 1000.0).unwrap();
            match length_mm {
                Some(len) => shoe.with_grousers((len / l).round() as usize).unwrap(),
                None => shoe,
            }
        })
        .collect();
    let c = test.run(&shoes).unwrap();
    for (s, r) in shoes.iter().zip(&c.records) {
        let sink = r.sinkage_m.last().copied().unwrap_or(0.0);
        eprintln!(
            "spacing {:.0} mm, {} grouser(s), plate {:.0} mm: thrust {:.1} N (σ {:.1} N), \
             {:.0} N/m of shoe, vertical {:.0} N, final sinkage {:.1} mm",
            s.spacing_m * 1e3,
            s.grousers,
            s.plate_length() * 1e3,
            r.steady_thrust_n,
            r.steady_thrust_std_n,
            r.steady_thrust_n / s.plate_length(),
            r.steady_vertical_n,
            sink * 1e3
        );
    }
    eprintln!(
        "{} particles of {:.1} mm, seed {}, bin {:.3} × {:.2} × {:.2} m",
        c.particles,
        test.bin.radius_m * 1e3,
        test.bin.seed,
        test.bin.length_m,
        test.bin.width_m,
        test.bin.depth_m
    );
}
