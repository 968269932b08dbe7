//! The other input files: soils (`uatv model --soil`), calibrations (`--calibration`),
//! calibration targets (`uatv calibrate --targets`), sweep plans (`uatv sweep`), beaches (a
//! beach tow's `beach_tow.beach`) and optimisation bounds (`uatv optimize --bounds`).

use toml::{Table, Value};

use crate::fixtures::{asset, asset_table, f, floats, remove, s, set, text, tiny_mission};
use crate::harness::Case;

const NAN: f64 = f64::NAN;

fn label(v: f64) -> &'static str {
    if v.is_nan() {
        "nan"
    } else if v == 0.0 {
        "zero"
    } else if v < 0.0 {
        "neg"
    } else {
        "high"
    }
}

/// Edits of a shipped TOML asset, each a case: (id suffix, input, edit, stderr texts).
type Edit = (String, String, Box<dyn FnOnce(&mut Table)>, Vec<String>);

fn numeric_edits(fields: &[(&'static str, &'static str, &[f64])]) -> Vec<Edit> {
    let mut edits: Vec<Edit> = Vec::new();
    for &(path, range, values) in fields {
        let key = path.rsplit('.').next().unwrap();
        for &v in values {
            edits.push((
                format!("{}-{}", path.replace('.', "-"), label(v)),
                format!("{path} = {v}"),
                Box::new(move |t: &mut Table| set(t, path, f(v))),
                vec![key.to_string(), range.to_string()],
            ));
        }
    }
    edits
}

fn structural_edits(
    unknown: &'static str,
    missing: &'static str,
    mistyped: &'static str,
) -> Vec<Edit> {
    let key = |p: &str| p.rsplit('.').next().unwrap().to_string();
    vec![
        (
            "unknown-key".into(),
            format!("unknown key {unknown}"),
            Box::new(move |t: &mut Table| set(t, unknown, f(1.0))),
            vec![key(unknown), "expected one of".into()],
        ),
        (
            "missing-key".into(),
            format!("key {missing} removed"),
            Box::new(move |t: &mut Table| remove(t, missing)),
            vec![key(missing), "missing".into()],
        ),
        (
            "wrong-type".into(),
            format!("{mistyped} = \"lots\""),
            Box::new(move |t: &mut Table| set(t, mistyped, s("lots"))),
            vec![key(mistyped), "expected".into()],
        ),
    ]
}

/// Cases from edits of `asset`, written to `file` and run with `args`.
fn edited(
    category: &'static str,
    asset_rel: &str,
    file: &str,
    args: &[&str],
    edits: Vec<Edit>,
) -> Vec<Case> {
    edits
        .into_iter()
        .map(|(id, input, edit, has)| {
            let mut t = asset_table(asset_rel);
            edit(&mut t);
            let has: Vec<&str> = std::iter::once(file)
                .chain(has.iter().map(String::as_str))
                .collect();
            Case::new(format!("{category}-{id}"), category, input)
                .file(file, text(&t))
                .args(args)
                .expect(2, &has)
        })
        .collect()
}

