//! Vehicles side by side on one beach-tow mission (`uatv compare`): each runs the mission, the
//! results go into one table (JSON and Markdown) and plots of hitch tension, slip and speed
//! along the beach; and the towing-capacity sweep finds the longest pipeline each tows from
//! the mission's `[beach_tow.capacity]` start up the dune to arrival.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::Serialize;
use sim::{Discard, Observer, Sample};
use vehicle_models::TRACKS;

use super::beach_tow::{self, RunOptions};
use super::results::{BeachTowResults, Results, RunTrace};
use super::runner;
use super::spec::MissionFile;
use crate::calibration::Calibration;
use crate::error::Error;
use crate::output::{create_dir, write_file};
use crate::plot::{self, Chart, Series};
use crate::progress::{Progress, Silent};

/// One vehicle's run of the mission.
#[derive(Debug, Clone, Serialize)]
pub struct VehicleRun {
    /// The vehicle as named on the command line (`vehicle` is the URDF robot name).
    pub name: String,
    /// Its results.
    #[serde(flatten)]
    pub results: BeachTowResults,
}

/// One run of the capacity sweep.
#[derive(Debug, Clone, Serialize)]
pub struct CapacityRun {
    /// Pipeline segments.
    pub segments: usize,
    /// Pipeline length, m.
    pub length_m: f64,
    /// `arrived`, `stalled`, `timeout` or `diverged`.
    pub outcome: String,
    /// Hull x at the end, m.
    pub final_x_m: f64,
    /// Zone it stalled in (null unless stalled).
    pub stalled_zone: Option<String>,
}

/// The longest pipeline a vehicle tows to arrival.
#[derive(Debug, Clone, Serialize)]
pub struct Capacity {
    /// Most segments towed to arrival (0: not even one).
    pub segments: usize,
    /// Their length, m.
    pub length_m: f64,
    /// True when even `max_segments` arrived (the capacity is at least that).
    pub limited_by_max_segments: bool,
    /// Every run, in the order run.
    pub runs: Vec<CapacityRun>,
}

/// What `uatv compare` writes to `compare.json`.
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    /// Mission name.
    pub mission: String,
    /// Each vehicle's run, in command-line order.
    pub runs: Vec<VehicleRun>,
    /// Towing capacity per vehicle, in command-line order (null when not run).
    pub capacity: Option<Vec<(String, Capacity)>>,
}

fn beach_results(outcome: &runner::Outcome) -> &BeachTowResults {
    match &outcome.results {
        Results::BeachTow(r) => r,
        _ => unreachable!("a beach-tow mission gives beach-tow results"),
    }
}

/// Runs `mission` (a beach tow) on `vehicle` with `options`, feeding `sink`.
fn run_one(
    mission: &MissionFile,
    vehicle: &str,
    cal: &Calibration,
    options: &RunOptions<'_>,
    sink: &mut dyn Observer,
) -> Result<runner::Outcome, Error> {
    let (setup, header) = runner::prepare(mission, super::vehicle(vehicle)?, cal)?;
    beach_tow::run(&setup, mission.beach_tow()?, header, &Silent, options, sink)
}

