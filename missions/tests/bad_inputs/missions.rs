//! Mission files (`uatv run mission.toml`): every numeric field of every kind NaN, negative
//! and beyond its range; unknown, missing and mistyped keys; bad kinds and sections; bad
//! soil, vehicle and beach references; the `[drawbar_pull.dem_patch]` fields; mission names
//! that would write outside `out/`.

use toml::{Table, Value};

use crate::fixtures::{asset, f, floats, remove, s, set, text, tiny_mission, tiny_rig};
use crate::harness::{After, Case};

const NAN: f64 = f64::NAN;

fn short(kind: &str) -> &'static str {
    match kind {
        "drawbar-pull" => "dp",
        "grade-climb" => "gc",
        _ => "bt",
    }
}

/// A mission case: the tiny mission of `kind` edited by `edit`, run with `uatv run`.
fn mission(id: &str, kind: &str, input: &str, edit: impl FnOnce(&mut Table)) -> Case {
    let mut t = tiny_mission(kind);
    edit(&mut t);
    Case::new(
        format!("mission-{}-{id}", short(kind)),
        "mission",
        format!("{kind}: {input}"),
    )
    .file("mission.toml", text(&t))
    .args(&["run", "mission.toml"])
}

/// A `[beach_tow.dem_patch]` case: (id, input as described, the edit, what the error names).
type PatchCase = (
    &'static str,
    &'static str,
    fn(&mut Table),
    &'static [&'static str],
);

/// A numeric field: (kind, dotted path, name in messages, allowed range as printed, bad values).
type Field = (
    &'static str,
    &'static str,
    &'static str,
    &'static str,
    &'static [f64],
);

