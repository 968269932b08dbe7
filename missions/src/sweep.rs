//! Design-space sweeps: a plan (grid of designs × soils × loads × slips), evaluated in
//! parallel, split into shards for batch schedulers and merged back.
//!
//! Cases are the Cartesian product of the plan's axes in a fixed order, numbered from 0.
//! Shard k of n (1-based) holds the cases whose index ≡ k − 1 (mod n), so shards are balanced
//! whatever the axis lengths, and merging the shards sorted by index gives exactly the
//! unsharded rows.

use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use terrain::performance::{self, Operating};
use terrain::{Soil, TrackGeometry};

use crate::error::Error;

/// One axis: explicit values, or `{ from, to, steps }` evenly spaced (inclusive).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(
    untagged,
    expecting = "expected an axis: a list of numbers, or { from, to, steps } with steps a whole \
                 number >= 1"
)]
pub enum Axis {
    /// Explicit values.
    Values(Vec<f64>),
    /// `steps` values from `from` to `to` inclusive.
    Range {
        /// First value.
        from: f64,
        /// Last value.
        to: f64,
        /// Number of values (≥ 1).
        steps: usize,
    },
}

/// Most cases a plan may hold: its rows (about 200 B each) stay well inside memory, and a
/// vehicle-mode plan at about a second a case is already days of work.
pub const MAX_CASES: usize = 1_000_000;

impl Axis {
    /// Number of values, without building them.
    pub fn len(&self) -> usize {
        match self {
            Axis::Values(v) => v.len(),
            Axis::Range { steps, .. } => *steps,
        }
    }

    /// Whether the axis has no value.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The axis values.
    pub fn values(&self) -> Vec<f64> {
        match *self {
            Axis::Values(ref v) => v.clone(),
            Axis::Range { from, to, steps } => (0..steps)
                .map(|k| {
                    if steps == 1 {
                        from
                    } else {
                        from + (to - from) * k as f64 / (steps - 1) as f64
                    }
                })
                .collect(),
        }
    }
}

/// The swept axes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Grid {
    /// Track width b, mm.
    pub track_width_mm: Axis,
    /// Track length L, mm.
    pub track_length_mm: Axis,
    /// Grouser height h, mm.
    pub grouser_height_mm: Axis,
    /// Grouser spacing l, mm.
    pub grouser_spacing_mm: Axis,
    /// V-angle α, degrees.
    pub v_angle_deg: Axis,
    /// Grouser base length d, mm.
    pub grouser_base_mm: Axis,
    /// Weight per track W, N.
    pub load_n: Axis,
    /// Slip i.
    pub slip: Axis,
}

/// Names of the numeric axes, in case order (innermost last).
pub const AXES: [&str; 8] = [
    "track_width_mm",
    "track_length_mm",
    "grouser_height_mm",
    "grouser_spacing_mm",
    "v_angle_deg",
    "grouser_base_mm",
    "load_n",
    "slip",
];

/// Allowed range (low, high, unit) of each axis, in [`AXES`] order: the track geometry's
/// (`terrain::TrackGeometry::from_mm_deg`) and the operating point's (`Operating::new`).
const AXIS_RANGES: [(f64, f64, &str); 8] = [
    (1.0, 5000.0, "mm"),
    (1.0, 20_000.0, "mm"),
    (0.0, 500.0, "mm"),
    (1.0, 2000.0, "mm"),
    (0.0, 89.0, "deg"),
    (0.0, 2000.0, "mm (at most the spacing)"),
    (1e-3, 1e8, "N"),
    (0.0, 1.0, ""),
];

/// What to plot: drawbar pull against axis `x`, one line per value of axis `series`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlotSpec {
    /// Axis on the horizontal.
    pub x: String,
    /// Axis whose values make the lines.
    pub series: String,
}

/// How each case is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Mode {
    /// The paper's single-track model (eqs 19–28) and its gradability.
    #[default]
    Analytic,
    /// The full-vehicle drawbar-pull and grade-climb missions on the post vehicle with the
    /// case's track (`mission::table6::verify_design`); about a second per case.
    Vehicle,
}

/// A sweep plan file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Plan {
    /// Analytic model or full-vehicle missions (default analytic).
    #[serde(default)]
    pub mode: Mode,
    /// Soil presets or TOML files.
    pub soils: Vec<String>,
    /// The numeric axes.
    pub grid: Grid,
    /// Optional plot.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plot: Option<PlotSpec>,
}

