//! Bounded least-squares calibration of the unknown soil and track parameters to Table 6,
//! alone or jointly with DEM shoe drags.
//!
//! Eight unknowns x = (c, φ, K, kc, kφ, n, d, i) are fitted to eight residuals: the three
//! drawbar pulls (relative error / tolerance), the two gradabilities (error in degrees /
//! tolerance) and the three deltas (error in percentage points / tolerance). The joint fit
//! ([`Joint`]) adds one residual a DEM shoe drag, (analytic − DEM)/(tolerance · DEM) with the
//! plate model (`terrain::shoe_plate`) on the same soil and the same d, so one sand and one
//! grouser base serve both scales. Each parameter
//! is mapped to an unconstrained u by x = lo + (hi − lo)(1 + sin u)/2 (log-spaced for kφ),
//! so every trial point is inside its bounds. The sum of squares is minimised by
//! Nelder–Mead (argmin) from a deterministic Halton set of starting points, the best then
//! polished by restarts. With [`Objective::Minimax`] that least-squares optimum then starts a
//! Chebyshev fit, minimising the largest normalised residual: the question the calibration
//! answers is whether every Table 6 figure can be within its tolerance at once, and the
//! least-squares optimum can trade one figure out of tolerance for smaller errors elsewhere.
//! Same targets → same result, whatever the thread count.

use std::collections::BTreeMap;

use argmin::core::{CostFunction, Error as ArgminError, Executor};
use argmin::solver::neldermead::NelderMead;
use rayon::prelude::*;
use serde::Serialize;
use terrain::Soil;
use terrain::soil::SoilSpec;

use crate::calibration::{Bound, FitSummary, Targets};
use crate::error::Error;
use crate::shoe_targets::ShoeTargets;
use crate::table6::{self, Table6};

/// Names of the fitted quantities, in vector order.
pub const PARAMETERS: [&str; 8] = [
    "cohesion_pa",
    "friction_angle_deg",
    "shear_modulus_k_m",
    "kc",
    "kphi",
    "n",
    "grouser_base_m",
    "operating_slip",
];

/// Names of the Table 6 residuals, in vector order (a joint fit's shoe rows follow them).
pub const RESIDUALS: [&str; 8] = [
    "drawbar_pull_pre",
    "drawbar_pull_mid",
    "drawbar_pull_post",
    "max_gradability_pre",
    "max_gradability_post",
    "delta_drawbar_pull_pre_post",
    "delta_drawbar_pull_mid_post",
    "delta_gradability_pre_post",
];

/// Result of a calibration.
#[derive(Debug, Clone, Serialize)]
pub struct Fit {
    /// The fitted soil (`beach-sand`, or `joint-sand` from a joint fit).
    pub soil: SoilSpec,
    /// Grouser base length d, m.
    pub grouser_base_m: f64,
    /// Operating slip.
    pub operating_slip: f64,
    /// Table 6 from the fitted model.
    pub model: Table6,
    /// Residuals in the quantities' own units (N, degrees, percentage points).
    pub residuals: BTreeMap<String, f64>,
    /// Residuals divided by their tolerances.
    pub normalised_residuals: BTreeMap<String, f64>,
    /// Sum of squared normalised residuals.
    pub cost: f64,
    /// Largest |normalised residual|; ≤ 1 means every target is within tolerance.
    pub max_normalised_residual: f64,
    /// The objective minimised.
    pub objective: Objective,
    /// Parameters within 0.1 % of a bound (fixed ones, lower = upper, are not listed).
    pub at_bounds: Vec<String>,
    /// Number of Nelder–Mead starts.
    pub starts: usize,
    /// With a joint fit: each DEM drag against the fitted plate model.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub shoe_rows: Vec<ShoeRow>,
}

/// A DEM drag beside the fitted plate model, N.
#[derive(Debug, Clone, Serialize)]
pub struct ShoeRow {
    /// The row's name (`shoe_h15_l100_v0_w1000`).
    pub name: String,
    /// The DEM's steady thrust, N.
    pub dem_thrust_n: f64,
    /// The plate model's thrust on the fitted soil and d, N.
    pub analytic_thrust_n: f64,
}

/// What a joint fit adds to Table 6: the DEM drags and their relative tolerance.
#[derive(Debug, Clone, Copy)]
pub struct Joint<'a> {
    /// The drags.
    pub shoes: &'a ShoeTargets,
    /// Relative tolerance on each drag's thrust (0.15 = 15 %).
    pub tolerance_rel: f64,
}

