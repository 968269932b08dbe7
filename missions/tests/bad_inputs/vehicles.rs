//! Vehicle files (`uatv run mission.toml --vehicle vehicle.urdf`): the post URDF with links,
//! joints, origins, masses and inertias broken, malformed XML; its `*.tracks.toml` sidecar
//! with every field NaN, negative or zero, unknown, missing and mistyped keys.

use crate::fixtures::{f, remove, s, set, sidecar, text, tiny_mission, tiny_rig, urdf};
use crate::harness::Case;

const NAN: f64 = f64::NAN;

/// The rear-right link and its joint, as in the shipped URDF.
fn rr_link_and_joint(u: &str) -> (usize, usize) {
    let start = u.find("  <link name=\"track_rr\">").unwrap();
    let end = u.find("</robot>").unwrap();
    (start, end)
}

fn urdf_case(id: &str, input: &str, urdf_text: String, has: &[&str]) -> Case {
    Case::new(format!("urdf-{id}"), "urdf", input)
        .file("mission.toml", tiny_rig())
        .file("vehicle.urdf", urdf_text)
        .file("vehicle.tracks.toml", text(&sidecar()))
        .args(&["run", "mission.toml", "--vehicle", "vehicle.urdf"])
        .expect(2, &[&["vehicle.urdf"], has].concat())
}