fn soil_cases() -> Vec<Case> {
    let fields: &[(&str, &str, &[f64])] = &[
        ("cohesion_pa", "0 ..= 200000", &[NAN, -1040.0]),
        ("friction_angle_deg", "0.5 ..= 50", &[NAN, -28.0, 0.0, 90.0]),
        ("shear_modulus_k_m", "0.0001 ..= 0.5", &[NAN, -0.025, 0.0]),
        ("kc", "0 ..= 100000000", &[NAN, -990.0]),
        ("kphi", "allowed", &[NAN, -1528430.0, 0.0]),
        ("n", "0.05 ..= 2", &[NAN, -1.1, 0.0]),
        ("bulk_density_kg_m3", "100 ..= 3000", &[NAN, -1600.0, 0.0]),
    ];
    let mut edits = numeric_edits(fields);
    edits.extend(structural_edits("porosity", "n", "kc"));
    edits.push((
        "kc-kphi-zero".into(),
        "kc = 0 and kphi = 0".into(),
        Box::new(|t: &mut Table| {
            set(t, "kc", f(0.0));
            set(t, "kphi", f(0.0));
        }),
        vec!["kphi".into(), "allowed".into()],
    ));
    let mut cases = edited(
        "soil",
        "soils/dry-sand.toml",
        "soil.toml",
        &["model", "--soil", "soil.toml"],
        edits,
    );
    cases.push(
        Case::new("soil-syntax", "soil", "soil file with a broken line")
            .file(
                "soil.toml",
                asset("soils/dry-sand.toml").replace("n = ", "n "),
            )
            .args(&["model", "--soil", "soil.toml"])
            .expect(2, &["soil.toml", "line"]),
    );
    cases.push(
        Case::new(
            "soil-missing-file",
            "soil",
            "--soil names a .toml file that does not exist",
        )
        .args(&["model", "--soil", "nosuch.toml"])
        .expect(2, &["nosuch.toml", "--soil"]),
    );
    for (k, v) in ["nosuch", ""].into_iter().enumerate() {
        cases.push(
            Case::new(
                format!("soil-unknown-name{k}"),
                "soil",
                format!("--soil \"{v}\""),
            )
            .args(&["model", "--soil", v])
            .expect(2, &["--soil", "beach-sand, dry-sand"]),
        );
    }
    cases
}

fn calibration_cases() -> Vec<Case> {
    let fields: &[(&str, &str, &[f64])] = &[
        ("grouser_base_m", "0 ..= 0.5", &[NAN, -0.05, 5.0]),
        ("operating_slip", "0.000001 ..= 1", &[NAN, -0.1, 0.0, 1.5]),
    ];
    let mut edits = numeric_edits(fields);
    edits.extend(structural_edits("slip", "grouser_base_m", "operating_slip"));
    edits.push((
        "soil-unknown".into(),
        "soil = \"nosuch\"".into(),
        Box::new(|t: &mut Table| set(t, "soil", s("nosuch"))),
        vec!["soil".into(), "beach-sand, dry-sand".into()],
    ));
    let mut cases = edited(
        "calibration",
        "calibration/beach-sand.toml",
        "calibration.toml",
        &["model", "--calibration", "calibration.toml"],
        edits,
    );
    cases.push(
        Case::new(
            "calibration-missing-file",
            "calibration",
            "--calibration names a file that does not exist",
        )
        .args(&["model", "--calibration", "nosuch-cal.toml"])
        .expect(2, &["nosuch-cal.toml", "--calibration"]),
    );
    cases
}

fn targets_cases() -> Vec<Case> {
    let fields: &[(&str, &str, &[f64])] = &[
        ("weight_n", "> 0", &[NAN, -10000.0]),
        ("tolerance.drawbar_pull_rel", "> 0", &[NAN, -0.05, 0.0]),
        ("paper.drawbar_pull_n.pre", "allowed", &[NAN, -2526.0]),
        ("paper.max_gradability_deg.post", "allowed", &[NAN, -23.6]),
        ("bulk_density_kg_m3", "100 ..= 3000", &[NAN, -1638.0]),
    ];
    let mut edits = numeric_edits(fields);
    edits.push((
        "bounds-reversed".into(),
        "bounds.n = [1.5, 0.5]".into(),
        Box::new(|t: &mut Table| set(t, "bounds.n", floats(&[1.5, 0.5]))),
        vec!["bounds.n".into(), "lower <= upper".into()],
    ));
    edits.push((
        "bounds-nan".into(),
        "bounds.kc = [0, NaN]".into(),
        Box::new(|t: &mut Table| set(t, "bounds.kc", floats(&[0.0, NAN]))),
        vec!["bounds.kc".into(), "finite".into()],
    ));
    edits.extend(structural_edits(
        "tolerance.pressure_rel",
        "paper.drawbar_pull_n.mid",
        "weight_n",
    ));
    edited(
        "targets",
        "calibration/table6-targets.toml",
        "targets.toml",
        &["calibrate", "--targets", "targets.toml", "--dry-run"],
        edits,
    )
}

