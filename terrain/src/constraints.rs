//! Design constraints of the optimisation (paper eqs 29–30).

use serde::Serialize;

use crate::earth_pressure::rankine_passive_reach;
use crate::error::{ParamError, check_range};
use crate::geometry::TrackGeometry;
use crate::performance::{Operating, evaluate};
use crate::soil::Soil;

/// A constraint's value against its limit (satisfied when value ≤ limit).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ConstraintValue {
    /// Left-hand side.
    pub value: f64,
    /// Right-hand side.
    pub limit: f64,
    /// value ≤ limit.
    pub satisfied: bool,
}

impl ConstraintValue {
    fn new(value: f64, limit: f64) -> Self {
        Self {
            value,
            limit,
            satisfied: value <= limit,
        }
    }
    /// limit − value (negative when violated).
    pub fn slack(&self) -> f64 {
        self.limit - self.value
    }
}

/// Power available to one track for overcoming resistance (eq 29's η·P_max and v).
///
/// The paper gives neither η nor P_max. Defaults (our choice, DESIGN §3.1): η = 0.85, the
/// product of an electric motor (≈0.93) and a single-stage final drive plus sprocket (≈0.92);
/// P_max = 7.5 kW per track motor; v = 1.5 m/s, a beach towing speed of 5.4 km/h.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PowerLimit {
    /// Drivetrain efficiency η, 0–1.
    pub efficiency: f64,
    /// Maximum motor power per track P_max, W.
    pub max_power_w: f64,
    /// Travel speed v, m/s.
    pub speed_m_s: f64,
}

impl Default for PowerLimit {
    fn default() -> Self {
        Self {
            efficiency: 0.85,
            max_power_w: 7_500.0,
            speed_m_s: 1.5,
        }
    }
}

impl PowerLimit {
    /// Validated power limit.
    pub fn new(efficiency: f64, max_power_w: f64, speed_m_s: f64) -> Result<Self, ParamError> {
        let o = "power limit";
        check_range(o, "efficiency", efficiency, 1e-3, 1.0, "")?;
        check_range(o, "max_power_w", max_power_w, 0.0, 1e8, "W")?;
        check_range(o, "speed_m_s", speed_m_s, 0.0, 100.0, "m/s")?;
        Ok(Self {
            efficiency,
            max_power_w,
            speed_m_s,
        })
    }
}

/// Eq 29: (F_rc + F_rb + W f cos θ + W sin θ)·v ≤ η·P_max, in W.
pub fn power(
    soil: &Soil,
    geometry: &TrackGeometry,
    op: &Operating,
    limit: &PowerLimit,
) -> ConstraintValue {
    let t = evaluate(soil, geometry, op);
    let resistance = t.compaction_n + t.bulldozing_n + t.rolling_n + t.grade_n;
    ConstraintValue::new(
        resistance * limit.speed_m_s,
        limit.efficiency * limit.max_power_w,
    )
}

/// Eq 30: 2h/tan(45° − φ/2) ≤ l — the Rankine passive wedge in front of one grouser
/// (length h/tan(45° − φ/2), counted twice) must fit within the grouser spacing, in m.
pub fn grouser_height(soil: &Soil, geometry: &TrackGeometry) -> ConstraintValue {
    let phi = soil.friction_angle();
    let wedge = 2.0 * rankine_passive_reach(geometry.grouser.height_m, phi);
    ConstraintValue::new(wedge, geometry.grouser.spacing_m)
}