fn urdf_cases() -> Vec<Case> {
    let u = urdf();
    let fl_origin = "xyz=\"0.8 0.85 -0.5\"";
    let fl = |new: &str| u.replacen(fl_origin, new, 1);
    let hull_mass = "<mass value=\"2478.864852\"/>";
    let track_mass = "<mass value=\"400.000000\"/>";
    let (rr0, rr1) = rr_link_and_joint(&u);
    let no_rr = format!("{}{}", &u[..rr0], &u[rr1..]);
    let rr_joint = u.find("  <joint name=\"pitch_rr\"").unwrap();
    let rr_link_only = format!("{}{}", &u[..rr_joint], &u[rr1..]);
    let ixx = "ixx=\"603.190447\"";
    let mut cases = vec![
        urdf_case(
            "missing-link",
            "link track_rr and joint pitch_rr removed",
            no_rr,
            &["four track links", "missing track_rr"],
        ),
        urdf_case(
            "missing-joint",
            "joint pitch_rr removed (track_rr left unattached)",
            rr_link_only,
            &["track_rr", "joint"],
        ),
        urdf_case(
            "origin-nan-x",
            "joint pitch_fl origin x = NaN",
            fl("xyz=\"NaN 0.85 -0.5\""),
            &["pitch_fl", "origin", "finite"],
        ),
        urdf_case(
            "origin-nan-y",
            "joint pitch_fl origin y = NaN",
            fl("xyz=\"0.8 NaN -0.5\""),
            &["pitch_fl", "origin", "finite"],
        ),
        urdf_case(
            "origin-inf-z",
            "joint pitch_fl origin z = inf",
            fl("xyz=\"0.8 0.85 inf\""),
            &["pitch_fl", "origin", "finite"],
        ),
        urdf_case(
            "origin-y-zero",
            "joint pitch_fl origin y = 0",
            fl("xyz=\"0.8 0 -0.5\""),
            &["pitch_fl", "origin", "y must be > 0"],
        ),
        urdf_case(
            "origin-garbage",
            "joint pitch_fl origin xyz = \"a b c\"",
            fl("xyz=\"a b c\""),
            // urdf-rs's message names the value, not the attribute.
            &["[a b c]", "expected 3"],
        ),
        urdf_case(
            "mass-negative",
            "hull mass -2478.86 kg",
            u.replacen(hull_mass, "<mass value=\"-2478.864852\"/>", 1),
            &["hull", "mass", "(0, 1000000) kg"],
        ),
        urdf_case(
            "mass-zero",
            "track_fl mass 0 kg",
            u.replacen(track_mass, "<mass value=\"0\"/>", 1),
            &["track_fl", "mass", "(0, 1000000) kg"],
        ),
        urdf_case(
            "mass-nan",
            "hull mass NaN",
            u.replacen(hull_mass, "<mass value=\"NaN\"/>", 1),
            &["hull", "mass", "(0, 1000000) kg"],
        ),
        urdf_case(
            "mass-inf",
            "hull mass inf",
            u.replacen(hull_mass, "<mass value=\"inf\"/>", 1),
            &["hull", "mass", "(0, 1000000) kg"],
        ),
        urdf_case(
            "inertia-nan",
            "hull ixx NaN",
            u.replacen(ixx, "ixx=\"NaN\"", 1),
            &["hull", "inertia", "(0, 1e10]"],
        ),
        urdf_case(
            "inertia-negative",
            "hull ixx -603",
            u.replacen(ixx, "ixx=\"-603.190447\"", 1),
            &["hull", "inertia", "(0, 1e10]"],
        ),
        urdf_case(
            "inertia-triangle",
            "hull ixx 5000 (breaks the triangle inequality)",
            u.replacen(ixx, "ixx=\"5000\"", 1),
            &["hull", "inertia", "triangle"],
        ),
        urdf_case(
            "joint-fixed",
            "joint pitch_fl type fixed",
            u.replacen(
                "name=\"pitch_fl\" type=\"revolute\"",
                "name=\"pitch_fl\" type=\"fixed\"",
                1,
            ),
            &["pitch_fl", "revolute"],
        ),
        urdf_case(
            "axis-x",
            "joint pitch_fl axis 1 0 0",
            u.replacen("<axis xyz=\"0 1 0\"/>", "<axis xyz=\"1 0 0\"/>", 1),
            &["pitch_fl", "axis", "0 1 0"],
        ),
        urdf_case(
            "rpy",
            "joint pitch_fl origin rpy 0.1 0 0",
            u.replacen(
                "xyz=\"0.8 0.85 -0.5\" rpy=\"0 0 0\"",
                "xyz=\"0.8 0.85 -0.5\" rpy=\"0.1 0 0\"",
                1,
            ),
            &["pitch_fl", "rpy", "0 0 0"],
        ),
        urdf_case(
            "limit-nan",
            "joint pitch_fl limit lower NaN",
            u.replacen("lower=\"-0.35\"", "lower=\"NaN\"", 1),
            &["pitch_fl", "limit", "lower < 0 < upper"],
        ),
        urdf_case(
            "limit-reversed",
            "joint pitch_fl limits 0.35 .. -0.35",
            u.replacen(
                "lower=\"-0.35\" upper=\"0.35\"",
                "lower=\"0.35\" upper=\"-0.35\"",
                1,
            ),
            &["pitch_fl", "limit", "lower < 0 < upper"],
        ),
        urdf_case(
            "three-left",
            "track_rr moved to the left side (y = +0.45)",
            u.replacen("xyz=\"-0.8 -0.45 -0.5\"", "xyz=\"-0.8 0.45 -0.5\"", 1),
            &["pitch_rr", "y must be < 0", "right"],
        ),
        urdf_case(
            "truncated",
            "URDF cut off halfway",
            u[..u.len() / 2].to_string(),
            &["<robot>"],
        ),
        urdf_case(
            "not-xml",
            "URDF file holding plain text",
            "this is not a robot\n".into(),
            &["<robot>"],
        ),
        urdf_case("empty", "empty URDF file", String::new(), &["<robot>"]),
        urdf_case(
            "no-sidecar-element",
            "<uatv_tracks> element removed",
            u.replacen("<uatv_tracks file=\"vehicle.tracks.toml\"/>", "", 1),
            &["uatv_tracks", "file"],
        ),
        urdf_case(
            "sidecar-absent",
            "<uatv_tracks> names a file that does not exist",
            u.replacen("vehicle.tracks.toml", "gone.tracks.toml", 1),
            &["uatv_tracks", "gone.tracks.toml"],
        ),
    ];
    let mut t = tiny_mission("drawbar-pull");
    set(&mut t, "vehicle", s("vehicle.urdf"));
    cases.push(
        Case::new(
            "urdf-from-mission",
            "urdf",
            "mission's vehicle = \"vehicle.urdf\", its hull mass NaN",
        )
        .file("mission.toml", text(&t))
        .file(
            "vehicle.urdf",
            u.replacen(hull_mass, "<mass value=\"NaN\"/>", 1),
        )
        .file("vehicle.tracks.toml", text(&sidecar()))
        .args(&["run", "mission.toml"])
        .expect(2, &["mission.toml", "vehicle", "vehicle.urdf", "mass"]),
    );
    cases
}