const NUMERIC: &[Field] = &[
    (
        "drawbar-pull",
        "sim.dt_s",
        "dt_s",
        "0.0001 ..= 0.01",
        &[NAN, -0.004, 0.0, 1.0],
    ),
    (
        "drawbar-pull",
        "sim.passive_mobilisation_ratio",
        "passive_mobilisation_ratio",
        "0.001 ..= 0.1",
        &[NAN, -0.02, 5.0],
    ),
    ("grade-climb", "sim.dt_s", "dt_s", "0.0001 ..= 0.01", &[NAN]),
    ("beach-tow", "sim.dt_s", "dt_s", "0.0001 ..= 0.01", &[NAN]),
    (
        "drawbar-pull",
        "drawbar_pull.belt_speed_m_s",
        "belt_speed_m_s",
        "0.05 ..= 5",
        &[NAN, -1.0, 0.0, 50.0],
    ),
    (
        "drawbar-pull",
        "drawbar_pull.operating_slip",
        "operating_slip",
        "0.01 ..= 0.9",
        &[NAN, -0.1, 1.5],
    ),
    (
        "drawbar-pull",
        "drawbar_pull.settle_s",
        "settle_s",
        "0.1 ..= 600",
        &[NAN, -2.0, 1e9],
    ),
    (
        "drawbar-pull",
        "drawbar_pull.measure_s",
        "measure_s",
        "0.01 ..= 600",
        &[NAN, -1.0, 0.0],
    ),
    (
        "grade-climb",
        "grade_climb.belt_speed_m_s",
        "belt_speed_m_s",
        "0.05 ..= 5",
        &[NAN, -1.0, 50.0],
    ),
    (
        "grade-climb",
        "grade_climb.operating_slip",
        "operating_slip",
        "0.01 ..= 0.9",
        &[NAN, -0.1, 1.5],
    ),
    (
        "grade-climb",
        "grade_climb.tolerance_deg",
        "tolerance_deg",
        "0.001 ..= 5",
        &[NAN, -0.05, 0.0],
    ),
    (
        "grade-climb",
        "grade_climb.settle_s",
        "settle_s",
        "0.1 ..= 600",
        &[NAN, -3.0],
    ),
    (
        "grade-climb",
        "grade_climb.measure_s",
        "measure_s",
        "0.01 ..= 600",
        &[NAN, -1.0],
    ),
    (
        "beach-tow",
        "beach_tow.cell_m",
        "cell_m",
        "0.02 ..= 1",
        &[NAN, -0.1, 0.0],
    ),
    (
        "beach-tow",
        "beach_tow.lookahead_m",
        "lookahead_m",
        "0.5 ..= 100",
        &[NAN, -6.0],
    ),
    (
        "beach-tow",
        "beach_tow.belt_speed_m_s",
        "belt_speed_m_s",
        "0.05 ..= 5",
        &[NAN, -1.0],
    ),
    (
        "beach-tow",
        "beach_tow.heading_gain_m_s_rad",
        "heading_gain_m_s_rad",
        "0 ..= 20",
        &[NAN, -2.0],
    ),
    (
        "beach-tow",
        "beach_tow.stall_slip",
        "stall_slip",
        "0.05 ..= 1",
        &[NAN, -0.6],
    ),
    (
        "beach-tow",
        "beach_tow.stall_s",
        "stall_s",
        "0.1 ..= 600",
        &[NAN, -3.0],
    ),
    (
        "beach-tow",
        "beach_tow.time_limit_s",
        "time_limit_s",
        "0.1 ..= 3600",
        &[NAN, -240.0, 1e9],
    ),
    (
        "beach-tow",
        "beach_tow.hull_size_m[0]",
        "hull_size_m[0]",
        "0.1 ..= 20",
        &[NAN, -3.2],
    ),
    (
        "beach-tow",
        "beach_tow.hull_size_m[2]",
        "hull_size_m[2]",
        "0.1 ..= 20",
        &[0.0],
    ),
    (
        "beach-tow",
        "beach_tow.hitch_m[0]",
        "hitch_m[0]",
        "-10 ..= 10",
        &[NAN, -100.0],
    ),
    (
        "beach-tow",
        "beach_tow.propulsor.bollard_pull_n",
        "bollard_pull_n",
        "0 ..= 1000000",
        &[NAN, -4000.0],
    ),
    (
        "beach-tow",
        "beach_tow.propulsor.max_speed_m_s",
        "max_speed_m_s",
        "0.1 ..= 20",
        &[NAN, -2.5, 0.0],
    ),
    (
        "beach-tow",
        "beach_tow.propulsor.afloat_share",
        "afloat_share",
        "0 ..= 1",
        &[NAN, -0.5, 2.0],
    ),
    (
        "beach-tow",
        "beach_tow.propulsor.input_power_w",
        "input_power_w",
        "0 ..= 10000000",
        &[NAN, -34000.0],
    ),
    (
        "beach-tow",
        "beach_tow.pipeline.segment_length_m",
        "segment_length_m",
        "[0.1, 50]",
        &[NAN, -1.5, 0.0],
    ),
    (
        "beach-tow",
        "beach_tow.pipeline.outer_diameter_m",
        "outer_diameter_m",
        "[0.01, 2]",
        &[NAN, -0.25],
    ),
    (
        "beach-tow",
        "beach_tow.pipeline.mass_per_m_kg_m",
        "mass_per_m_kg_m",
        "[0.1, 2000]",
        &[NAN, -50.0],
    ),
    (
        "beach-tow",
        "beach_tow.pipeline.friction",
        "friction",
        "[0, 2]",
        &[NAN, -0.5],
    ),
];

/// Integer fields: (kind, dotted path, name, range as printed, too large a value).
const INTEGER: &[(&str, &str, &str, &str, i64)] = &[
    (
        "drawbar-pull",
        "sim.solver_iterations",
        "solver_iterations",
        "1 ..= 50",
        1000,
    ),
    (
        "drawbar-pull",
        "sim.stations",
        "stations",
        "2 ..= 400",
        100000,
    ),
    (
        "beach-tow",
        "beach_tow.pipeline.segments",
        "segments",
        "1 ..= 500",
        100000,
    ),
    (
        "beach-tow",
        "beach_tow.capacity.max_segments",
        "max_segments",
        "2 ..= 500",
        100000,
    ),
];

fn label(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v == 0.0 {
        "zero".into()
    } else if v < 0.0 {
        "neg".into()
    } else {
        "high".into()
    }
}

