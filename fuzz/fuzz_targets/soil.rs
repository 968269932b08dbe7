//! `terrain::Soil::from_toml_str` on arbitrary text.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|text: &str| {
    let origin = uatv_fuzz::origin("soils", "fuzz.toml");
    let soil = terrain::Soil::from_toml_str(text, &origin);
    uatv_fuzz::check(
        soil,
        |s| {
            let s = s.spec();
            vec![
                s.cohesion_pa,
                s.friction_angle_deg,
                s.shear_modulus_k_m,
                s.kc,
                s.kphi,
                s.n,
                s.bulk_density_kg_m3,
            ]
        },
        "fuzz.toml",
    );
});
