//! Shared checks of the cross-crate tests in `tests/tests/`.

use missions::table6::Table6;

/// The paper's Table 6 variations, %: drawbar pull pre → post, mid → post, gradability pre → post.
pub const PAPER_DELTAS_PCT: [(&str, f64); 3] = [
    ("drawbar pull pre→post", 55.86),
    ("drawbar pull mid→post", 18.76),
    ("gradability pre→post", 57.33),
];

/// Asserts `table`'s variations are within 5 percentage points of the paper's (the
/// terramechanics issue's tolerance) and that it ranks the designs as the paper does,
/// post > mid > pre; `source` names the table in failure messages.
pub fn assert_paper_deltas(table: &Table6, source: &str) {
    let d = table.deltas();
    let got = [
        d.drawbar_pull_pre_post,
        d.drawbar_pull_mid_post,
        d.gradability_pre_post,
    ];
    for ((name, paper), got) in PAPER_DELTAS_PCT.into_iter().zip(got) {
        assert!(
            (got - paper).abs() <= 5.0,
            "{name}: {source} {got:+.2} % vs paper {paper:+.2} %"
        );
    }
    let dp = table.drawbar_pull_n;
    assert!(
        dp.post > dp.mid && dp.mid > dp.pre,
        "{source} ranks the designs {dp:?}"
    );
}