/// The capacity sweep of `vehicle`: bisection on the segment count between 1 and the
/// section's `max_segments`, assuming that a vehicle that tows n segments to arrival tows
/// fewer too. `on_run` is called after each run.
pub fn capacity(
    mission: &MissionFile,
    vehicle: &str,
    cal: &Calibration,
    on_run: &(dyn Fn() + Sync),
) -> Result<Capacity, Error> {
    let b = mission.beach_tow()?;
    let c = b.capacity.ok_or_else(|| Error::Input {
        path: mission.path.clone(),
        message: "the capacity sweep needs a [beach_tow.capacity] section".into(),
    })?;
    let mut runs = Vec::new();
    let mut arrives = |n: usize| -> Result<bool, Error> {
        let out = run_one(
            mission,
            vehicle,
            cal,
            &RunOptions {
                mission_path: &mission.path,
                soil: mission.soil.as_deref(),
                start_m: Some(c.start_m),
                segments: Some(n),
            },
            &mut Discard,
        )?;
        let r = beach_results(&out);
        runs.push(CapacityRun {
            segments: n,
            length_m: r.pipeline_length_m,
            outcome: r.outcome.clone(),
            final_x_m: r.final_x_m,
            stalled_zone: r.stalled_zone.clone(),
        });
        on_run();
        Ok(r.outcome == "arrived")
    };
    let (mut lo, mut hi) = (0, c.max_segments + 1);
    let limited = arrives(c.max_segments)?;
    if limited {
        lo = c.max_segments;
    } else if arrives(1)? {
        lo = 1;
        hi = c.max_segments;
    } else {
        hi = 1;
    }
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        if arrives(mid)? {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(Capacity {
        segments: lo,
        length_m: lo as f64 * b.pipeline.segment_length_m,
        limited_by_max_segments: limited,
        runs,
    })
}

/// Runs `mission` on each of `vehicles` (each recorded to its own file if `record` asks)
/// and, if `with_capacity`, each vehicle's capacity sweep (headless, the vehicles in
/// parallel). Returns the comparison, each vehicle's trace and the recordings written.
pub fn compare(
    mission: &MissionFile,
    vehicles: &[String],
    cal: &Calibration,
    with_capacity: bool,
    progress: &dyn Progress,
    record: &crate::record::Recordings,
) -> Result<(Comparison, Vec<RunTrace>, Vec<PathBuf>), Error> {
    mission.beach_tow()?;
    let mut runs = Vec::new();
    let mut traces = Vec::new();
    let mut recordings = Vec::new();
    for v in vehicles {
        progress.stage(&format!("{v}: mission"));
        let vehicle = super::vehicle(v)?;
        let mut sink = record.open(Some(v), &vehicle, &format!("{} {v}", mission.name))?;
        sink.event(0.0, &format!("vehicle {v}"));
        let out = run_one(
            mission,
            v,
            cal,
            &RunOptions {
                mission_path: &mission.path,
                soil: mission.soil.as_deref(),
                start_m: None,
                segments: None,
            },
            &mut sink,
        );
        recordings.extend(crate::record::finish(sink)?);
        let out = out?;
        progress.advance(1);
        let mut trace = out.traces.into_iter().next().unwrap_or(RunTrace {
            label: 0.0,
            samples: Vec::new(),
        });
        trace.label = runs.len() as f64;
        traces.push(trace);
        runs.push(VehicleRun {
            name: v.clone(),
            results: match out.results {
                Results::BeachTow(r) => r,
                _ => unreachable!("a beach-tow mission gives beach-tow results"),
            },
        });
    }
    let capacity = if with_capacity {
        progress.stage("capacity sweeps");
        let tick = || progress.advance(1);
        let sweeps: Vec<Result<Capacity, Error>> = {
            use rayon::prelude::*;
            vehicles
                .par_iter()
                .map(|v| capacity(mission, v, cal, &tick))
                .collect()
        };
        let mut out = Vec::new();
        for (v, c) in vehicles.iter().zip(sweeps) {
            out.push((v.clone(), c?));
        }
        Some(out)
    } else {
        None
    };
    Ok((
        Comparison {
            mission: mission.name.clone(),
            runs,
            capacity,
        },
        traces,
        recordings,
    ))
}

fn mean(v: &[f64; TRACKS]) -> f64 {
    v.iter().sum::<f64>() / TRACKS as f64
}

/// The side-by-side table in Markdown.
pub fn markdown(c: &Comparison) -> String {
    let mut out = format!("# {} — vehicles side by side\n\n| | ", c.mission);
    for r in &c.runs {
        let _ = write!(out, "{} | ", r.name);
    }
    out.push_str("\n| --- |");
    for _ in &c.runs {
        out.push_str(" --- |");
    }
    out.push('\n');
    let mut row = |name: &str, f: &dyn Fn(&BeachTowResults) -> String| {
        let _ = write!(out, "| {name} |");
        for r in &c.runs {
            let _ = write!(out, " {} |", f(&r.results));
        }
        out.push('\n');
    };
    row("outcome", &|r| r.outcome.clone());
    row("time / s", &|r| format!("{:.2}", r.time_s));
    row("distance / m", &|r| format!("{:.2}", r.distance_m));
    row("final x / m", &|r| format!("{:.2}", r.final_x_m));
    row("stalled at x / m", &|r| {
        r.stalled_at_x_m.map_or("—".into(), |x| {
            format!("{x:.2} ({})", r.stalled_zone.as_deref().unwrap_or(""))
        })
    });
    row("hitch tension mean / N", &|r| {
        format!("{:.0}", r.hitch_tension_n.mean)
    });
    row("hitch tension steady / N", &|r| {
        r.hitch_tension_n.steady.map_or("—".into(), |t| {
            format!(
                "{t:.0} ({:+.1} % on μ·m·g = {:.0})",
                (t / r.pipeline_friction_n - 1.0) * 100.0,
                r.pipeline_friction_n
            )
        })
    });
    row("hitch tension peak / N", &|r| {
        format!("{:.0}", r.hitch_tension_n.peak)
    });
    row("energy / kJ", &|r| format!("{:.0}", r.energy_j / 1e3));
    row("slip fl, fr, rl, rr", &|r| {
        r.slip.map(|i| format!("{i:.3}")).join(", ")
    });
    row("sinkage fl, fr, rl, rr / mm", &|r| {
        r.sinkage_m.map(|z| format!("{:.1}", z * 1e3)).join(", ")
    });
    row("mean slip", &|r| format!("{:.3}", mean(&r.slip)));
    if let Some(cap) = &c.capacity {
        let _ = write!(out, "| towing capacity |");
        for (_, k) in cap {
            let _ = write!(
                out,
                " {}{} segments, {:.1} m |",
                if k.limited_by_max_segments {
                    "≥ "
                } else {
                    ""
                },
                k.segments,
                k.length_m
            );
        }
        out.push('\n');
    }
    let warned: Vec<_> = c
        .runs
        .iter()
        .flat_map(|r| r.results.warnings.iter().map(move |w| (&r.name, w)))
        .collect();
    if !warned.is_empty() {
        out.push('\n');
    }
    for (name, w) in warned {
        let _ = writeln!(out, "- {name}: warning: {w}");
    }
    out
}

/// Writes `compare.json`, `compare.md`, `timeseries.csv` and the plots into `dir`.
pub fn write(dir: &Path, c: &Comparison, traces: &[RunTrace]) -> Result<(), Error> {
    create_dir(dir)?;
    let json = serde_json::to_string_pretty(c).map_err(|e| Error::serialize("compare.json", e))?;
    write_file(&dir.join("compare.json"), &(json + "\n"))?;
    write_file(&dir.join("compare.md"), &markdown(c))?;
    write_file(
        &dir.join("timeseries.csv"),
        &super::results::csv("vehicle_index", traces),
    )?;
    let along = |title: &str, y_label: &str, value: &dyn Fn(&Sample) -> f64| Chart {
        title: format!("{title}, {}", c.mission),
        x_label: "x / m".into(),
        y_label: y_label.into(),
        series: c
            .runs
            .iter()
            .zip(traces)
            .map(|(r, t)| Series {
                name: r.name.clone(),
                points: t
                    .samples
                    .iter()
                    .map(|s| (s.position_m[0], value(s)))
                    .collect(),
            })
            .collect(),
    };
    plot::write(
        &dir.join("tension-x.png"),
        &along("Hitch tension", "tension / N", &|s| s.hitch_tension_n),
    )?;
    plot::write(
        &dir.join("slip-x.png"),
        &along("Mean slip aground", "slip", &beach_tow::mean_slip_aground),
    )?;
    plot::write(
        &dir.join("speed-x.png"),
        &along(
            "Speed over the ground",
            "speed / (m/s)",
            &beach_tow::ground_speed,
        ),
    )?;
    if let Some(cap) = &c.capacity {
        let chart = Chart {
            title: format!("Towing-capacity sweep, {}", c.mission),
            x_label: "pipeline length / m".into(),
            y_label: "final x / m".into(),
            series: cap
                .iter()
                .map(|(v, k)| {
                    let mut p: Vec<(f64, f64)> =
                        k.runs.iter().map(|r| (r.length_m, r.final_x_m)).collect();
                    p.sort_by(|a, b| a.0.total_cmp(&b.0));
                    Series {
                        name: v.clone(),
                        points: p,
                    }
                })
                .collect(),
        };
        plot::write(&dir.join("capacity.png"), &chart)?;
    }
    Ok(())
}