impl Fit {
    /// The fitted values in [`PARAMETERS`] order.
    pub fn parameter_values(&self) -> [f64; 8] {
        let s = &self.soil;
        [
            s.cohesion_pa,
            s.friction_angle_deg,
            s.shear_modulus_k_m,
            s.kc,
            s.kphi,
            s.n,
            self.grouser_base_m,
            self.operating_slip,
        ]
    }

    /// The summary stored in the calibration file.
    pub fn summary(&self) -> FitSummary {
        FitSummary {
            objective: format!("{:?}", self.objective),
            cost: self.cost,
            max_normalised_residual: self.max_normalised_residual,
            normalised_residuals: self.normalised_residuals.clone(),
            at_bounds: self.at_bounds.clone(),
        }
    }
}

/// What the fit minimises over the tolerance-normalised residuals r.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Objective {
    /// Σ r².
    LeastSquares,
    /// max |r|, started from the least-squares optimum.
    Minimax,
}

#[derive(Clone)]
struct Problem<'a> {
    objective: Objective,
    targets: &'a Targets,
    joint: Option<Joint<'a>>,
    bounds: [Bound; 8],
    log_scale: [bool; 8],
}

impl<'a> Problem<'a> {
    fn new(targets: &'a Targets, joint: Option<Joint<'a>>, objective: Objective) -> Self {
        let b = &targets.bounds;
        let bounds = [
            b.cohesion_pa,
            b.friction_angle_deg,
            b.shear_modulus_k_m,
            b.kc,
            b.kphi,
            b.n,
            b.grouser_base_m,
            b.operating_slip,
        ];
        let mut bounds = bounds;
        if let Some(j) = joint {
            // The one d must fit every drag's pitch (eq 27); a geometric limit, not a widening.
            let [lo, hi] = bounds[6];
            bounds[6] = [
                lo.min(j.shoes.largest_grouser_base_m()),
                hi.min(j.shoes.largest_grouser_base_m()),
            ];
        }
        let log_scale = bounds.map(|[lo, hi]| lo > 0.0 && hi / lo >= 100.0);
        Self {
            objective,
            targets,
            joint,
            bounds,
            log_scale,
        }
    }

    /// Maps a point of the unit cube to parameter values.
    fn unit_to_params(&self, t: &[f64]) -> [f64; 8] {
        std::array::from_fn(|k| {
            let [lo, hi] = self.bounds[k];
            let t = t[k].clamp(0.0, 1.0);
            if self.log_scale[k] {
                lo * (hi / lo).powf(t)
            } else {
                lo + (hi - lo) * t
            }
        })
    }

    fn params(&self, u: &[f64]) -> [f64; 8] {
        let t: Vec<f64> = u.iter().map(|u| 0.5 * (1.0 + u.sin())).collect();
        self.unit_to_params(&t)
    }

    fn soil(&self, x: &[f64; 8]) -> Result<Soil, terrain::ParamError> {
        let (name, source) = match self.joint {
            None => (
                "beach-sand".to_string(),
                "uatv calibrate: bounded least-squares fit to the paper's Table 6 \
                 (assets/calibration/table6-targets.toml); bulk density from paper Table 1"
                    .to_string(),
            ),
            Some(j) => (
                "joint-sand".to_string(),
                format!(
                    "uatv calibrate --joint: one sand and one grouser base fitted to the paper's \
                     Table 6 and the DEM shoe drags of {}; bulk density from paper Table 1",
                    j.shoes.provenance
                ),
            ),
        };
        Soil::new(SoilSpec {
            name,
            source,
            cohesion_pa: x[0],
            friction_angle_deg: x[1],
            shear_modulus_k_m: x[2],
            kc: x[3],
            kphi: x[4],
            n: x[5],
            bulk_density_kg_m3: self.targets.bulk_density_kg_m3,
            hump_shear: None,
        })
    }

    /// Table 6 and the joint fit's plate thrusts (N) at `x`; `None` where the model cannot
    /// evaluate it.
    fn evaluate(&self, x: &[f64; 8]) -> Option<(Table6, Vec<f64>)> {
        let soil = self.soil(x).ok()?;
        let table = table6::analytic(&soil, x[6], x[7], self.targets.weight_n).ok()?;
        let shoes = match self.joint {
            Some(j) => j.shoes.analytic_thrusts(&soil, x[6]).ok()?,
            None => Vec::new(),
        };
        Some((table, shoes))
    }

