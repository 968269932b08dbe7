//! The bad-input table (hardening issue 16): malformed mission, URDF, sidecar, soil,
//! calibration, target, sweep-plan, beach and bounds files, bad flags and names, unusable
//! output paths and a closed stdout, each run through the `uatv` program as a user would.
//!
//! Every case is a mutated copy of a shipped asset written to a fresh folder (the shipped
//! missions first cut down to about a second of simulation, so a case that is wrongly accepted
//! still ends quickly) or a command line, with the exit status and the texts stderr must
//! contain: the file, the field or flag as the user spelt it, and the allowed range (printed
//! `lo ..= hi` in the units of the file or flag, as `terrain::error::check_range` does) or
//! the allowed values. No case may panic: stderr never contains "panicked" and the status is
//! never 101 or 134. `uatv` runs in the case's folder (so default outputs such as `out/` and
//! `assets/soils/…` land there, never in the checkout) under an 8 GiB address-space limit and
//! a 60 s time limit.
//!
//! Exit-status contract of `uatv`:
//!
//! | status | meaning |
//! | --- | --- |
//! | 0 | success |
//! | 1 | simulation failure: diverged, a mission failure with `--fail-on-stall`, a sweep whose every case failed |
//! | 2 | bad input: a file, flag or field refused before any simulation (clap's usage errors are 2 too) |
//! | 130 | interrupted (SIGINT or SIGTERM) |
//! | 141 | broken pipe on stdout, quietly (no message) |
//!
//! A death by signal s counts as 128 + s, as a shell shows it. The test writes the whole
//! table, with each case's status and today's message, to `target/bad-inputs.md`.

mod cli;
mod files;
mod fixtures;
mod harness;
mod missions;
mod vehicles;

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use harness::{Case, Outcome};

/// Cases run at once: two, to leave the shared machine's other work room.
const WORKERS: usize = 2;

fn all_cases() -> Vec<Case> {
    let mut all = missions::cases();
    all.extend(vehicles::cases());
    all.extend(files::cases());
    all.extend(cli::cases());
    all
}

/// One line of stderr text fit for a markdown table cell.
fn cell(text: &str, max: usize) -> String {
    let one: String = text
        .trim()
        .replace('\n', " ⏎ ")
        .replace('|', "\\|")
        .chars()
        .filter(|c| !c.is_control())
        .collect();
    match one.char_indices().nth(max) {
        Some((i, _)) => format!("{}…", &one[..i]),
        None => one,
    }
}

fn table(cases: &[Case], outcomes: &[Outcome]) -> String {
    let passed = outcomes.iter().filter(|o| o.pass).count();
    let panics = outcomes
        .iter()
        .filter(|o| matches!(o.status, 101 | 134) || o.stderr.contains("panicked"))
        .count();
    let mut md = String::new();
    writeln!(
        md,
        "# Bad inputs: {passed} of {} refused as required, {} not; {panics} panics or aborts\n",
        cases.len(),
        cases.len() - passed
    )
    .unwrap();
    writeln!(
        md,
        "Written by `cargo test -p missions --test bad_inputs`.\n"
    )
    .unwrap();
    let mut by_category: BTreeMap<&str, (usize, usize)> = BTreeMap::new();
    for (c, o) in cases.iter().zip(outcomes) {
        let e = by_category.entry(c.category).or_default();
        e.0 += 1;
        e.1 += usize::from(o.pass);
    }
    writeln!(
        md,
        "| category | cases | pass | fail |\n| --- | --- | --- | --- |"
    )
    .unwrap();
    for (cat, (n, p)) in &by_category {
        writeln!(md, "| {cat} | {n} | {p} | {} |", n - p).unwrap();
    }
    writeln!(
        md,
        "\n| id | category | input | expected | status | s | result | message |\n| --- | --- | --- | --- | --- | --- | --- | --- |"
    )
    .unwrap();
    for (c, o) in cases.iter().zip(outcomes) {
        let expected = format!("{}: {}", c.status, c.stderr_has.join(", "));
        let result = if o.pass {
            "pass".to_string()
        } else {
            format!("**fail**: {}", o.why)
        };
        writeln!(
            md,
            "| {} | {} | {} | {} | {} | {:.1} | {} | {} |",
            c.id,
            c.category,
            cell(&c.input, 120),
            cell(&expected, 120),
            o.status,
            o.seconds,
            cell(&result, 200),
            cell(&o.stderr, 300)
        )
        .unwrap();
    }
    md
}

#[test]
fn every_bad_input_is_refused_with_file_field_and_range() {
    let cases = all_cases();
    let mut ids: Vec<&str> = cases.iter().map(|c| c.id.as_str()).collect();
    ids.sort_unstable();
    let before = ids.len();
    ids.dedup();
    assert_eq!(ids.len(), before, "case ids must be unique");
    assert!(cases.len() >= 208, "only {} cases", cases.len());

    let root = tempfile::tempdir().unwrap();
    let next = AtomicUsize::new(0);
    let outcomes: Mutex<Vec<Option<Outcome>>> = Mutex::new(vec![None; cases.len()]);
    std::thread::scope(|scope| {
        for _ in 0..WORKERS {
            scope.spawn(|| {
                loop {
                    let k = next.fetch_add(1, Ordering::SeqCst);
                    let Some(case) = cases.get(k) else { break };
                    let outcome = harness::run(case, root.path());
                    outcomes.lock().unwrap()[k] = Some(outcome);
                }
            });
        }
    });
    let outcomes: Vec<Outcome> = outcomes
        .into_inner()
        .unwrap()
        .into_iter()
        .map(Option::unwrap)
        .collect();

    let md = table(&cases, &outcomes);
    let target = Path::new(env!("CARGO_TARGET_TMPDIR")).parent().unwrap();
    let report = target.join("bad-inputs.md");
    std::fs::write(&report, &md).unwrap();
    println!("{md}");
    let failed: Vec<String> = cases
        .iter()
        .zip(&outcomes)
        .filter(|(_, o)| !o.pass)
        .map(|(c, o)| format!("{}: {}", c.id, o.why))
        .collect();
    assert!(
        failed.is_empty(),
        "{} of {} bad-input cases not handled as required (table: {}):\n{}",
        failed.len(),
        cases.len(),
        report.display(),
        failed.join("\n")
    );
}
