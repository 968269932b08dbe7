//! Command-line flags (every numeric flag of every subcommand NaN, negative and, where the
//! range excludes it, zero), vehicle and soil names, output paths, and stdout closed under a
//! printing command (`uatv … | head`).

use crate::fixtures::{asset, text, tiny_mission, tiny_rig, tiny_tow};
use crate::harness::{After, Case};

/// A numeric flag: (subcommand and fixed arguments, flag, allowed range as printed, bad values).
type Flag = (
    &'static [&'static str],
    &'static str,
    &'static str,
    &'static [&'static str],
);

const QUICK_BIN: &[&str] = &["soil-bin", "--dem", "--quick", "--out", "out"];
/// `optimize` with the defaults: the flag under test is one of its fast-run flags.
const FAST_OPT: &[&str] = &["optimize", "--out", "out"];

const FLAGS: &[Flag] = &[
    (
        &["model"],
        "--width-mm",
        "1 ..= 5000",
        &["nan", "-340", "0"],
    ),
    (
        &["model"],
        "--length-mm",
        "1 ..= 20000",
        &["nan", "-870", "0"],
    ),
    (
        &["model"],
        "--grouser-height-mm",
        "0 ..= 500",
        &["nan", "-3.8"],
    ),
    (
        &["model"],
        "--spacing-mm",
        "1 ..= 2000",
        &["nan", "-113", "0"],
    ),
    (
        &["model"],
        "--v-angle-deg",
        "0 ..= 89",
        &["nan", "-16", "90"],
    ),
    (&["model"], "--grouser-base-mm", "allowed", &["nan", "-50"]),
    (
        &["model"],
        "--load-n",
        "0.001 ..= 100000000",
        &["nan", "-10000", "0"],
    ),
    (&["model"], "--slip", "0 ..= 1", &["nan", "-0.1", "1.5"]),
    (&["model"], "--slope-deg", "allowed", &["nan", "-90", "inf"]),
    (&["shoe"], "--width-mm", "1 ..= 5000", &["nan", "-280", "0"]),
    (
        &["shoe"],
        "--grouser-height-mm",
        "0 ..= 500",
        &["nan", "-15"],
    ),
    (
        &["shoe"],
        "--spacing-mm",
        "1 ..= 2000",
        &["nan", "-100", "0"],
    ),
    (&["shoe"], "--v-angle-deg", "0 ..= 89", &["nan", "-10"]),
    (&["shoe"], "--grouser-base-mm", "allowed", &["nan", "-50"]),
    (&["shoe"], "--load-n", "0 ..= 1000000", &["nan", "-1000"]),
    (&["shoe"], "--pressure-kpa", "allowed", &["nan", "-50"]),
    (&["shoe"], "--slip", "0 ..= 1", &["nan", "-1", "2"]),
    (
        &["soil-bin", "--dem", "--out", "out"],
        "--scale",
        "1 ..= 20",
        &["nan", "-1", "0"],
    ),
    (
        &["soil-test", "--dem"],
        "--scale",
        "1 ..= 8",
        &["nan", "-1", "0", "9"],
    ),
    (
        &["soil-test", "--dem"],
        "--plate-max-kpa",
        "10 ..= 1000",
        &["nan", "-60", "0", "5000"],
    ),
    (
        &["soil-test", "--dem"],
        "--grain-shear-modulus-mpa",
        "1 ..= 100000",
        &["nan", "-11.5", "0", "1e6"],
    ),
    (QUICK_BIN, "--width-mm", "1 ..= 5000", &["nan", "-280", "0"]),
    (
        QUICK_BIN,
        "--grouser-height-mm",
        "0 ..= 500",
        &["nan", "-15"],
    ),
    (
        QUICK_BIN,
        "--spacing-mm",
        "1 ..= 2000",
        &["nan", "-100", "0"],
    ),
    (QUICK_BIN, "--v-angle-deg", "0 ..= 80", &["nan", "-10"]),
    (QUICK_BIN, "--load-n", "0 ..= 1000000", &["nan", "-1000"]),
    (
        QUICK_BIN,
        "--plate-mm",
        "1 ..= 10000",
        &["nan", "-200", "0"],
    ),
    (QUICK_BIN, "--packings", "1 ..= 32", &["0", "33"]),
    (
        &["dp-curve", "--out", "out"],
        "--steps",
        "2 ..= 100000",
        &["0"],
    ),
    (
        &["dp-curve", "--out", "out"],
        "--steps",
        "2 ..= 100000",
        &["100000000000"],
    ),
    (FAST_OPT, "--whales", "at least 1", &["0"]),
    (FAST_OPT, "--iterations", "at least 1", &["0"]),
    (FAST_OPT, "--runs", "at least 1", &["0"]),
    (
        &["calibrate", "--dry-run"],
        "--starts",
        "at least 1",
        &["0"],
    ),
];