/// One evaluated case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Row {
    /// Case index in the unsharded plan.
    pub index: usize,
    /// Soil name.
    pub soil: String,
    /// Axis values in [`AXES`] order.
    pub inputs: [f64; 8],
    /// Drawbar pull, N (eq 28); absent where the case could not be evaluated.
    pub drawbar_pull_n: Option<f64>,
    /// Soil thrust H, N (eq 24).
    pub thrust_n: Option<f64>,
    /// Sinkage, m (eq 1).
    pub sinkage_m: Option<f64>,
    /// Maximum gradability, degrees.
    pub max_gradability_deg: Option<f64>,
    /// Why the case could not be evaluated, if it could not.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

/// A shard k/n (1-based).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// This shard, 1 ..= count.
    pub k: usize,
    /// Number of shards.
    pub n: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || format!("--shard `{s}`: expected k/n with 1 <= k <= n, e.g. 2/8");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (k, n): (usize, usize) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if k == 0 || n == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard { k, n })
    }
}

/// The output of one shard (or of the whole plan when `shard` is 1/1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepOutput {
    /// The plan, so merge can check all shards ran the same one.
    pub plan: Plan,
    /// Which shard this is.
    pub shard: Shard,
    /// Total cases of the plan.
    pub total_cases: usize,
    /// The rows, by increasing index.
    pub rows: Vec<Row>,
    /// Whether the sweep was interrupted (Ctrl-C): the rows after the interrupt carry
    /// [`INTERRUPTED`] as their error.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub interrupted: bool,
    /// Recordings written by this run's vehicle-mode cases (not part of the file).
    #[serde(skip)]
    pub recordings: Vec<PathBuf>,
}

/// The error of a case left unevaluated by an interrupt.
pub const INTERRUPTED: &str = "not evaluated: the sweep was interrupted";

fn input_error(path: &Path, message: String) -> Error {
    Error::Input {
        path: path.to_path_buf(),
        message,
    }
}