/// Sidecar fields: (dotted path, allowed range in the file's units, bad values).
const SIDECAR: &[(&str, &str, &[f64])] = &[
    ("track.width_mm", "1 ..= 5000", &[NAN, -340.0, 0.0]),
    ("track.length_mm", "1 ..= 20000", &[NAN, -870.0, 0.0]),
    ("track.grouser_height_mm", "0 ..= 500", &[NAN, -3.864]),
    (
        "track.grouser_spacing_mm",
        "1 ..= 2000",
        &[NAN, -113.611, 0.0],
    ),
    ("track.v_angle_deg", "0 ..= 89", &[NAN, -16.52, 90.0]),
    ("track.grouser_base_mm", "allowed", &[NAN, -50.0]),
    ("track.belt_depth_m", "0 ..= 2", &[NAN, -0.1]),
    (
        "drivetrain.sprocket_radius_m",
        "0.01 ..= 2",
        &[NAN, -0.2, 0.0],
    ),
    (
        "drivetrain.max_torque_nm",
        "1 ..= 1000000",
        &[NAN, -3000.0, 0.0],
    ),
    (
        "drivetrain.max_power_w",
        "1 ..= 10000000",
        &[NAN, -30000.0, 0.0],
    ),
    (
        "drivetrain.efficiency",
        "0.01 ..= 1",
        &[NAN, -0.9, 0.0, 1.5],
    ),
];

fn sidecar_case(id: &str, input: &str, body: String, has: &[&str]) -> Case {
    Case::new(format!("sidecar-{id}"), "sidecar", input)
        .file("mission.toml", tiny_rig())
        .file("vehicle.urdf", urdf())
        .file("vehicle.tracks.toml", body)
        .args(&["run", "mission.toml", "--vehicle", "vehicle.urdf"])
        .expect(2, &[&["vehicle.tracks.toml"], has].concat())
}

fn sidecar_cases() -> Vec<Case> {
    let mut cases = Vec::new();
    for &(path, range, values) in SIDECAR {
        let key = path.rsplit('.').next().unwrap();
        for &v in values {
            let label = if v.is_nan() {
                "nan"
            } else if v == 0.0 {
                "zero"
            } else if v < 0.0 {
                "neg"
            } else {
                "high"
            };
            let mut t = sidecar();
            set(&mut t, path, f(v));
            cases.push(sidecar_case(
                &format!("{key}-{label}"),
                &format!("{path} = {v}"),
                text(&t),
                &[key, range],
            ));
        }
    }
    let mut unknown = sidecar();
    set(&mut unknown, "track.pad_mm", f(10.0));
    cases.push(sidecar_case(
        "unknown-key",
        "unknown key track.pad_mm",
        text(&unknown),
        &["pad_mm", "expected one of"],
    ));
    let mut missing = sidecar();
    remove(&mut missing, "drivetrain.efficiency");
    cases.push(sidecar_case(
        "missing-key",
        "drivetrain.efficiency removed",
        text(&missing),
        &["efficiency", "missing"],
    ));
    let mut typed = sidecar();
    set(&mut typed, "track.width_mm", s("wide"));
    cases.push(sidecar_case(
        "wrong-type",
        "track.width_mm = \"wide\"",
        text(&typed),
        &["width_mm", "expected"],
    ));
    cases.push(sidecar_case(
        "syntax",
        "sidecar with a broken line",
        text(&sidecar()).replace("width_mm =", "width_mm"),
        &["line"],
    ));
    cases
}

/// Every URDF and sidecar case.
pub fn cases() -> Vec<Case> {
    let mut all = urdf_cases();
    all.extend(sidecar_cases());
    all
}
