//! The calibrated operating set: soil, grouser base length d and operating slip, and the
//! Table 6 target file they are fitted to.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use terrain::Soil;
use terrain::error::check_range;

use crate::error::Error;
use crate::table6::Table6;

/// What the calibration fixes besides the soil.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CalibrationFile {
    /// Soil preset name or TOML path.
    pub soil: String,
    /// Grouser base length d, m (eqs 9, 27; not given by the paper).
    pub grouser_base_m: f64,
    /// Slip at which Table 6's drawbar pulls and gradabilities are evaluated.
    pub operating_slip: f64,
    /// Summary of the fit that wrote this file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fit: Option<FitSummary>,
}

/// What a calibration run reached, stored with its result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FitSummary {
    /// The objective minimised (`LeastSquares` or `Minimax`).
    pub objective: String,
    /// Sum of squared tolerance-normalised residuals.
    pub cost: f64,
    /// Largest |tolerance-normalised residual|; ≤ 1 meets every tolerance.
    pub max_normalised_residual: f64,
    /// Each residual divided by its tolerance (|r| ≤ 1 meets the tolerance).
    pub normalised_residuals: BTreeMap<String, f64>,
    /// Parameters that ended on a bound.
    pub at_bounds: Vec<String>,
}

/// A loaded, validated calibration.
#[derive(Debug, Clone)]
pub struct Calibration {
    /// The soil.
    pub soil: Soil,
    /// Grouser base length d, m.
    pub grouser_base_m: f64,
    /// Operating slip for Table 6.
    pub operating_slip: f64,
    /// The fit summary, if the file has one.
    pub fit: Option<FitSummary>,
}

/// The built-in calibrations (`assets/calibration/`), by the name of their soil: the Table 6
/// fit (the default) and the joint fit to Table 6 and the DEM shoe drags.
const BUILTIN: [(&str, &str); 2] = [
    (
        "beach-sand",
        include_str!("../../assets/calibration/beach-sand.toml"),
    ),
    (
        "joint-sand",
        include_str!("../../assets/calibration/joint-sand.toml"),
    ),
];
const DEFAULT_TARGETS: &str = include_str!("../../assets/calibration/table6-targets.toml");

fn parse_toml<T: serde::de::DeserializeOwned>(text: &str, origin: &Path) -> Result<T, Error> {
    toml::from_str(text).map_err(|source| Error::Parse {
        path: origin.to_path_buf(),
        source,
    })
}

fn read(path: &Path) -> Result<String, Error> {
    std::fs::read_to_string(path).map_err(|e| Error::io(path, e))
}

impl Calibration {
    /// Validates a calibration file's contents; `origin` names it in errors.
    pub fn from_file_contents(file: CalibrationFile, origin: &Path) -> Result<Self, Error> {
        let wrap = |e| Error::value(origin, e);
        let o = "calibration";
        check_range(o, "grouser_base_m", file.grouser_base_m, 0.0, 0.5, "m").map_err(wrap)?;
        check_range(o, "operating_slip", file.operating_slip, 1e-6, 1.0, "").map_err(wrap)?;
        if let Some(fit) = &file.fit {
            let named = [
                ("fit.cost".to_string(), fit.cost),
                (
                    "fit.max_normalised_residual".to_string(),
                    fit.max_normalised_residual,
                ),
            ]
            .into_iter()
            .chain(
                fit.normalised_residuals
                    .iter()
                    .map(|(k, v)| (format!("fit.normalised_residuals.{k}"), *v)),
            );
            for (field, v) in named {
                if !(-1e12..=1e12).contains(&v) {
                    return Err(Error::Input {
                        path: origin.to_path_buf(),
                        message: format!(
                            "field `{field}` = {v}: allowed a finite number (the fit's summary)"
                        ),
                    });
                }
            }
        }
        Ok(Self {
            soil: Soil::resolve(&file.soil)
                .map_err(|e| Error::field(origin, format!("field `soil` = {:?}", file.soil), e))?,
            grouser_base_m: file.grouser_base_m,
            operating_slip: file.operating_slip,
            fit: file.fit,
        })
    }

    /// The default built-in calibration (`assets/calibration/beach-sand.toml`).
    pub fn builtin() -> Result<Self, Error> {
        Self::resolve("beach-sand")
    }

    /// A built-in calibration by name (`beach-sand`, `joint-sand`) or a calibration file.
    pub fn resolve(name_or_path: &str) -> Result<Self, Error> {
        match BUILTIN.iter().find(|(name, _)| *name == name_or_path) {
            Some((name, text)) => {
                let origin = PathBuf::from(format!("<built-in assets/calibration/{name}.toml>"));
                Self::from_file_contents(parse_toml(text, &origin)?, &origin)
            }
            None => Self::load(Path::new(name_or_path)),
        }
    }

    /// A calibration file from disk.
    pub fn load(path: &Path) -> Result<Self, Error> {
        Self::from_file_contents(parse_toml(&read(path)?, path)?, path)
    }
}

/// A `[lo, hi]` pair.
pub type Bound = [f64; 2];

/// Bounds of the eight fitted quantities.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bounds {
    /// c, Pa.
    pub cohesion_pa: Bound,
    /// φ, degrees.
    pub friction_angle_deg: Bound,
    /// K, m.
    pub shear_modulus_k_m: Bound,
    /// kc, N/m^(n+1).
    pub kc: Bound,
    /// kφ, N/m^(n+2).
    pub kphi: Bound,
    /// n.
    pub n: Bound,
    /// d, m.
    pub grouser_base_m: Bound,
    /// Operating slip.
    pub operating_slip: Bound,
}