fn sweep_cases() -> Vec<Case> {
    let range = |from: f64, to: f64, steps: i64| {
        let mut r = Table::new();
        r.insert("from".into(), f(from));
        r.insert("to".into(), f(to));
        r.insert("steps".into(), Value::Integer(steps));
        Value::Table(r)
    };
    let g = "grid.grouser_height_mm";
    let mut edits: Vec<Edit> = vec![
        (
            "steps-huge".into(),
            format!("{g} = {{ steps = 100000000 }}"),
            Box::new(move |t: &mut Table| set(t, g, range(0.0, 30.0, 100_000_000))),
            vec!["grouser_height_mm".into(), "steps".into(), "allowed".into()],
        ),
        (
            "steps-zero".into(),
            format!("{g} = {{ steps = 0 }}"),
            Box::new(move |t: &mut Table| set(t, g, range(0.0, 30.0, 0))),
            vec!["grouser_height_mm".into(), "steps".into()],
        ),
        (
            "steps-negative".into(),
            format!("{g} = {{ steps = -5 }}"),
            Box::new(move |t: &mut Table| set(t, g, range(0.0, 30.0, -5))),
            vec!["grouser_height_mm".into(), "steps".into()],
        ),
        (
            "from-nan".into(),
            format!("{g} = {{ from = nan }}"),
            Box::new(move |t: &mut Table| set(t, g, range(NAN, 30.0, 31))),
            vec!["grouser_height_mm".into(), "finite".into()],
        ),
        (
            "values-empty".into(),
            "grid.slip = []".into(),
            Box::new(|t: &mut Table| set(t, "grid.slip", floats(&[]))),
            vec!["grid.slip".into(), "at least one".into()],
        ),
        (
            "values-nan".into(),
            "grid.load_n = [nan]".into(),
            Box::new(|t: &mut Table| set(t, "grid.load_n", floats(&[NAN]))),
            vec!["grid.load_n".into(), "finite".into()],
        ),
        (
            "width-negative".into(),
            "grid.track_width_mm = [-340]".into(),
            Box::new(|t: &mut Table| set(t, "grid.track_width_mm", floats(&[-340.0]))),
            vec!["track_width_mm".into(), "1 ..= 5000".into()],
        ),
        (
            "slip-high".into(),
            "grid.slip = [1.5]".into(),
            Box::new(|t: &mut Table| set(t, "grid.slip", floats(&[1.5]))),
            vec!["grid.slip".into(), "0 ..= 1".into()],
        ),
        (
            "load-zero".into(),
            "grid.load_n = [0]".into(),
            Box::new(|t: &mut Table| set(t, "grid.load_n", floats(&[0.0]))),
            vec!["grid.load_n".into(), "allowed".into()],
        ),
        (
            "soils-empty".into(),
            "soils = []".into(),
            Box::new(|t: &mut Table| set(t, "soils", Value::Array(vec![]))),
            vec!["soils".into(), "at least one".into()],
        ),
        (
            "soils-unknown".into(),
            "soils = [\"nosuch\"]".into(),
            Box::new(|t: &mut Table| set(t, "soils", Value::Array(vec![s("nosuch")]))),
            vec!["soils".into(), "beach-sand, dry-sand".into()],
        ),
        (
            "plot-axis".into(),
            "plot.x = \"colour\"".into(),
            Box::new(|t: &mut Table| set(t, "plot.x", s("colour"))),
            vec!["plot.x".into(), "allowed axes".into()],
        ),
        (
            "mode-unknown".into(),
            "mode = \"quantum\"".into(),
            Box::new(|t: &mut Table| set(t, "mode", s("quantum"))),
            vec!["mode".into(), "analytic".into(), "vehicle".into()],
        ),
        (
            "vehicle-load".into(),
            "mode = \"vehicle\" with load_n = [5000]".into(),
            Box::new(|t: &mut Table| {
                set(t, "mode", s("vehicle"));
                set(t, "grid.load_n", floats(&[5000.0]));
            }),
            vec!["grid.load_n".into(), "allowed".into()],
        ),
    ];
    edits.extend(structural_edits(
        "grid.track_pitch_mm",
        "grid.slip",
        "grid.slip",
    ));
    let mut cases = edited(
        "sweep",
        "sweeps/grouser.toml",
        "plan.toml",
        &["sweep", "plan.toml", "--out", "out"],
        edits,
    );
    // Every case fails when evaluated (grouser base wider than the pitch): a failed sweep.
    let mut t = asset_table("sweeps/grouser.toml");
    set(&mut t, "grid.grouser_base_mm", floats(&[500.0]));
    cases.push(
        Case::new(
            "sweep-every-case-fails",
            "sweep",
            "grid.grouser_base_mm = [500] (wider than every spacing)",
        )
        .file("plan.toml", text(&t))
        .args(&["sweep", "plan.toml", "--out", "out"])
        .expect(1, &["plan.toml", "failed", "grouser_base"]),
    );
    cases.push(
        Case::new(
            "sweep-missing-plan",
            "sweep",
            "plan file that does not exist",
        )
        .args(&["sweep", "nosuch-plan.toml", "--out", "out"])
        .expect(2, &["nosuch-plan.toml", "No such file"]),
    );
    cases.push(
        Case::new(
            "sweep-merge-nothing",
            "sweep",
            "sweep merge of a folder with no shards",
        )
        .file("shards/keep", "")
        .args(&["sweep", "merge", "shards", "--out", "out"])
        .expect(2, &["shards", "sweep-shard-"]),
    );
    cases.push(
        Case::new(
            "sweep-merge-garbage",
            "sweep",
            "sweep merge of a shard file that is not JSON",
        )
        .file("shards/sweep-shard-1-of-2.json", "{ not json")
        .args(&["sweep", "merge", "shards", "--out", "out"])
        .expect(2, &["sweep-shard-1-of-2.json", "line"]),
    );
    cases
}