    /// Names of the residuals, Table 6's then the drags'.
    fn residual_names(&self) -> Vec<String> {
        let shoes = self.joint.map(|j| j.shoes.names()).unwrap_or_default();
        RESIDUALS
            .iter()
            .map(|s| s.to_string())
            .chain(shoes)
            .collect()
    }

    /// Raw residuals (N, deg, pct points, and N for the drags) and normalised ones.
    fn residuals(&self, m: &Table6, shoe_thrusts: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let p = &self.targets.paper;
        let pd = &self.targets.paper_deltas_pct;
        let tol = &self.targets.tolerance;
        let d = m.deltas();
        let raw = [
            m.drawbar_pull_n.pre - p.drawbar_pull_n.pre,
            m.drawbar_pull_n.mid - p.drawbar_pull_n.mid,
            m.drawbar_pull_n.post - p.drawbar_pull_n.post,
            m.max_gradability_deg.pre - p.max_gradability_deg.pre,
            m.max_gradability_deg.post - p.max_gradability_deg.post,
            d.drawbar_pull_pre_post - pd.drawbar_pull_pre_post,
            d.drawbar_pull_mid_post - pd.drawbar_pull_mid_post,
            d.gradability_pre_post - pd.gradability_pre_post,
        ];
        let scale = [
            p.drawbar_pull_n.pre * tol.drawbar_pull_rel,
            p.drawbar_pull_n.mid * tol.drawbar_pull_rel,
            p.drawbar_pull_n.post * tol.drawbar_pull_rel,
            tol.gradability_deg,
            tol.gradability_deg,
            tol.delta_pct_points,
            tol.delta_pct_points,
            tol.delta_pct_points,
        ];
        let mut raw = raw.to_vec();
        let mut scale = scale.to_vec();
        if let Some(j) = self.joint {
            for (row, t) in j.shoes.rows.iter().zip(shoe_thrusts) {
                raw.push(t - row.dem_thrust_n);
                scale.push(j.tolerance_rel * row.dem_thrust_n);
            }
        }
        let norm = raw.iter().zip(&scale).map(|(r, s)| r / s).collect();
        (raw, norm)
    }
}

/// Penalty for parameter sets the model cannot evaluate (never inside sensible bounds).
const INFEASIBLE_COST: f64 = 1e12;

impl CostFunction for Problem<'_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, u: &Vec<f64>) -> Result<f64, ArgminError> {
        let x = self.params(u);
        Ok(match self.evaluate(&x) {
            Some((m, shoes)) => {
                let r = self.residuals(&m, &shoes).1;
                let c = match self.objective {
                    Objective::LeastSquares => r.iter().map(|r| r * r).sum(),
                    Objective::Minimax => r.iter().fold(0.0_f64, |a, r| a.max(r.abs())),
                };
                if c.is_finite() { c } else { INFEASIBLE_COST }
            }
            None => INFEASIBLE_COST,
        })
    }
}

/// The k-th point (k ≥ 1) of the Halton sequence in `dims` dimensions.
fn halton(k: usize, dims: usize) -> Vec<f64> {
    const PRIMES: [usize; 8] = [2, 3, 5, 7, 11, 13, 17, 19];
    PRIMES[..dims]
        .iter()
        .map(|&base| {
            let (mut f, mut r, mut i) = (1.0, 0.0, k);
            while i > 0 {
                f /= base as f64;
                r += f * (i % base) as f64;
                i /= base;
            }
            r
        })
        .collect()
}

fn nelder_mead(problem: &Problem, start: Vec<f64>, iters: u64) -> (Vec<f64>, f64) {
    let mut simplex = vec![start.clone()];
    for k in 0..start.len() {
        let mut v = start.clone();
        v[k] += 0.3;
        simplex.push(v);
    }
    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(1e-12)
        .expect("1e-12 is a valid tolerance");
    match Executor::new(problem.clone(), solver)
        .configure(|s| s.max_iters(iters))
        .run()
    {
        Ok(r) => {
            let cost = r.state.best_cost;
            (r.state.best_param.unwrap_or(start), cost)
        }
        Err(_) => (start, INFEASIBLE_COST),
    }
}

/// Polishes `best` by Nelder–Mead restarts until a restart no longer improves it.
fn polish(problem: &Problem, best: (Vec<f64>, f64), rounds: usize) -> (Vec<f64>, f64) {
    (0..rounds).fold(best, |(u, c), _| {
        let (u2, c2) = nelder_mead(problem, u.clone(), 4000);
        if c2 < c { (u2, c2) } else { (u, c) }
    })
}

