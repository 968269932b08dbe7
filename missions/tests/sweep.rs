//! Sweeps: sharded runs merge to exactly the unsharded result; bad plans are named.

use std::path::{Path, PathBuf};

use missions::sweep::{self, Plan, Shard};

fn plan_file() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/sweeps/grouser.toml")
}

#[test]
fn three_shards_merge_to_the_unsharded_result() {
    let plan = Plan::load(&plan_file()).unwrap();
    let whole = sweep::run(&plan, Shard { k: 1, n: 1 }, &Default::default(), || {}).unwrap();
    assert_eq!(whole.rows.len(), plan.total_cases());
    let parts: Vec<_> = (1..=3)
        .map(|k| {
            let out = sweep::run(&plan, Shard { k, n: 3 }, &Default::default(), || {}).unwrap();
            // Round-trip through the JSON files a cluster job would write.
            let text = serde_json::to_string(&out).unwrap();
            (
                PathBuf::from(format!("shard-{k}.json")),
                serde_json::from_str(&text).unwrap(),
            )
        })
        .collect();
    let sizes: Vec<usize> = parts
        .iter()
        .map(|(_, p): &(PathBuf, sweep::SweepOutput)| p.rows.len())
        .collect();
    assert_eq!(sizes.iter().sum::<usize>(), plan.total_cases());
    let merged = sweep::merge(parts).unwrap();
    assert_eq!(
        serde_json::to_string(&merged).unwrap(),
        serde_json::to_string(&whole).unwrap()
    );
    assert_eq!(sweep::to_csv(&merged), sweep::to_csv(&whole));
}

#[test]
fn merge_rejects_missing_duplicate_and_foreign_shards() {
    let plan = Plan::load(&plan_file()).unwrap();
    let shard = |k| {
        (
            PathBuf::from(format!("s{k}.json")),
            sweep::run(&plan, Shard { k, n: 3 }, &Default::default(), || {}).unwrap(),
        )
    };
    let e = sweep::merge(vec![shard(1), shard(3)])
        .unwrap_err()
        .to_string();
    assert!(e.contains("shard 2/3 is missing"), "{e}");
    let e = sweep::merge(vec![shard(1), shard(1), shard(2)])
        .unwrap_err()
        .to_string();
    assert!(e.contains("given twice"), "{e}");
    let mut other = plan.clone();
    other.soils = vec!["clay".into()];
    let foreign = (
        PathBuf::from("x.json"),
        sweep::run(&other, Shard { k: 2, n: 3 }, &Default::default(), || {}).unwrap(),
    );
    let e = sweep::merge(vec![shard(1), foreign, shard(3)])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("x.json") && e.contains("not a shard of the same plan"),
        "{e}"
    );
}

#[test]
fn cases_enumerate_the_grid_in_order() {
    let plan = Plan::load(&plan_file()).unwrap();
    // 2 soils × 31 heights × 5 spacings × 3 angles × 2 slips.
    assert_eq!(plan.total_cases(), 2 * 31 * 5 * 3 * 2);
    let (soil, v) = plan.case(0);
    assert_eq!((soil, v[2], v[3], v[7]), (0, 0.0, 50.0, 0.1));
    let (soil, v) = plan.case(1);
    assert_eq!((soil, v[7]), (0, 0.2));
    let (soil, v) = plan.case(plan.total_cases() - 1);
    assert_eq!((soil, v[2], v[3], v[4]), (1, 30.0, 150.0, 45.0));
}

#[test]
fn bad_plans_and_shards_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let base = std::fs::read_to_string(plan_file()).unwrap();
    for (text, expect) in [
        (base.replace("slip = [0.1, 0.2]", "slip = []"), "grid.slip"),
        (
            base.replace("slip = [0.1, 0.2]", "slip = [0.1]\nslop = [1.0]"),
            "unknown field `slop`",
        ),
        (
            base.replace("series = \"grouser_spacing_mm\"", "series = \"colour\""),
            "plot.series",
        ),
        (
            base.replace("\"dry-sand\"", "\"moon-dust\""),
            "unknown soil `moon-dust`",
        ),
    ] {
        let path = dir.path().join("plan.toml");
        std::fs::write(&path, text).unwrap();
        let e = Plan::load(&path).unwrap_err().to_string();
        assert!(e.contains("plan.toml") && e.contains(expect), "{e}");
    }
    for bad in ["0/3", "4/3", "1-3", "a/b"] {
        assert!(
            bad.parse::<Shard>().unwrap_err().contains("expected k/n"),
            "{bad}"
        );
    }
    assert_eq!("2/8".parse::<Shard>().unwrap(), Shard { k: 2, n: 8 });
}
