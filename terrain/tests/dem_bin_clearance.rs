//! Investigation of the soil bin's end wall (ignored: minutes; run with
//! `cargo test -p terrain --test dem_bin_clearance -- --ignored --nocapture`). Drags the
//! Table 2 campaign's 300 mm plate (15 mm grousers 100 mm apart, 1000 N) and its 60° V plate
//! (90 mm apart, 500 N) through quick bins that leave a growing clearance between the plate's
//! front and the far wall at the end of the drag, and prints the thrust and its leading-face
//! part against that clearance.
//!
//! Environment: `DEM_CLEARANCE_SCALE` — the particles' coarse graining (default the quick
//! bin's 2.5); `DEM_CLEARANCE_MM` — a comma-separated list of clearances (default
//! 30,60,100,150,200,300); `DEM_CLEARANCE_WIDTH_MM` — a comma-separated list of bin widths
//! (default the quick bin's 340, which leaves 30 mm beside a 280 mm shoe);
//! `DEM_CLEARANCE_SEED` — the packing (default 1).

use rayon::prelude::*;
use terrain::dem::rigs::shoe::ShoeSpec;
use terrain::dem::rigs::shoe_drag::{DragTest, QUICK_SCALE};

fn env(name: &str) -> Option<String> {
    std::env::var(name).ok()
}

#[test]
#[ignore = "investigation, run explicitly"]
fn thrust_against_the_clearance_ahead() {
    let scale = env("DEM_CLEARANCE_SCALE").map_or(QUICK_SCALE, |s| s.parse().unwrap());
    let clearances: Vec<f64> = env("DEM_CLEARANCE_MM")
        .unwrap_or_else(|| "30,60,100,150,200,300".into())
        .split(',')
        .map(|c| c.trim().parse::<f64>().unwrap() * 1e-3)
        .collect();
    let widths: Vec<f64> = env("DEM_CLEARANCE_WIDTH_MM")
        .unwrap_or_else(|| "340".into())
        .split(',')
        .map(|w| w.trim().parse::<f64>().unwrap() * 1e-3)
        .collect();
    let seed = env("DEM_CLEARANCE_SEED").map_or(1, |s| s.parse().unwrap());
    let shoes = [
        ShoeSpec::from_mm_deg(280.0, 15.0, 100.0, 0.0, 1000.0)
            .and_then(|s| s.with_grousers(3))
            .unwrap(),
        ShoeSpec::from_mm_deg(280.0, 15.0, 90.0, 60.0, 500.0)
            .and_then(|s| s.with_grousers(3))
            .unwrap(),
    ];
    let runs: Vec<(usize, f64, f64)> = (0..shoes.len())
        .flat_map(|k| {
            let widths = &widths;
            clearances
                .iter()
                .flat_map(move |&c| widths.iter().map(move |&w| (k, c, w)))
        })
        .collect();
    let rows: Vec<String> = runs
        .par_iter()
        .map(|&(k, clearance, width)| {
            let shoe = shoes[k];
            let mut test = DragTest::quick_at(scale).unwrap();
            test.bin.seed = seed;
            test.bin.width_m = width;
            // The drag starts 4 radii from the near wall.
            test.bin.length_m =
                4.0 * test.bin.radius_m + shoe.plate_length() + test.timeline.travel() + clearance;
            let c = test.run(&[shoe]).unwrap();
            let r = &c.records[0];
            format!(
                "{:.0}° V, plate {:.0} mm, {:.0} N, clearance {:.0} mm (bin {:.3} × {:.3} m): \
                 thrust {:.1} N (σ {:.1}), leading {:.1} N, other fronts {:.1} N, \
                 underside+tips {:.1} N, final sinkage {:.1} mm",
                shoe.v_angle_rad.to_degrees(),
                shoe.plate_length() * 1e3,
                shoe.load_n,
                clearance * 1e3,
                test.bin.length_m,
                test.bin.width_m,
                r.steady_thrust_n,
                r.steady_thrust_std_n,
                r.steady_thrust_parts.leading_n,
                r.steady_thrust_parts.inner_fronts_n,
                r.steady_thrust_parts.plate_underside_n + r.steady_thrust_parts.tips_n,
                r.sinkage_m.last().copied().unwrap_or(0.0) * 1e3,
            )
        })
        .collect();
    for row in rows {
        eprintln!("{row}");
    }
}