/// Fits the eight unknowns to `targets`, and with `joint` to its DEM drags too, from
/// `starts` starting points.
pub fn calibrate(
    targets: &Targets,
    joint: Option<Joint>,
    starts: usize,
    objective: Objective,
) -> Result<Fit, Error> {
    if starts == 0 {
        return Err(Error::Usage("--starts must be at least 1".into()));
    }
    let problem = Problem::new(targets, joint, Objective::LeastSquares);
    // u = asin(2t − 1) puts the start at unit-cube point t.
    let to_u = |t: Vec<f64>| -> Vec<f64> { t.iter().map(|t| (2.0 * t - 1.0).asin()).collect() };
    let runs: Vec<(Vec<f64>, f64)> = (1..=starts)
        .into_par_iter()
        .map(|k| nelder_mead(&problem, to_u(halton(k, 8)), 4000))
        .collect();
    let best = runs
        .into_iter()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("at least one start");
    let mut best = polish(&problem, best, 3);
    let problem = Problem::new(targets, joint, objective);
    if objective == Objective::Minimax {
        let cost = problem.cost(&best.0).unwrap_or(INFEASIBLE_COST);
        best = polish(&problem, (best.0, cost), 8);
    }
    let u = best.0;
    let x = problem.params(&u);
    let soil = problem.soil(&x)?;
    let (model, shoe_thrusts) = problem.evaluate(&x).ok_or_else(|| {
        Error::Fit("calibration ended on a parameter set the model cannot evaluate".into())
    })?;
    let (raw, norm) = problem.residuals(&model, &shoe_thrusts);
    let names = problem.residual_names();
    let named = |v: &[f64]| -> BTreeMap<String, f64> {
        names.iter().cloned().zip(v.iter().copied()).collect()
    };
    let shoe_rows = match joint {
        Some(j) => j
            .shoes
            .names()
            .into_iter()
            .zip(&j.shoes.rows)
            .zip(&shoe_thrusts)
            .map(|((name, row), &t)| ShoeRow {
                name,
                dem_thrust_n: row.dem_thrust_n,
                analytic_thrust_n: t,
            })
            .collect(),
        None => Vec::new(),
    };
    let at_bounds = PARAMETERS
        .iter()
        .zip(x.iter().zip(problem.bounds))
        .filter(|(_, (v, [lo, hi]))| {
            let span = hi - lo;
            span > 0.0 && ((*v - lo) / span < 1e-3 || (hi - *v) / span < 1e-3)
        })
        .map(|(n, _)| n.to_string())
        .collect();
    Ok(Fit {
        soil: soil.spec().clone(),
        grouser_base_m: x[6],
        operating_slip: x[7],
        model,
        residuals: named(&raw),
        cost: norm.iter().map(|r| r * r).sum(),
        max_normalised_residual: norm.iter().fold(0.0_f64, |a, r| a.max(r.abs())),
        objective,
        normalised_residuals: named(&norm),
        at_bounds,
        starts,
        shoe_rows,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn halton_is_the_van_der_corput_sequence_per_base() {
        // base 2: 1/2, 1/4, 3/4; base 3: 1/3, 2/3, 1/9
        assert_eq!(halton(1, 2), vec![0.5, 1.0 / 3.0]);
        assert_eq!(halton(2, 2), vec![0.25, 2.0 / 3.0]);
        assert_eq!(halton(3, 2), vec![0.75, 1.0 / 9.0]);
    }

    #[test]
    fn unit_map_respects_bounds_and_log_scale() {
        let targets = Targets::builtin().unwrap();
        let p = Problem::new(&targets, None, Objective::LeastSquares);
        let lo = p.unit_to_params(&[0.0; 8]);
        let hi = p.unit_to_params(&[1.0; 8]);
        let b = &targets.bounds;
        assert_eq!(lo[0], b.cohesion_pa[0]);
        assert_eq!(hi[4], b.kphi[1]);
        // kφ spans 200×, so it is log-spaced: the midpoint is the geometric mean.
        let mid = p.unit_to_params(&[0.5; 8]);
        assert!((mid[4] - (b.kphi[0] * b.kphi[1]).sqrt()).abs() < 1e-6 * mid[4]);
        assert!((mid[1] - 0.5 * (b.friction_angle_deg[0] + b.friction_angle_deg[1])).abs() < 1e-12);
    }
}
