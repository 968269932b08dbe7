//! `vehicle_models::sidecar::Sidecar::from_toml_str` on arbitrary text.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|text: &str| {
    let origin = uatv_fuzz::origin("vehicles", "fuzz.tracks.toml");
    let sidecar = vehicle_models::sidecar::Sidecar::from_toml_str(text, &origin);
    uatv_fuzz::check(
        sidecar,
        |s| {
            let (t, d) = (&s.track, &s.drivetrain);
            vec![
                t.width_mm,
                t.length_mm,
                t.grouser_height_mm,
                t.grouser_spacing_mm,
                t.v_angle_deg,
                t.grouser_base_mm.unwrap_or(0.0),
                t.belt_depth_m,
                d.sprocket_radius_m,
                d.max_torque_nm,
                d.max_power_w,
                d.efficiency,
            ]
        },
        "fuzz.tracks.toml",
    );
});