/// Integer flags given a negative number or NaN: clap's own usage error (status 2).
const INTEGER_FLAGS: &[(&[&str], &str)] = &[
    (&["dp-curve", "--out", "out"], "--steps"),
    (QUICK_BIN, "--packings"),
    (FAST_OPT, "--whales"),
    (FAST_OPT, "--iterations"),
    (FAST_OPT, "--runs"),
    (FAST_OPT, "--seed"),
    (&["calibrate", "--dry-run"], "--starts"),
];

fn label(v: &str) -> &'static str {
    match v {
        "nan" => "nan",
        "inf" => "inf",
        "0" => "zero",
        v if v.starts_with('-') => "neg",
        _ => "high",
    }
}

fn flag_cases() -> Vec<Case> {
    let mut cases = Vec::new();
    for &(base, flag, range, values) in FLAGS {
        for &v in values {
            let mut args = base.to_vec();
            let arg = format!("{flag}={v}");
            args.push(&arg);
            let cmd = base[0];
            cases.push(
                Case::new(
                    format!("flag-{cmd}{flag}-{}", label(v)),
                    "cli flag",
                    format!("uatv {}", args.join(" ")),
                )
                .args(&args)
                .expect(2, &[flag, range]),
            );
        }
    }
    for &(base, flag) in INTEGER_FLAGS {
        for v in ["-1", "nan"] {
            let mut args = base.to_vec();
            let arg = format!("{flag}={v}");
            args.push(&arg);
            cases.push(
                Case::new(
                    format!("flag-{}{flag}-{}", base[0], label(v)),
                    "cli flag",
                    format!("uatv {}", args.join(" ")),
                )
                .args(&args)
                .expect(2, &[flag, "invalid value"]),
            );
        }
    }
    for (k, shard) in ["0/3", "4/3", "1/0", "a/b", "-1/3", "3"]
        .into_iter()
        .enumerate()
    {
        let arg = format!("--shard={shard}");
        cases.push(
            Case::new(
                format!("flag-sweep--shard{k}"),
                "cli flag",
                format!("uatv sweep plan.toml {arg}"),
            )
            .file("plan.toml", asset("sweeps/grouser.toml"))
            .args(&["sweep", "plan.toml", &arg, "--out", "out"])
            .expect(2, &["--shard", "1 <= k <= n"]),
        );
    }
    for (k, (args, has)) in [
        (
            vec!["model", "--design", "huge"],
            vec!["--design", "pre, mid, post"],
        ),
        (
            vec!["run", "mission.toml", "--vehicle", "nosuch"],
            vec!["--vehicle", "pre, mid, post"],
        ),
        (
            vec!["run", "mission.toml", "--vehicle", "nosuch.urdf"],
            vec!["--vehicle", "nosuch.urdf"],
        ),
        (
            vec!["run", "mission.toml", "--vehicle", ""],
            vec!["--vehicle", "pre, mid, post"],
        ),
        (
            vec!["run", "mission.toml", "--soil", "nosuch"],
            vec!["--soil", "beach-sand, dry-sand"],
        ),
        (
            vec!["compare", "mission.toml", "--no-capacity", "--vehicles", ""],
            vec!["--vehicles", "pre, mid, post"],
        ),
        (
            vec![
                "compare",
                "mission.toml",
                "--no-capacity",
                "--vehicles",
                "pre,nosuch",
            ],
            vec!["--vehicles", "nosuch", "pre, mid, post"],
        ),
        (
            vec!["optimize", "--algo", "annealing"],
            vec!["--algo", "woa", "grid"],
        ),
        (
            vec!["calibrate", "--objective", "best", "--dry-run"],
            vec!["--objective", "least-squares", "minimax"],
        ),
        (vec!["frobnicate"], vec!["frobnicate", "subcommand"]),
        (vec!["model", "--no-such-flag"], vec!["--no-such-flag"]),
    ]
    .into_iter()
    .enumerate()
    {
        let mission = if args[0] == "compare" {
            tiny_tow()
        } else {
            tiny_rig()
        };
        cases.push(
            Case::new(
                format!("name-{}{k}", args[0]),
                "cli name",
                format!("uatv {}", args.join(" ")),
            )
            .file("mission.toml", mission)
            .args(&args)
            .expect(2, &has),
        );
    }
    cases
}

