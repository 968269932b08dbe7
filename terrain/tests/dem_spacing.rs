//! Investigation of the Table 2 spacing trend (ignored: minutes in release). The quick
//! campaign averages 0.35–0.55 s, while the shoe is still digging in; this runs the 50 mm and
//! 100 mm shoes of the spacing set on the paper's own timeline (settle 0.6 s, 0.2 m/s from
//! 0.7 s, mean from 1.4 s to 2.0 s) in a quick-mode bin lengthened for the 0.27 m of travel,
//! and 0.2 m deep as the paper's (`DEM_SPACING_DEPTH_M` overrides), and prints per-shoe thrust,
//! thrust per metre of shoe length and the sinkage.

use terrain::dem::shoe_drag::{DragTest, ShoeSpec, Timeline};

#[test]
#[ignore = "investigation, run explicitly with --release"]
fn spacing_trend_on_the_paper_timeline() {
    let mut test = DragTest::quick();
    test.bin.length_m = 0.5;
    // The quick bin is 0.1 m deep: a 1000 N shoe sinks about 89 mm into it, onto the floor.
    // Default: the paper's 0.2 m.
    test.bin.depth_m = std::env::var("DEM_SPACING_DEPTH_M")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0.2);
    test.timeline = Timeline::PAPER;
    let spacings = [50.0, 100.0];
    let shoes: Vec<ShoeSpec> = spacings
        .iter()
        .map(|&l| ShoeSpec::from_mm_deg(280.0, 15.0, l, 0.0, 1000.0).unwrap())
        .collect();
    let c = test.run(&shoes).unwrap();
    for (l, r) in spacings.iter().zip(&c.records) {
        let sink = r.sinkage_m.last().copied().unwrap_or(0.0);
        eprintln!(
            "spacing {l} mm: thrust {:.1} N (σ {:.1} N), {:.0} N/m of shoe, vertical {:.0} N, \
             final sinkage {:.1} mm",
            r.steady_thrust_n,
            r.steady_thrust_std_n,
            r.steady_thrust_n / (l * 1e-3),
            r.steady_vertical_n,
            sink * 1e3
        );
    }
    eprintln!("{} particles", c.particles);
}