fn beach_cases() -> Vec<Case> {
    let fields: &[(&str, &str, &[f64])] = &[
        ("water_level_m", "-10000 ..= 10000", &[NAN]),
        ("width_m", "0 < width_m <= 10000", &[NAN, -12.0, 0.0]),
        ("transition_m", "allowed", &[NAN, -2.0]),
        ("rounding_m", "allowed", &[NAN, -3.0, 100.0]),
        ("undulation.amplitude_m", "allowed", &[NAN, -0.05]),
        ("undulation.wavelength_m", "allowed", &[NAN, 0.0]),
    ];
    let mut edits = numeric_edits(fields);
    let profile = |pts: &[[f64; 2]]| Value::Array(pts.iter().map(|p| floats(p)).collect());
    edits.push((
        "profile-one-point".into(),
        "profile = [[-60, -3]]".into(),
        Box::new(move |t: &mut Table| set(t, "profile", profile(&[[-60.0, -3.0]]))),
        vec!["profile".into(), "at least two".into()],
    ));
    edits.push((
        "profile-decreasing".into(),
        "profile x not increasing".into(),
        Box::new(move |t: &mut Table| {
            set(
                t,
                "profile",
                profile(&[[-60.0, -3.0], [100.0, 3.7], [50.0, 1.0]]),
            )
        }),
        vec!["profile".into(), "increasing".into()],
    ));
    edits.push((
        "profile-nan".into(),
        "profile point z = NaN".into(),
        Box::new(move |t: &mut Table| set(t, "profile", profile(&[[-60.0, -3.0], [100.0, NAN]]))),
        vec!["profile".into(), "allowed".into()],
    ));
    edits.push((
        "zones-empty".into(),
        "zones = []".into(),
        Box::new(|t: &mut Table| set(t, "zones", Value::Array(vec![]))),
        vec!["zones".into(), "at least one".into()],
    ));
    edits.push((
        "zone-soil".into(),
        "zones[1].soil = \"nosuch\"".into(),
        Box::new(|t: &mut Table| {
            t.get_mut("zones").unwrap().as_array_mut().unwrap()[1]
                .as_table_mut()
                .unwrap()
                .insert("soil".into(), s("nosuch"));
        }),
        vec!["zones[1].soil".into(), "beach-sand, dry-sand".into()],
    ));
    edits.push((
        "zone-order".into(),
        "zones[2].from_x_m = -50 (before zones[1])".into(),
        Box::new(|t: &mut Table| {
            t.get_mut("zones").unwrap().as_array_mut().unwrap()[2]
                .as_table_mut()
                .unwrap()
                .insert("from_x_m".into(), f(-50.0));
        }),
        vec!["zones[2].from_x_m".into(), "increasing".into()],
    ));
    edits.extend(structural_edits("tide_m", "water_level_m", "width_m"));
    let mut mission = tiny_mission("beach-tow");
    set(&mut mission, "beach_tow.beach", s("beach.toml"));
    edited(
        "beach",
        "terrain/beach.toml",
        "beach.toml",
        &["run", "mission.toml"],
        edits,
    )
    .into_iter()
    .map(|c| c.file("mission.toml", text(&mission)))
    .collect()
}