fn output_cases() -> Vec<Case> {
    let mut cases = Vec::new();
    let with_rig = |id: &str, input: &str, args: &[&str], has: &[&str]| {
        Case::new(format!("out-{id}"), "output path", input)
            .file("mission.toml", tiny_rig())
            .file("afile", "not a folder\n")
            .file("adir/keep", "")
            .args(args)
            .expect(2, has)
    };
    for (id, args, has) in [
        (
            "run-out-file",
            vec!["run", "mission.toml", "--out", "afile"],
            vec!["--out", "afile"],
        ),
        (
            "run-out-under-file",
            vec!["run", "mission.toml", "--out", "afile/sub"],
            vec!["--out", "afile"],
        ),
        (
            "run-out-proc",
            vec!["run", "mission.toml", "--out", "/proc/uatv-out"],
            vec!["--out", "/proc/uatv-out"],
        ),
        (
            "run-rrd-mcap-same",
            vec![
                "run",
                "mission.toml",
                "--rrd",
                "same.rec",
                "--mcap",
                "same.rec",
            ],
            vec!["--rrd", "--mcap", "same."],
        ),
        (
            "run-rrd-dir",
            vec!["run", "mission.toml", "--rrd", "adir"],
            vec!["--rrd", "adir"],
        ),
        (
            "run-mcap-under-file",
            vec!["run", "mission.toml", "--mcap", "afile/x.mcap"],
            vec!["--mcap", "afile"],
        ),
        (
            "dp-curve-out-file",
            vec!["dp-curve", "--out", "afile"],
            vec!["--out", "afile"],
        ),
        (
            "optimize-out-file",
            vec![
                "optimize",
                "--runs",
                "1",
                "--iterations",
                "5",
                "--whales",
                "5",
                "--out",
                "afile",
            ],
            vec!["--out", "afile"],
        ),
        (
            "soil-bin-out-file",
            vec!["soil-bin", "--dem", "--quick", "--out", "afile"],
            vec!["--out", "afile"],
        ),
        (
            "soil-bin-rrd-mcap-same",
            vec![
                "soil-bin", "--dem", "--quick", "--out", "out", "--rrd", "same.rec", "--mcap",
                "same.rec",
            ],
            vec!["--rrd", "--mcap", "same."],
        ),
        (
            "soil-bin-packings-recorded",
            vec![
                "soil-bin",
                "--dem",
                "--quick",
                "--packings",
                "2",
                "--rrd",
                "x.rrd",
            ],
            vec!["--packings 2", "recorded"],
        ),
        (
            "table6-rrd-mcap-same",
            vec!["table6", "--rrd", "same.rec", "--mcap", "same.rec"],
            vec!["--rrd", "--mcap", "same."],
        ),
        (
            "calibrate-outs-same",
            vec![
                "calibrate",
                "--soil-out",
                "same.toml",
                "--calibration-out",
                "same.toml",
            ],
            vec!["--soil-out", "--calibration-out", "same.toml"],
        ),
        (
            "calibrate-soil-out-dir",
            vec![
                "calibrate",
                "--soil-out",
                "adir",
                "--calibration-out",
                "cal.toml",
            ],
            vec!["--soil-out", "adir"],
        ),
    ] {
        cases.push(with_rig(
            id,
            &format!("uatv {}", args.join(" ")),
            &args,
            &has,
        ));
    }
    cases.push(
        Case::new(
            "out-sweep-out-file",
            "output path",
            "uatv sweep plan.toml --out afile",
        )
        .file("plan.toml", asset("sweeps/grouser.toml"))
        .file("afile", "not a folder\n")
        .args(&["sweep", "plan.toml", "--out", "afile"])
        .expect(2, &["--out", "afile"]),
    );
    let mut vehicle_plan: toml::Table = asset("sweeps/vehicle-grouser.toml").parse().unwrap();
    crate::fixtures::set(
        &mut vehicle_plan,
        "grid.grouser_height_mm",
        crate::fixtures::floats(&[5.0]),
    );
    cases.push(
        Case::new(
            "out-sweep-rrd-mcap-same",
            "output path",
            "uatv sweep vehicle-plan.toml --rrd same.rec --mcap same.rec",
        )
        .file("plan.toml", text(&vehicle_plan))
        .args(&[
            "sweep",
            "plan.toml",
            "--out",
            "out",
            "--rrd",
            "same.rec",
            "--mcap",
            "same.rec",
        ])
        .expect(2, &["--rrd", "--mcap", "same."]),
    );
    for (id, args, has) in [
        (
            "compare-out-file",
            vec!["compare", "mission.toml", "--no-capacity", "--out", "afile"],
            vec!["--out", "afile"],
        ),
        (
            "compare-rrd-mcap-same",
            vec![
                "compare",
                "mission.toml",
                "--no-capacity",
                "--out",
                "out",
                "--rrd",
                "same.rec",
                "--mcap",
                "same.rec",
            ],
            vec!["--rrd", "--mcap", "same."],
        ),
    ] {
        cases.push(
            Case::new(
                format!("out-{id}"),
                "output path",
                format!("uatv {}", args.join(" ")),
            )
            .file("mission.toml", tiny_tow())
            .file("afile", "not a folder\n")
            .args(&args)
            .expect(2, &has),
        );
    }
    // `uatv calibrate` with no flags, run where the shipped soil file is: it must not be
    // replaced without being asked to.
    cases.push(
        Case::new(
            "out-calibrate-overwrites-asset",
            "output path",
            "uatv calibrate in a checkout (no --soil-out)",
        )
        .file(
            "assets/soils/beach-sand.toml",
            // Marked, so that a rewrite with the same fit still shows.
            asset("soils/beach-sand.toml") + "# kept\n",
        )
        .file(
            "assets/calibration/beach-sand.toml",
            asset("calibration/beach-sand.toml") + "# kept\n",
        )
        // The fit goes to new files (out/calibrate/) unless --replace says otherwise.
        .args(&["calibrate"])
        .expect(0, &[])
        .after(After::Unchanged("assets/soils/beach-sand.toml".into()))
        .after(After::Unchanged(
            "assets/calibration/beach-sand.toml".into(),
        )),
    );
    cases
}