fn numeric_cases() -> Vec<Case> {
    let mut cases = Vec::new();
    for &(kind, path, name, range, values) in NUMERIC {
        for &v in values {
            let id = format!("{}-{}", path.replace(['[', ']'], ""), label(v));
            cases.push(
                mission(&id, kind, &format!("{path} = {v}"), |t| set(t, path, f(v)))
                    .expect(2, &["mission.toml", name, range]),
            );
        }
    }
    for &(kind, path, name, range, high) in INTEGER {
        for (lbl, v) in [
            ("neg", Value::Integer(-1)),
            ("zero", Value::Integer(0)),
            ("high", Value::Integer(high)),
            ("nan", f(NAN)),
        ] {
            let input = format!("{path} = {v}");
            cases.push(
                mission(&format!("{path}-{lbl}"), kind, &input, |t| set(t, path, v))
                    .expect(2, &["mission.toml", name, range]),
            );
        }
    }
    // Lists: each element checked.
    let list = [
        (
            "drawbar-pull",
            "drawbar_pull.slips",
            "slips",
            "0 ..= 0.9",
            vec![0.1, NAN],
        ),
        (
            "drawbar-pull",
            "drawbar_pull.slips",
            "slips",
            "0 ..= 0.9",
            vec![-0.1, 0.1],
        ),
        (
            "drawbar-pull",
            "drawbar_pull.slips",
            "slips",
            "0 ..= 0.9",
            vec![0.1, 1.0],
        ),
        (
            "grade-climb",
            "grade_climb.slopes_deg",
            "slopes_deg",
            "0 ..= 60",
            vec![0.0, NAN],
        ),
        (
            "grade-climb",
            "grade_climb.slopes_deg",
            "slopes_deg",
            "0 ..= 60",
            vec![-5.0, 5.0],
        ),
        (
            "grade-climb",
            "grade_climb.slopes_deg",
            "slopes_deg",
            "0 ..= 60",
            vec![5.0, 95.0],
        ),
        (
            "grade-climb",
            "grade_climb.slopes_deg",
            "slopes_deg",
            "increase",
            vec![10.0, 5.0],
        ),
        (
            "grade-climb",
            "grade_climb.slopes_deg",
            "slopes_deg",
            "2 ..= 100",
            vec![5.0],
        ),
        (
            "beach-tow",
            "beach_tow.start_m",
            "start_m",
            "allowed x",
            vec![NAN, 0.0],
        ),
        (
            "beach-tow",
            "beach_tow.start_m",
            "start_m",
            "allowed x",
            vec![-500.0, 0.0],
        ),
        (
            "beach-tow",
            "beach_tow.start_m",
            "start_m",
            "allowed x",
            vec![-20.0, 50.0],
        ),
        (
            "beach-tow",
            "beach_tow.steady_x_m",
            "steady_x_m",
            "allowed",
            vec![65.5, 60.0],
        ),
        (
            "beach-tow",
            "beach_tow.steady_x_m",
            "steady_x_m",
            "allowed",
            vec![NAN, 65.5],
        ),
    ];
    for (k, (kind, path, name, range, values)) in list.into_iter().enumerate() {
        let input = format!("{path} = {values:?}");
        cases.push(
            mission(&format!("{path}-list{k}"), kind, &input, |t| {
                set(t, path, floats(&values))
            })
            .expect(2, &["mission.toml", name, range]),
        );
    }
    let waypoints = [
        (
            "off-beach",
            "[[10.0, 2.5], [500.0, 2.5]]",
            "waypoints_m[1]",
            "allowed x",
        ),
        (
            "nan",
            "[[10.0, 2.5], [nan, 2.5]]",
            "waypoints_m[1]",
            "allowed x",
        ),
        (
            "short-leg",
            "[[10.0, 2.5], [10.5, 2.5]]",
            "waypoints_m[1]",
            "allowed legs",
        ),
        ("empty", "[]", "waypoints_m", "at least one"),
    ];
    for (lbl, value, name, range) in waypoints {
        let v: Value = format!("x = {value}").parse::<Table>().unwrap()["x"].clone();
        cases.push(
            mission(
                &format!("waypoints-{lbl}"),
                "beach-tow",
                &format!("beach_tow.waypoints_m = {value}"),
                |t| set(t, "beach_tow.waypoints_m", v),
            )
            .expect(2, &["mission.toml", name, range]),
        );
    }
    cases
}