impl Plan {
    /// Reads and validates a plan file.
    pub fn load(path: &Path) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        let plan: Plan = toml::from_str(&text).map_err(|source| Error::Parse {
            path: path.to_path_buf(),
            source,
        })?;
        plan.validate(path)?;
        Ok(plan)
    }

    fn axis_specs(&self) -> [&Axis; 8] {
        let g = &self.grid;
        [
            &g.track_width_mm,
            &g.track_length_mm,
            &g.grouser_height_mm,
            &g.grouser_spacing_mm,
            &g.v_angle_deg,
            &g.grouser_base_mm,
            &g.load_n,
            &g.slip,
        ]
    }

    fn axes(&self) -> [Vec<f64>; 8] {
        self.axis_specs().map(Axis::values)
    }

    /// Number of cases, `None` when it overflows.
    fn case_count(&self) -> Option<usize> {
        self.axis_specs()
            .iter()
            .try_fold(self.soils.len(), |n, a| n.checked_mul(a.len()))
    }

    /// Checks the plan's size (before building any axis), axes non-empty and finite, soils
    /// resolve and the plot names real axes.
    pub fn validate(&self, path: &Path) -> Result<(), Error> {
        if self.soils.is_empty() {
            return Err(input_error(
                path,
                "field `soils`: list at least one soil".into(),
            ));
        }
        match self.case_count() {
            Some(n) if n <= MAX_CASES => {}
            n => {
                let sizes: Vec<String> = AXES
                    .iter()
                    .zip(self.axis_specs())
                    .map(|(name, a)| format!("{name} {}", a.len()))
                    .collect();
                return Err(input_error(
                    path,
                    format!(
                        "field `grid`: {} cases ({} soils × axis values or steps {}): allowed \
                         at most {MAX_CASES}; split the plan",
                        n.map_or("more than 2^64".to_string(), |n| n.to_string()),
                        self.soils.len(),
                        sizes.join(" × ")
                    ),
                ));
            }
        }
        for s in &self.soils {
            Soil::resolve(s)
                .map_err(|e| Error::field(path, format!("field `soils` = {s:?}"), e))?;
        }
        for ((name, values), (lo, hi, unit)) in AXES.iter().zip(self.axes()).zip(AXIS_RANGES) {
            if values.is_empty() {
                return Err(input_error(
                    path,
                    format!("field `grid.{name}`: needs at least one value (or steps >= 1)"),
                ));
            }
            // Written so that NaN fails the test.
            if let Some(v) = values.iter().find(|v| !(**v >= lo && **v <= hi)) {
                return Err(input_error(
                    path,
                    format!(
                        "field `grid.{name}`: {v} is outside the allowed range {lo} ..= {hi} \
                         {unit} (finite)"
                    ),
                ));
            }
        }
        if self.mode == Mode::Vehicle && self.axes()[6] != [vehicle_models::TRACK_WEIGHT_N] {
            return Err(input_error(
                path,
                format!(
                    "field `grid.load_n`: in mode \"vehicle\" the load is the vehicle's, allowed [{}] only",
                    vehicle_models::TRACK_WEIGHT_N
                ),
            ));
        }
        if let Some(p) = &self.plot {
            for (field, axis) in [("plot.x", &p.x), ("plot.series", &p.series)] {
                if !AXES.contains(&axis.as_str()) {
                    return Err(input_error(
                        path,
                        format!(
                            "field `{field}` = `{axis}`: allowed axes are {}",
                            AXES.join(", ")
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// Number of cases (saturating; [`Self::validate`] bounds it by [`MAX_CASES`]).
    pub fn total_cases(&self) -> usize {
        self.case_count().unwrap_or(usize::MAX)
    }

    /// Soil index and axis values of case `index`.
    pub fn case(&self, index: usize) -> (usize, [f64; 8]) {
        let axes = self.axes();
        let mut rest = index;
        let mut values = [0.0; 8];
        for d in (0..8).rev() {
            values[d] = axes[d][rest % axes[d].len()];
            rest /= axes[d].len();
        }
        (rest, values)
    }
}

/// Drawbar pull, N, thrust, N (analytic only), sinkage, m (analytic only), gradability, deg,
/// of one case, and the recordings it wrote.
type Outcome = (f64, Option<f64>, Option<f64>, f64, Vec<PathBuf>);

/// Evaluates case `index` with inputs `v`; a vehicle-mode case's runs are recorded as
/// `record` says, named `case<index>-<mission>`.
fn evaluate(
    mode: Mode,
    soil: &Soil,
    v: &[f64; 8],
    index: usize,
    record: &crate::record::Recordings,
) -> Result<Outcome, Error> {
    let g = TrackGeometry::from_mm_deg(v[0], v[1], v[2], v[3], v[4], v[5])?;
    let op = Operating::new(v[6], v[7], 0.0)?;
    match mode {
        Mode::Analytic => {
            let b = performance::evaluate(soil, &g, &op);
            let grade = performance::max_gradability(soil, &g, v[6], v[7])?;
            Ok((
                b.drawbar_pull_n,
                Some(b.h_n),
                Some(b.z_m),
                grade.to_degrees(),
                Vec::new(),
            ))
        }
        Mode::Vehicle => {
            let design = vehicle_models::TrackDesign {
                name: "sweep case",
                width_mm: v[0],
                length_mm: v[1],
                grouser_height_mm: v[2],
                grouser_spacing_mm: v[3],
                v_angle_deg: v[4],
            };
            let cal = crate::calibration::Calibration {
                soil: soil.clone(),
                grouser_base_m: g.grouser.base_m,
                operating_slip: op.slip,
                fit: None,
            };
            let v = crate::mission::table6::verify_design(
                &design,
                &format!("case{index:05}"),
                &cal,
                record,
            )?;
            Ok((
                v.drawbar_pull_n,
                None,
                None,
                v.max_gradability_deg,
                v.recordings,
            ))
        }
    }
}

/// Evaluates the cases of `shard` in parallel, recording vehicle-mode runs as `record` says;
/// `progress` is called once per finished case.
pub fn run(
    plan: &Plan,
    shard: Shard,
    record: &crate::record::Recordings,
    progress: impl Fn() + Sync,
) -> Result<SweepOutput, Error> {
    let soils = plan
        .soils
        .iter()
        .map(|s| Soil::resolve(s))
        .collect::<Result<Vec<_>, _>>()?;
    let total = plan.total_cases();
    let indices: Vec<usize> = (shard.k - 1..total).step_by(shard.n).collect();
    recording::interrupt::install();
    let (rows, recordings): (Vec<Row>, Vec<Vec<PathBuf>>) = indices
        .into_par_iter()
        .map(|index| {
            let (s, inputs) = plan.case(index);
            let soil = &soils[s];
            let mut result = if recording::interrupt::requested() {
                Err(Error::Incomplete(INTERRUPTED.into()))
            } else {
                evaluate(plan.mode, soil, &inputs, index, record)
            };
            let written = result
                .as_mut()
                .map(|r| std::mem::take(&mut r.4))
                .unwrap_or_default();
            let ok = result.as_ref().ok();
            let row = Row {
                index,
                soil: soil.name().into(),
                inputs,
                drawbar_pull_n: ok.map(|r| r.0),
                thrust_n: ok.and_then(|r| r.1),
                sinkage_m: ok.and_then(|r| r.2),
                max_gradability_deg: ok.map(|r| r.3),
                error: result.as_ref().err().map(ToString::to_string),
            };
            progress();
            (row, written)
        })
        .unzip();
    Ok(SweepOutput {
        plan: plan.clone(),
        shard,
        total_cases: total,
        rows,
        interrupted: recording::interrupt::requested(),
        recordings: recordings.concat(),
    })
}

/// Joins shard outputs into the unsharded output; every shard 1..n of one plan must be there once.
pub fn merge(parts: Vec<(std::path::PathBuf, SweepOutput)>) -> Result<SweepOutput, Error> {
    let (first_path, first) = parts.first().ok_or_else(|| {
        Error::Usage(
            "sweep merge: no shards found: give shard files or folders holding \
                 sweep-shard-*.json"
                .into(),
        )
    })?;
    let n = first.shard.n;
    if !(1..=first.total_cases.clamp(1, MAX_CASES)).contains(&n) {
        return Err(input_error(
            first_path,
            format!(
                "field `shard.n` = {n}: allowed 1 ..= {} (the plan's case count)",
                first.total_cases.clamp(1, MAX_CASES)
            ),
        ));
    }
    let mut seen = vec![false; n];
    for (path, p) in &parts {
        if !(1..=n).contains(&p.shard.k) {
            return Err(input_error(
                path,
                format!("field `shard.k` = {}: allowed 1 ..= {n}", p.shard.k),
            ));
        }
        if p.plan != first.plan || p.shard.n != n {
            return Err(input_error(
                path,
                format!("not a shard of the same plan as {}", first_path.display()),
            ));
        }
        if std::mem::replace(&mut seen[p.shard.k - 1], true) {
            return Err(input_error(
                path,
                format!("shard {}/{} given twice", p.shard.k, n),
            ));
        }
    }
    if let Some(k) = seen.iter().position(|s| !s) {
        return Err(Error::Usage(format!(
            "sweep merge: shard {}/{n} is missing",
            k + 1
        )));
    }
    let (plan, total_cases) = (first.plan.clone(), first.total_cases);
    let interrupted = parts.iter().any(|(_, p)| p.interrupted);
    let mut rows: Vec<Row> = parts.into_iter().flat_map(|(_, p)| p.rows).collect();
    rows.sort_by_key(|r| r.index);
    Ok(SweepOutput {
        plan,
        shard: Shard { k: 1, n: 1 },
        total_cases,
        rows,
        interrupted,
        recordings: Vec::new(),
    })
}

/// The rows as CSV (header: index, soil, the axes, results).
pub fn to_csv(out: &SweepOutput) -> String {
    let mut s = format!(
        "index,soil,{},drawbar_pull_n,thrust_n,sinkage_m,max_gradability_deg,error\n",
        AXES.join(",")
    );
    for r in &out.rows {
        let inputs: Vec<String> = r.inputs.iter().map(f64::to_string).collect();
        let opt = |v: Option<f64>| v.map(|v| v.to_string()).unwrap_or_default();
        s += &format!(
            "{},{},{},{},{},{},{},{}\n",
            r.index,
            r.soil,
            inputs.join(","),
            opt(r.drawbar_pull_n),
            opt(r.thrust_n),
            opt(r.sinkage_m),
            opt(r.max_gradability_deg),
            r.error.as_deref().unwrap_or("").replace(',', ";")
        );
    }
    s
}

/// Drawbar pull against `plot.x`, one line per soil and `plot.series` value, the other axes at
/// their first value (the paper's Figures 7–8).
pub fn chart(out: &SweepOutput) -> Option<crate::plot::Chart> {
    let spec = out.plan.plot.as_ref()?;
    let ix = AXES.iter().position(|a| *a == spec.x)?;
    let is = AXES.iter().position(|a| *a == spec.series)?;
    let first = out.plan.case(0).1;
    let mut series: Vec<crate::plot::Series> = Vec::new();
    for r in &out.rows {
        let others_first = (0..8).all(|d| d == ix || d == is || r.inputs[d] == first[d]);
        let (Some(dp), true) = (r.drawbar_pull_n, others_first) else {
            continue;
        };
        let name = format!("{}, {} = {}", r.soil, spec.series, r.inputs[is]);
        match series.iter_mut().find(|s| s.name == name) {
            Some(s) => s.points.push((r.inputs[ix], dp)),
            None => series.push(crate::plot::Series {
                name,
                points: vec![(r.inputs[ix], dp)],
            }),
        }
    }
    Some(crate::plot::Chart {
        title: format!("Drawbar pull vs {}", spec.x),
        x_label: spec.x.clone(),
        y_label: "drawbar pull / N".into(),
        series,
    })
}
