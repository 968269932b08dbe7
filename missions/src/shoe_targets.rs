//! The DEM shoe drags a joint calibration fits besides Table 6: the JSON that
//! `uatv soil-bin --dem --table2 --plate-mm L --json` prints, read back.
//!
//! Only the conditions of each row and its DEM thrust are used; the analytic columns the
//! file also holds belong to the soil it was run beside and are recomputed for each trial
//! soil. Rows with the same conditions (Table 2 repeats its 15 mm / 100 mm / 0° / 1000 N
//! shoe in three sets) are the same drag and count once.

use std::path::{Path, PathBuf};

use serde::Deserialize;
use terrain::TrackGeometry;
use terrain::shoe_plate::{self, DEFAULT_READING};

use crate::error::Error;

const BUILTIN: &str = include_str!("../../assets/calibration/dem-shoe-table2.json");

/// One DEM drag: the shoe, its load and the DEM's steady thrust (SI or the file's mm).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
pub struct ShoeTarget {
    /// Grouser height h, mm.
    pub grouser_height_mm: f64,
    /// Grouser spacing l, mm.
    pub grouser_spacing_mm: f64,
    /// V-shaped angle α, degrees.
    pub v_angle_deg: f64,
    /// Vertical load on the shoe, N.
    pub load_n: f64,
    /// The DEM's steady thrust, N.
    pub dem_thrust_n: f64,
}

/// The soil-bin report, the fields a fit reads.
#[derive(Debug, Clone, Deserialize)]
struct Report {
    rows: Vec<ShoeTarget>,
    shoe_width_mm: f64,
    plate_mm: Option<f64>,
    model_slip: f64,
    mode: String,
    coarse_graining_scale: f64,
    particle_radius_mm: f64,
}

/// DEM shoe drags on plates of one length, deduplicated.
#[derive(Debug, Clone)]
pub struct ShoeTargets {
    /// The distinct drags.
    pub rows: Vec<ShoeTarget>,
    /// Shoe width b, mm.
    pub width_mm: f64,
    /// Plate length L, mm.
    pub plate_mm: f64,
    /// Slip of the drags (1: a shoe dragged over undisturbed soil).
    pub slip: f64,
    /// Where the drags came from (the file and its DEM run), for reports.
    pub provenance: String,
}

impl ShoeTargets {
    /// The built-in drags (`assets/calibration/dem-shoe-table2.json`).
    pub fn builtin() -> Result<Self, Error> {
        Self::parse(
            BUILTIN,
            &PathBuf::from("<built-in assets/calibration/dem-shoe-table2.json>"),
        )
    }

    /// A soil-bin report from disk.
    pub fn load(path: &Path) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Self::parse(&text, path)
    }

    fn parse(text: &str, origin: &Path) -> Result<Self, Error> {
        let bad = |field: &str, why: String| Error::Input {
            path: origin.to_path_buf(),
            message: format!("field `{field}`: {why}"),
        };
        let r: Report = serde_json::from_str(text).map_err(|e| {
            bad(
                "(file)",
                format!("not a `uatv soil-bin --dem --json` report: {e}"),
            )
        })?;
        let plate_mm = r.plate_mm.ok_or_else(|| {
            bad(
                "plate_mm",
                "missing: the joint fit needs drags of plates (`soil-bin --plate-mm L`)".into(),
            )
        })?;
        for (field, v, lo, hi, unit) in [
            ("shoe_width_mm", r.shoe_width_mm, 1.0, 5000.0, "mm"),
            ("plate_mm", plate_mm, 1.0, 20_000.0, "mm"),
            ("model_slip", r.model_slip, 1e-6, 1.0, ""),
        ] {
            if !(lo..=hi).contains(&v) {
                return Err(bad(field, format!("{v}: allowed {lo} to {hi} {unit}")));
            }
        }
        let mut rows: Vec<ShoeTarget> = Vec::new();
        for (k, row) in r.rows.iter().enumerate() {
            for (field, v) in [
                ("grouser_height_mm", row.grouser_height_mm),
                ("grouser_spacing_mm", row.grouser_spacing_mm),
                ("load_n", row.load_n),
                ("dem_thrust_n", row.dem_thrust_n),
            ] {
                if !(v.is_finite() && v > 0.0) {
                    return Err(bad(
                        &format!("rows[{k}].{field}"),
                        format!("{v}: allowed a finite number > 0"),
                    ));
                }
            }
            if !(0.0..90.0).contains(&row.v_angle_deg) {
                return Err(bad(
                    &format!("rows[{k}].v_angle_deg"),
                    format!("{}: allowed 0 to below 90 deg", row.v_angle_deg),
                ));
            }
            let same = |o: &ShoeTarget| {
                (
                    o.grouser_height_mm,
                    o.grouser_spacing_mm,
                    o.v_angle_deg,
                    o.load_n,
                ) == (
                    row.grouser_height_mm,
                    row.grouser_spacing_mm,
                    row.v_angle_deg,
                    row.load_n,
                )
            };
            if !rows.iter().any(same) {
                rows.push(*row);
            }
        }
        if rows.is_empty() {
            return Err(bad("rows", "empty: no drag to fit".into()));
        }
        Ok(Self {
            rows,
            width_mm: r.shoe_width_mm,
            plate_mm,
            slip: r.model_slip,
            provenance: format!(
                "{}: DEM drags ({} mode, coarse-graining scale {}, particles {} mm), plates {} mm",
                origin.display(),
                r.mode,
                r.coarse_graining_scale,
                r.particle_radius_mm,
                plate_mm
            ),
        })
    }

    /// The largest grouser base d, m, that fits every row's pitch (eq 27's d ≤ l cos α).
    pub fn largest_grouser_base_m(&self) -> f64 {
        self.rows
            .iter()
            .map(|r| r.grouser_spacing_mm * r.v_angle_deg.to_radians().cos() * 1e-3)
            .fold(f64::INFINITY, f64::min)
    }

    /// Each row's name in residual lists, e.g. `shoe_h15_l100_v0_w1000`.
    pub fn names(&self) -> Vec<String> {
        self.rows
            .iter()
            .map(|r| {
                format!(
                    "shoe_h{}_l{}_v{}_w{}",
                    r.grouser_height_mm, r.grouser_spacing_mm, r.v_angle_deg, r.load_n
                )
            })
            .collect()
    }

    /// The analytic plate thrust of every row (`terrain::shoe_plate`, default reading) for
    /// `soil` and grouser base `grouser_base_m`, N; an error for a geometry the model refuses.
    pub fn analytic_thrusts(
        &self,
        soil: &terrain::Soil,
        grouser_base_m: f64,
    ) -> Result<Vec<f64>, terrain::ParamError> {
        self.rows
            .iter()
            .map(|r| {
                let g = TrackGeometry::from_mm_deg(
                    self.width_mm,
                    self.plate_mm,
                    r.grouser_height_mm,
                    r.grouser_spacing_mm,
                    r.v_angle_deg,
                    grouser_base_m * 1e3,
                )?;
                Ok(
                    shoe_plate::plate_thrust(soil, &g, r.load_n, self.slip, DEFAULT_READING)
                        .thrust_n,
                )
            })
            .collect()
    }
}