fn pipe_cases() -> Vec<Case> {
    let mut plan: toml::Table = asset("sweeps/grouser.toml").parse().unwrap();
    crate::fixtures::set(
        &mut plan,
        "grid.grouser_height_mm",
        crate::fixtures::floats(&[5.0]),
    );
    let printing: Vec<Vec<&str>> = vec![
        vec!["--help"],
        vec!["model", "--help"],
        vec!["--version"],
        vec!["model"],
        vec!["model", "--json"],
        vec!["shoe"],
        vec!["shoe", "--json"],
        vec!["shoe", "--table2"],
        vec!["table6"],
        vec!["table6", "--json"],
        vec!["calibrate", "--dry-run"],
        vec!["calibrate", "--dry-run", "--json"],
        vec![
            "optimize",
            "--runs",
            "1",
            "--iterations",
            "5",
            "--whales",
            "5",
            "--out",
            "out",
            "--json",
        ],
        vec!["dp-curve", "--out", "out"],
        vec!["sweep", "plan.toml", "--out", "out"],
        vec!["run", "mission.toml", "--out", "out"],
        vec![
            "compare",
            "tow.toml",
            "--no-capacity",
            "--out",
            "out",
            "--json",
        ],
    ];
    printing
        .into_iter()
        .enumerate()
        .map(|(k, args)| {
            Case::new(
                format!("pipe-{k:02}-{}", args[0].trim_start_matches('-')),
                "broken pipe",
                format!("uatv {} | (closed at once)", args.join(" ")),
            )
            .file("mission.toml", tiny_rig())
            .file("tow.toml", text(&tiny_mission("beach-tow")))
            .file("plan.toml", text(&plan))
            .args(&args)
            .closed_stdout()
            .expect(141, &[])
            .lacks(&["rror"])
        })
        .collect()
}

/// Every command-line case.
pub fn cases() -> Vec<Case> {
    let mut all = flag_cases();
    all.extend(output_cases());
    all.extend(pipe_cases());
    all
}
