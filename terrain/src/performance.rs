//! Drawbar pull (paper eq 28) and maximum gradability of one track.

use argmin::core::{CostFunction, Error as ArgminError, Executor};
use argmin::solver::brent::BrentRoot;
use serde::Serialize;

use crate::error::{TerrainError, check_range};
use crate::geometry::TrackGeometry;
use crate::soil::Soil;
use crate::{resistance, track};

/// Operating point of one track.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Operating {
    /// Weight carried by the track W, N (10 kN in the paper).
    pub weight_n: f64,
    /// Slip i = (u_t − u_a)/u_t (eq 5), dimensionless.
    pub slip: f64,
    /// Slope θ, rad (the α of eq 28); the soil carries W·cos θ.
    pub slope_rad: f64,
}

impl Operating {
    /// Validated operating point.
    pub fn new(weight_n: f64, slip: f64, slope_rad: f64) -> Result<Self, crate::ParamError> {
        let o = "operating point";
        check_range(o, "weight_n", weight_n, 1e-3, 1e8, "N")?;
        check_range(o, "slip", slip, 0.0, 1.0, "")?;
        check_range(o, "slope_rad", slope_rad, -1.5, 1.5, "rad")?;
        Ok(Self {
            weight_n,
            slip,
            slope_rad,
        })
    }

    /// Load normal to the ground, W·cos θ, N.
    pub fn normal_load(&self) -> f64 {
        self.weight_n * self.slope_rad.cos()
    }
}

/// Every term of the single-track model at one operating point, N unless stated.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TractionBreakdown {
    /// Mean ground pressure W cos θ/(bL), Pa (eq 19).
    pub p_pa: f64,
    /// Sinkage z, m (eq 1).
    pub z_m: f64,
    /// Base shear F1 (eq 21).
    pub f1_n: f64,
    /// Grouser shear-plane thrust F2 (eq 22).
    pub f2_n: f64,
    /// Flank shear F3 (eq 23).
    pub f3_n: f64,
    /// Soil thrust H (eq 24).
    pub h_n: f64,
    /// Bulldozing resistance (eq 26).
    pub bulldozing_n: f64,
    /// Compaction resistance (eq 27).
    pub compaction_n: f64,
    /// Rolling resistance W f cos θ (eq 28).
    pub rolling_n: f64,
    /// Grade resistance W sin θ (eq 28).
    pub grade_n: f64,
    /// Drawbar pull H − F_rc − F_rb − W f cos θ − W sin θ (eq 28).
    pub drawbar_pull_n: f64,
}

/// Evaluates the paper's single-track model (eqs 19–28) at `op`.
pub fn evaluate(soil: &Soil, geometry: &TrackGeometry, op: &Operating) -> TractionBreakdown {
    let w_n = op.normal_load();
    let p = track::ground_pressure(geometry, w_n);
    let z = crate::bekker::sinkage(soil, geometry.width_m, p);
    let [f1, f2, f3, h] = track::thrust(soil, geometry, w_n, op.slip);
    let bulldozing = resistance::bulldozing(soil, geometry.width_m, z);
    let compaction = resistance::compaction(soil, geometry, z);
    let rolling = resistance::rolling(op.weight_n, op.slope_rad);
    let grade = resistance::grade(op.weight_n, op.slope_rad);
    TractionBreakdown {
        p_pa: p,
        z_m: z,
        f1_n: f1,
        f2_n: f2,
        f3_n: f3,
        h_n: h,
        bulldozing_n: bulldozing,
        compaction_n: compaction,
        rolling_n: rolling,
        grade_n: grade,
        drawbar_pull_n: h - compaction - bulldozing - rolling - grade,
    }
}

/// Drawbar pull at `op`, N (eq 28).
pub fn drawbar_pull(soil: &Soil, geometry: &TrackGeometry, op: &Operating) -> f64 {
    evaluate(soil, geometry, op).drawbar_pull_n
}

/// Steepest slope searched by [`max_gradability`], rad (80°).
pub const MAX_SLOPE: f64 = 80.0 * std::f64::consts::PI / 180.0;

struct DrawbarOnSlope<'a> {
    soil: &'a Soil,
    geometry: &'a TrackGeometry,
    weight_n: f64,
    slip: f64,
}

impl CostFunction for DrawbarOnSlope<'_> {
    type Param = f64;
    type Output = f64;
    fn cost(&self, slope: &f64) -> Result<f64, ArgminError> {
        let op = Operating {
            weight_n: self.weight_n,
            slip: self.slip,
            slope_rad: *slope,
        };
        Ok(drawbar_pull(self.soil, self.geometry, &op))
    }
}

/// Maximum gradability: the slope θ at which DP(θ) = 0 with normal load W cos θ and grade
/// resistance W sin θ (eq 28), at slip `slip`, rad. Zero when the track cannot pull on the
/// flat; [`MAX_SLOPE`] when it still pulls there.
pub fn max_gradability(
    soil: &Soil,
    geometry: &TrackGeometry,
    weight_n: f64,
    slip: f64,
) -> Result<f64, TerrainError> {
    let problem = DrawbarOnSlope {
        soil,
        geometry,
        weight_n,
        slip,
    };
    let at = |s: f64| problem.cost(&s).unwrap_or(f64::NAN);
    if at(0.0) <= 0.0 {
        return Ok(0.0);
    }
    if at(MAX_SLOPE) > 0.0 {
        return Ok(MAX_SLOPE);
    }
    let solver = BrentRoot::new(0.0, MAX_SLOPE, 1e-12);
    let result = Executor::new(problem, solver)
        .configure(|s| s.param(0.2).max_iters(200))
        .run()
        .map_err(|e| TerrainError::Solver(format!("gradability root: {e}")))?;
    result
        .state
        .best_param
        .ok_or_else(|| TerrainError::Solver("gradability root: no result".into()))
}
