//! `vehicle_models::design_space::DesignSpace::parse` on arbitrary text.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|text: &str| {
    let space = vehicle_models::design_space::DesignSpace::parse(text, "fuzz.toml");
    uatv_fuzz::check(
        space,
        |d| d.bounds().into_iter().flatten().collect(),
        "fuzz.toml",
    );
});
