//! Track design optimisation (paper §5): maximise single-track drawbar pull (eq 28) over the
//! Table 4 design space under the power (eq 29) and grouser-height (eq 30) constraints.

pub mod grid;
pub mod search;
pub mod woa;

use std::collections::BTreeMap;

use serde::Serialize;
use terrain::constraints::{self, ConstraintValue, PowerLimit};
use terrain::performance::{self, Operating};
use terrain::{ParamError, TrackGeometry};
use vehicle_models::design_space::DesignSpace;

use crate::calibration::Calibration;

/// A design in the optimiser's variables: width, length, grouser height, spacing (mm), V-angle (deg).
pub type Design = [f64; 5];

/// The design as JSON keys.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DesignJson {
    /// b, mm.
    pub track_width_mm: f64,
    /// L, mm.
    pub track_length_mm: f64,
    /// h, mm.
    pub grouser_height_mm: f64,
    /// l, mm.
    pub grouser_spacing_mm: f64,
    /// α, degrees.
    pub v_angle_deg: f64,
}

impl From<Design> for DesignJson {
    fn from(x: Design) -> Self {
        Self {
            track_width_mm: x[0],
            track_length_mm: x[1],
            grouser_height_mm: x[2],
            grouser_spacing_mm: x[3],
            v_angle_deg: x[4],
        }
    }
}

/// The optimisation problem: objective, constraints and the operating point they are taken at.
#[derive(Debug, Clone)]
pub struct TrackProblem {
    /// Soil, grouser base d and operating slip.
    pub calibration: Calibration,
    /// Bounds of the design variables.
    pub space: DesignSpace,
    /// η, P_max and speed of eq 29.
    pub power: PowerLimit,
    /// Weight per track W, N.
    pub weight_n: f64,
    /// Design-qualification limit on the nominal ground pressure W/(bL), Pa.
    pub max_ground_pressure_pa: f64,
}

/// Default ground-pressure limit: the original (pre) track's 56 689 Pa (Table 6). The paper
/// names "design qualification standards" without giving them; without such a limit the
/// printed model rewards vanishing track widths, because the flank-shear term of eq 23,
/// W·h/(π·b)·arctan(h/b), grows without bound as b → 0.
pub fn default_max_ground_pressure() -> f64 {
    vehicle_models::TRACK_WEIGHT_N
        / (vehicle_models::designs::PRE.width_mm * vehicle_models::designs::PRE.length_mm * 1e-6)
}

/// One design evaluated: objective and every constraint.
#[derive(Debug, Clone, Serialize)]
pub struct Evaluation {
    /// The design.
    pub design: DesignJson,
    /// Drawbar pull at the operating slip on the flat, N (eq 28).
    pub drawbar_pull_n: f64,
    /// Each constraint's value, limit and whether it holds.
    pub constraints: BTreeMap<&'static str, ConstraintValue>,
    /// Every constraint holds.
    pub feasible: bool,
}

/// Weight of a unit normalised constraint violation in the penalised fitness, N: far above
/// any drawbar pull, so a feasible design always beats an infeasible one nearby.
const PENALTY_N: f64 = 1e6;

impl TrackProblem {
    /// The validated geometry of design `x` with the calibrated grouser base.
    pub fn geometry(&self, x: &Design) -> Result<TrackGeometry, ParamError> {
        TrackGeometry::from_mm_deg(
            x[0],
            x[1],
            x[2],
            x[3],
            x[4],
            self.calibration.grouser_base_m * 1e3,
        )
    }

    /// The design-qualification limit that keeps eq 27 meaningful: grouser tips cover at most
    /// the whole track, d/(l cos α) ≤ 1.
    fn tip_fraction(&self, x: &Design) -> ConstraintValue {
        let fraction = self.calibration.grouser_base_m * 1e3 / (x[3] * x[4].to_radians().cos());
        ConstraintValue {
            value: fraction,
            limit: 1.0,
            satisfied: fraction <= 1.0,
        }
    }

    /// Objective and constraints of design `x`.
    pub fn evaluate(&self, x: &Design) -> Evaluation {
        let mut constraints = BTreeMap::new();
        let tip = self.tip_fraction(x);
        constraints.insert("grouser_tip_fraction", tip);
        let p = self.weight_n / (x[0] * x[1] * 1e-6);
        constraints.insert(
            "ground_pressure",
            ConstraintValue {
                value: p,
                limit: self.max_ground_pressure_pa,
                satisfied: p <= self.max_ground_pressure_pa,
            },
        );
        let mut dp = f64::NAN;
        if let (true, Ok(g)) = (tip.satisfied, self.geometry(x)) {
            let soil = &self.calibration.soil;
            let op = Operating {
                weight_n: self.weight_n,
                slip: self.calibration.operating_slip,
                slope_rad: 0.0,
            };
            dp = performance::drawbar_pull(soil, &g, &op);
            constraints.insert("power_eq29", constraints::power(soil, &g, &op, &self.power));
            constraints.insert("grouser_height_eq30", constraints::grouser_height(soil, &g));
        }
        let feasible = dp.is_finite() && constraints.values().all(|c| c.satisfied);
        Evaluation {
            design: (*x).into(),
            drawbar_pull_n: dp,
            constraints,
            feasible,
        }
    }

    /// Drawbar pull minus a penalty for each normalised constraint violation, N.
    pub fn fitness(&self, x: &Design) -> f64 {
        let e = self.evaluate(x);
        let violation: f64 = e
            .constraints
            .values()
            .map(|c| ((c.value - c.limit) / c.limit.abs().max(1e-12)).max(0.0))
            .sum();
        if e.drawbar_pull_n.is_finite() {
            e.drawbar_pull_n - PENALTY_N * violation
        } else {
            -PENALTY_N * (1.0 + violation)
        }
    }
}

/// Converts a slice from the optimisers into a design.
pub fn design(x: &[f64]) -> Design {
    std::array::from_fn(|k| x[k])
}