fn structure_cases() -> Vec<Case> {
    let mut cases = Vec::new();
    let unknown = [
        ("drawbar-pull", "speed", "expected one of"),
        ("drawbar-pull", "sim.substeps", "expected one of"),
        ("drawbar-pull", "drawbar_pull.slip", "expected one of"),
        ("grade-climb", "grade_climb.slope_deg", "expected one of"),
        ("beach-tow", "beach_tow.waypoint_m", "expected one of"),
        (
            "beach-tow",
            "beach_tow.propulsor.thrust_n",
            "expected one of",
        ),
        (
            "beach-tow",
            "beach_tow.pipeline.length_m",
            "expected one of",
        ),
    ];
    for (kind, path, allowed) in unknown {
        let key = path.rsplit('.').next().unwrap();
        cases.push(
            mission(
                &format!("unknown-{path}"),
                kind,
                &format!("unknown key {path} = 1.0"),
                |t| set(t, path, f(1.0)),
            )
            .expect(2, &["mission.toml", key, allowed]),
        );
    }
    let missing = [
        ("drawbar-pull", "name"),
        ("drawbar-pull", "kind"),
        ("drawbar-pull", "vehicle"),
        ("drawbar-pull", "drawbar_pull.belt_speed_m_s"),
        ("drawbar-pull", "sim.dt_s"),
        ("grade-climb", "grade_climb.slopes_deg"),
        ("beach-tow", "beach_tow.cell_m"),
        ("beach-tow", "beach_tow.propulsor.bollard_pull_n"),
        ("beach-tow", "beach_tow.pipeline.segments"),
    ];
    for (kind, path) in missing {
        let key = path.rsplit('.').next().unwrap();
        cases.push(
            mission(
                &format!("missing-{path}"),
                kind,
                &format!("key {path} removed"),
                |t| remove(t, path),
            )
            .expect(2, &["mission.toml", key, "missing"]),
        );
    }
    let wrong = [
        (
            "drawbar-pull",
            "drawbar_pull.belt_speed_m_s",
            s("fast"),
            "belt_speed_m_s",
        ),
        ("drawbar-pull", "drawbar_pull.slips", f(0.1), "slips"),
        ("grade-climb", "sim.stations", s("ten"), "stations"),
        ("beach-tow", "beach_tow.undulation", s("yes"), "undulation"),
        (
            "beach-tow",
            "beach_tow.hull_size_m",
            floats(&[3.2, 1.8]),
            "hull_size_m",
        ),
    ];
    for (kind, path, v, key) in wrong {
        let input = format!("{path} = {v} (wrong type)");
        cases.push(
            mission(&format!("type-{path}"), kind, &input, |t| set(t, path, v))
                .expect(2, &["mission.toml", key, "expected"]),
        );
    }
    cases.push(
        mission(
            "kind-unknown",
            "drawbar-pull",
            "kind = \"drag-race\"",
            |t| set(t, "kind", s("drag-race")),
        )
        .expect(
            2,
            &[
                "mission.toml",
                "kind",
                "drawbar-pull",
                "grade-climb",
                "beach-tow",
            ],
        ),
    );
    for (kind, other, section) in [
        ("drawbar-pull", "grade-climb", "grade_climb"),
        ("grade-climb", "beach-tow", "beach_tow"),
        ("beach-tow", "drawbar-pull", "drawbar_pull"),
    ] {
        cases.push(
            mission(
                &format!("section-missing-{other}"),
                kind,
                &format!("kind = \"{other}\" without [{section}]"),
                |t| set(t, "kind", s(other)),
            )
            .expect(2, &["mission.toml", "kind", section]),
        );
    }
    cases.push(
        Case::new(
            "mission-dp-toml-syntax",
            "mission",
            "drawbar-pull: unterminated table header",
        )
        .file(
            "mission.toml",
            tiny_rig().replace("[drawbar_pull]", "[drawbar_pull"),
        )
        .args(&["run", "mission.toml"])
        .expect(2, &["mission.toml", "line"]),
    );
    cases.push(
        Case::new("mission-empty-file", "mission", "an empty mission file")
            .file("mission.toml", "")
            .args(&["run", "mission.toml"])
            .expect(2, &["mission.toml", "missing", "name"]),
    );
    cases.push(
        Case::new(
            "mission-not-utf8",
            "mission",
            "mission file of invalid UTF-8 bytes",
        )
        .file("mission.toml", b"name = \"\xff\xfe\"\n".to_vec())
        .args(&["run", "mission.toml"])
        .expect(2, &["mission.toml"]),
    );
    cases.push(
        Case::new(
            "mission-nonexistent",
            "mission",
            "mission file that does not exist",
        )
        .args(&["run", "nosuch-mission.toml"])
        .expect(2, &["nosuch-mission.toml", "No such file"]),
    );
    cases.push(
        Case::new("mission-is-a-folder", "mission", "mission path is a folder")
            .file("adir/keep", "")
            .args(&["run", "adir"])
            .expect(2, &["adir", "Is a directory"]),
    );
    cases
}