/// Tolerances that normalise the residuals.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tolerance {
    /// Relative drawbar-pull tolerance (0.05 = 5 %).
    pub drawbar_pull_rel: f64,
    /// Gradability tolerance, degrees.
    pub gradability_deg: f64,
    /// Tolerance on the percentage deltas, percentage points.
    pub delta_pct_points: f64,
    /// Relative tolerance on a DEM shoe drag's thrust in a joint fit (0.15 = 15 %).
    #[serde(default = "default_shoe_thrust_rel")]
    pub shoe_thrust_rel: f64,
}

/// The joint fit's shoe tolerance when a target file gives none: 15 %, the agreement the
/// one-sand work asks of every Table 2 row.
fn default_shoe_thrust_rel() -> f64 {
    0.15
}

/// The paper's printed deltas, %.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaperDeltas {
    /// Drawbar pull pre → post.
    pub drawbar_pull_pre_post: f64,
    /// Drawbar pull mid → post.
    pub drawbar_pull_mid_post: f64,
    /// Gradability pre → post.
    pub gradability_pre_post: f64,
}

/// The calibration target file (`assets/calibration/table6-targets.toml`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Targets {
    /// Weight per track W, N.
    pub weight_n: f64,
    /// Bulk density of the sand, kg/m³ (paper Table 1).
    pub bulk_density_kg_m3: f64,
    /// Table 6 as printed.
    pub paper: Table6,
    /// Table 6's variation column.
    pub paper_deltas_pct: PaperDeltas,
    /// Tolerances.
    pub tolerance: Tolerance,
    /// Parameter bounds.
    pub bounds: Bounds,
}

impl Targets {
    /// The built-in target file.
    pub fn builtin() -> Result<Self, Error> {
        let origin = PathBuf::from("<built-in assets/calibration/table6-targets.toml>");
        Self::parse(DEFAULT_TARGETS, &origin)
    }

    /// A target file from disk.
    pub fn load(path: &Path) -> Result<Self, Error> {
        Self::parse(&read(path)?, path)
    }

    fn parse(text: &str, origin: &Path) -> Result<Self, Error> {
        let t: Targets = parse_toml(text, origin)?;
        let bad = |field: &str, why: String| Error::Input {
            path: origin.to_path_buf(),
            message: format!("field `{field}`: {why}"),
        };
        let b = &t.bounds;
        for (name, [lo, hi]) in [
            ("bounds.cohesion_pa", b.cohesion_pa),
            ("bounds.friction_angle_deg", b.friction_angle_deg),
            ("bounds.shear_modulus_k_m", b.shear_modulus_k_m),
            ("bounds.kc", b.kc),
            ("bounds.kphi", b.kphi),
            ("bounds.n", b.n),
            ("bounds.grouser_base_m", b.grouser_base_m),
            ("bounds.operating_slip", b.operating_slip),
        ] {
            if !(lo.is_finite() && hi.is_finite() && lo <= hi && lo >= 0.0) {
                return Err(bad(
                    name,
                    format!("[{lo}, {hi}] must be finite with 0 <= lower <= upper"),
                ));
            }
        }
        if !(t.weight_n.is_finite() && t.weight_n > 0.0) {
            return Err(bad(
                "weight_n",
                format!("{} must be finite and > 0 N", t.weight_n),
            ));
        }
        let p = &t.paper;
        for (name, v, unit) in [
            (
                "paper.ground_pressure_pa.pre",
                p.ground_pressure_pa.pre,
                "Pa",
            ),
            (
                "paper.ground_pressure_pa.post",
                p.ground_pressure_pa.post,
                "Pa",
            ),
            ("paper.drawbar_pull_n.pre", p.drawbar_pull_n.pre, "N"),
            ("paper.drawbar_pull_n.mid", p.drawbar_pull_n.mid, "N"),
            ("paper.drawbar_pull_n.post", p.drawbar_pull_n.post, "N"),
            (
                "paper.max_gradability_deg.pre",
                p.max_gradability_deg.pre,
                "deg",
            ),
            (
                "paper.max_gradability_deg.post",
                p.max_gradability_deg.post,
                "deg",
            ),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(
                    name,
                    format!("{v}: allowed a finite number > 0 {unit}"),
                ));
            }
        }
        let d = &t.paper_deltas_pct;
        for (name, v) in [
            (
                "paper_deltas_pct.drawbar_pull_pre_post",
                d.drawbar_pull_pre_post,
            ),
            (
                "paper_deltas_pct.drawbar_pull_mid_post",
                d.drawbar_pull_mid_post,
            ),
            (
                "paper_deltas_pct.gradability_pre_post",
                d.gradability_pre_post,
            ),
        ] {
            if !v.is_finite() {
                return Err(bad(name, format!("{v}: allowed a finite number, %")));
            }
        }
        // The soil's range (`terrain::Soil`), checked here to name this file.
        check_range(
            "targets",
            "bulk_density_kg_m3",
            t.bulk_density_kg_m3,
            100.0,
            3000.0,
            "kg/m^3",
        )
        .map_err(|e| Error::value(origin, e))?;
        let tol = &t.tolerance;
        for (name, v) in [
            ("tolerance.drawbar_pull_rel", tol.drawbar_pull_rel),
            ("tolerance.gradability_deg", tol.gradability_deg),
            ("tolerance.delta_pct_points", tol.delta_pct_points),
            ("tolerance.shoe_thrust_rel", tol.shoe_thrust_rel),
        ] {
            if !v.is_finite() || v <= 0.0 {
                return Err(bad(name, format!("{v} must be a finite number > 0")));
            }
        }
        Ok(t)
    }
}
