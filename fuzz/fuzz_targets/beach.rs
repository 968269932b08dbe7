//! `terrain::Beach::from_toml_str` on arbitrary text; an accepted beach's surface is sampled.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|text: &str| {
    let origin = uatv_fuzz::origin("terrain", "fuzz.toml");
    let beach = terrain::beach::Beach::from_toml_str(text, &origin);
    uatv_fuzz::check(
        beach,
        |b| {
            let ((x0, x1), w) = (b.x_range(), b.spec().width_m);
            (0..=20)
                .flat_map(|k| {
                    let x = x0 - 1.0 + (x1 - x0 + 2.0) * f64::from(k) / 20.0;
                    [b.height(x, 0.3 * w), b.slope(x), b.water_depth(x, -0.5 * w)]
                })
                .collect()
        },
        "fuzz.toml",
    );
});