fn reference_cases() -> Vec<Case> {
    let mut cases = Vec::new();
    let refs = [
        ("soil", "nosuch-soil", "soil", "beach-sand, dry-sand"),
        ("soil", "nosuch-soil.toml", "soil", "nosuch-soil.toml"),
        ("soil", "", "soil", "beach-sand, dry-sand"),
        ("vehicle", "nosuch.urdf", "vehicle", "nosuch.urdf"),
        ("vehicle", "nosuch", "vehicle", "pre, mid, post"),
        ("vehicle", "", "vehicle", "pre, mid, post"),
    ];
    for (k, (key, value, field, allowed)) in refs.into_iter().enumerate() {
        cases.push(
            mission(
                &format!("ref-{key}{k}"),
                "drawbar-pull",
                &format!("{key} = \"{value}\""),
                |t| set(t, key, s(value)),
            )
            .expect(2, &["mission.toml", field, allowed]),
        );
    }
    cases.push(
        mission(
            "ref-beach-missing",
            "beach-tow",
            "beach_tow.beach = \"nosuch-beach.toml\"",
            |t| set(t, "beach_tow.beach", s("nosuch-beach.toml")),
        )
        .expect(2, &["mission.toml", "beach", "nosuch-beach.toml"]),
    );
    cases.push(
        Case::new(
            "mission-soil-file-bad",
            "mission",
            "drawbar-pull: soil = \"soil.toml\" whose kc is NaN",
        )
        .file("mission.toml", {
            let mut t = tiny_mission("drawbar-pull");
            set(&mut t, "soil", s("soil.toml"));
            text(&t)
        })
        .file(
            "soil.toml",
            asset("soils/dry-sand.toml").replace("kc = ", "kc = nan #"),
        )
        .args(&["run", "mission.toml"])
        .expect(2, &["mission.toml", "soil.toml", "kc", "0 ..= 100000000"]),
    );
    // `--soil` on the command line wins over the file's `soil =`, as `--vehicle` does.
    cases.push(
        Case::new(
            "mission-soil-flag-wins",
            "mission",
            "soil = \"clay\" in the file, run with --soil dry-sand",
        )
        .file("mission.toml", {
            let mut t = tiny_mission("drawbar-pull");
            set(&mut t, "soil", s("clay"));
            text(&t)
        })
        .args(&["run", "mission.toml", "--soil", "dry-sand", "--out", "out"])
        .expect(0, &[])
        .after(After::Contains(
            "out/results.json".into(),
            "\"soil\": \"dry-sand\"".into(),
        )),
    );
    let patch = [
        (
            "track",
            Value::Integer(7),
            "\"fl\", \"fr\", \"rl\" or \"rr\"",
        ),
        (
            "track",
            Value::Integer(-1),
            "\"fl\", \"fr\", \"rl\" or \"rr\"",
        ),
        ("scale", f(0.0), "1 ..= 20"),
        ("scale", f(NAN), "1 ..= 20"),
        ("scale", f(-5.0), "1 ..= 20"),
        ("scale", f(1000.0), "1 ..= 20"),
        ("seed", Value::Integer(-1), "0 ..= 9223372036854775807"),
        ("seed", f(2.5), "0 ..= 9223372036854775807"),
        // The lane's bounds at the default 15 mm particles: 8 diameters deep, 2 clear.
        ("depth_m", f(0.1), "0.24 ..= 3 m"),
        ("depth_m", f(NAN), "0.24 ..= 3 m"),
        ("depth_m", f(5.0), "0.24 ..= 3 m"),
        ("wall_gap_m", f(-0.2), "0.06 ..= 3 m"),
        ("free_m", f(0.01), "0.06 ..= 100 m"),
        ("free_m", f(NAN), "0.06 ..= 100 m"),
        ("free_m", f(1e3), "0.06 ..= 100 m"),
    ];
    for (k, (key, v, range)) in patch.into_iter().enumerate() {
        let input = format!("[drawbar_pull.dem_patch] {key} = {v}");
        cases.push(
            mission(
                &format!("dem_patch-{key}{k}"),
                "drawbar-pull",
                &input,
                |t| set(t, &format!("drawbar_pull.dem_patch.{key}"), v),
            )
            // A bad track or seed fails to read: the TOML error shows its line, not the
            // table's name.
            .expect(
                2,
                &[
                    "mission.toml",
                    if key == "scale" || key.ends_with("_m") {
                        "dem_patch"
                    } else {
                        key
                    },
                    key,
                    range,
                ],
            ),
        );
    }
    cases.push(
        mission(
            "dem_patch-unknown",
            "drawbar-pull",
            "[drawbar_pull.dem_patch] radius = 3.0",
            |t| set(t, "drawbar_pull.dem_patch.radius", f(3.0)),
        )
        .expect(2, &["mission.toml", "radius", "`track`, `scale`, `seed`"]),
    );
    // `[beach_tow.dem_patch]`: each case a valid patch (fl, scale 12, x 32–38 m) with one
    // field made bad.
    let beach_patch: [PatchCase; 9] = [
        (
            "scale",
            "scale = 0.5",
            |t| set(t, "beach_tow.dem_patch.scale", f(0.5)),
            &["scale", "1 ..= 20"],
        ),
        (
            "seed",
            "seed = -3",
            |t| set(t, "beach_tow.dem_patch.seed", Value::Integer(-3)),
            &["seed", "0 ..= 9223372036854775807"],
        ),
        (
            "depth",
            "depth_m = 0.5 (36 mm particles: at least 0.576 m)",
            |t| set(t, "beach_tow.dem_patch.depth_m", f(0.5)),
            &["beach_tow.dem_patch", "depth_m", "0.576 ..= 3 m"],
        ),
        (
            "free",
            "free_m = 0.1 (36 mm particles: at least 0.144 m)",
            |t| set(t, "beach_tow.dem_patch.free_m", f(0.1)),
            &["beach_tow.dem_patch", "free_m", "0.144 ..= 100 m"],
        ),
        (
            "track",
            "track = \"left\"",
            |t| set(t, "beach_tow.dem_patch.track", s("left")),
            &["track", "\"all\""],
        ),
        (
            "zone",
            "zone = \"berm\"",
            |t| set(t, "beach_tow.dem_patch.zone", s("berm")),
            &["beach_tow.dem_patch.zone", "dry-sand"],
        ),
        (
            "x_m",
            "x_m = [38, 32]",
            |t| set(t, "beach_tow.dem_patch.x_m", floats(&[38.0, 32.0])),
            &["beach_tow.dem_patch.x_m", "from < to"],
        ),
        (
            "slope",
            "x_m = [60, 75] (the dune toe)",
            |t| set(t, "beach_tow.dem_patch.x_m", floats(&[60.0, 75.0])),
            &["beach_tow.dem_patch", "slope", "5°"],
        ),
        (
            "where",
            "no zone, no x_m",
            |t| remove(t, "beach_tow.dem_patch.x_m"),
            &["beach_tow.dem_patch", "zone", "x_m"],
        ),
    ];
    for (id, input, edit, expect) in beach_patch {
        cases.push(
            mission(
                &format!("dem_patch-{id}"),
                "beach-tow",
                &format!("[beach_tow.dem_patch] {input}"),
                |t| {
                    set(t, "beach_tow.dem_patch.track", s("fl"));
                    set(t, "beach_tow.dem_patch.scale", f(12.0));
                    set(t, "beach_tow.dem_patch.x_m", floats(&[32.0, 38.0]));
                    edit(t);
                },
            )
            .expect(2, &[&["mission.toml"], expect].concat()),
        );
    }
    // Names become folders under out/: nothing may be written outside it.
    for (lbl, name, escapes) in [
        ("dotdot", "../escaped", "escaped"),
        ("absolute", "{dir}/abs-out", "abs-out"),
        ("empty", "", "out/results.json"),
    ] {
        cases.push(
            mission(
                &format!("name-{lbl}"),
                "drawbar-pull",
                &format!("name = \"{name}\""),
                |t| set(t, "name", s(name)),
            )
            .expect(2, &["mission.toml", "name"])
            .after(After::Absent(escapes.into())),
        );
    }
    cases
}

/// Every mission-file case.
pub fn cases() -> Vec<Case> {
    let mut all = numeric_cases();
    all.extend(structure_cases());
    all.extend(reference_cases());
    all
}