fn bounds_cases() -> Vec<Case> {
    let bounds = |edit: &dyn Fn(&mut Table)| {
        let mut t = Table::new();
        for (k, [lo, hi]) in [
            ("track_width_mm", [1.0, 340.0]),
            ("track_length_mm", [1.0, 870.0]),
            ("grouser_height_mm", [0.0, 75.0]),
            ("grouser_spacing_mm", [50.0, 150.0]),
            ("v_angle_deg", [0.0, 89.0]),
        ] {
            t.insert(k.into(), floats(&[lo, hi]));
        }
        edit(&mut t);
        text(&t)
    };
    let args = [
        "optimize",
        "--bounds",
        "bounds.toml",
        "--runs",
        "1",
        "--iterations",
        "5",
        "--whales",
        "5",
        "--out",
        "out",
    ];
    [
        (
            "reversed",
            "track_width_mm = [340, 1]",
            bounds(&|t| set(t, "track_width_mm", floats(&[340.0, 1.0]))),
            vec!["track_width_mm", "lower <= upper"],
        ),
        (
            "nan",
            "v_angle_deg = [0, NaN]",
            bounds(&|t| set(t, "v_angle_deg", floats(&[0.0, NAN]))),
            vec!["v_angle_deg", "finite"],
        ),
        (
            "negative",
            "track_length_mm = [-870, 870]",
            bounds(&|t| set(t, "track_length_mm", floats(&[-870.0, 870.0]))),
            vec!["track_length_mm", "allowed"],
        ),
        (
            "unknown",
            "unknown key belt_depth_m",
            bounds(&|t| set(t, "belt_depth_m", floats(&[0.0, 1.0]))),
            vec!["belt_depth_m", "expected one of"],
        ),
        (
            "missing",
            "v_angle_deg removed",
            bounds(&|t| remove(t, "v_angle_deg")),
            vec!["v_angle_deg", "missing"],
        ),
    ]
    .into_iter()
    .map(|(id, input, body, has)| {
        Case::new(format!("bounds-{id}"), "bounds", input)
            .file("bounds.toml", body)
            .args(&args)
            .expect(2, &[&["bounds.toml"][..], &has].concat())
    })
    .collect()
}

/// Every case of these files.
pub fn cases() -> Vec<Case> {
    let mut all = soil_cases();
    all.extend(calibration_cases());
    all.extend(targets_cases());
    all.extend(sweep_cases());
    all.extend(beach_cases());
    all.extend(bounds_cases());
    all
}
