//! `vehicle_models::Vehicle::from_urdf_str` on arbitrary text beside the shipped sidecars.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|text: &str| {
    let origin = uatv_fuzz::origin("vehicles", "fuzz.urdf");
    let vehicle = vehicle_models::Vehicle::from_urdf_str(text, &origin);
    // The error names the URDF or the sidecar it names, both in the vehicles folder.
    let folder = origin.parent().unwrap().display().to_string();
    uatv_fuzz::check(
        vehicle,
        |v| {
            let mut out = vec![v.hull.mass_kg];
            out.extend(v.hull.com_m.iter().chain(&v.hull.inertia_kg_m2));
            for t in &v.tracks {
                out.extend(t.pivot_m.iter().chain(&t.inertial.com_m));
                out.extend(t.inertial.inertia_kg_m2);
                out.extend([t.inertial.mass_kg, t.pitch_limits_rad.0, t.pitch_limits_rad.1]);
                for b in &t.visuals {
                    out.extend(b.origin_m.iter().chain(&b.rpy_rad).chain(&b.size_m));
                }
            }
            out
        },
        &folder,
    );
});
