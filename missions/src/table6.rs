//! The paper's Table 6 metrics for the pre, mid and post designs.

use serde::{Deserialize, Serialize};
use terrain::performance::{self, Operating};
use terrain::{Soil, TerrainError, track};
use vehicle_models::designs::{MID, POST, PRE};
use vehicle_models::{TRACK_WEIGHT_N, TrackDesign};

use crate::calibration::Calibration;

/// A metric for the pre and post designs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PrePost {
    /// Original design.
    pub pre: f64,
    /// Optimised design.
    pub post: f64,
}

/// A metric for the pre, mid and post designs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PreMidPost {
    /// Original design.
    pub pre: f64,
    /// Post track, pre grousers.
    pub mid: f64,
    /// Optimised design.
    pub post: f64,
}

/// Table 6: ground pressure (Pa), single-track drawbar pull (N), maximum gradability (degrees).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Table6 {
    /// Mean ground contact pressure W/(bL), Pa.
    pub ground_pressure_pa: PrePost,
    /// Drawbar pull at the operating slip, N.
    pub drawbar_pull_n: PreMidPost,
    /// Maximum gradability, degrees.
    pub max_gradability_deg: PrePost,
}

/// Table 6's variation column, %.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Deltas {
    /// Ground pressure pre → post.
    pub ground_pressure_pre_post: f64,
    /// Drawbar pull pre → post.
    pub drawbar_pull_pre_post: f64,
    /// Drawbar pull mid → post (grouser optimisation only).
    pub drawbar_pull_mid_post: f64,
    /// Gradability pre → post.
    pub gradability_pre_post: f64,
}

fn pct(from: f64, to: f64) -> f64 {
    (to / from - 1.0) * 100.0
}

impl Table6 {
    /// The variation column computed from the values.
    pub fn deltas(&self) -> Deltas {
        Deltas {
            ground_pressure_pre_post: pct(
                self.ground_pressure_pa.pre,
                self.ground_pressure_pa.post,
            ),
            drawbar_pull_pre_post: pct(self.drawbar_pull_n.pre, self.drawbar_pull_n.post),
            drawbar_pull_mid_post: pct(self.drawbar_pull_n.mid, self.drawbar_pull_n.post),
            gradability_pre_post: pct(self.max_gradability_deg.pre, self.max_gradability_deg.post),
        }
    }
}

/// Table 6 from the analytic model for `soil`, grouser base `grouser_base_m` and slip `slip`,
/// each track carrying `weight_n`.
pub fn analytic(
    soil: &Soil,
    grouser_base_m: f64,
    slip: f64,
    weight_n: f64,
) -> Result<Table6, TerrainError> {
    let flat = Operating::new(weight_n, slip, 0.0)?;
    let geometry = |d: &TrackDesign| d.geometry(grouser_base_m);
    let (pre, mid, post) = (geometry(&PRE)?, geometry(&MID)?, geometry(&POST)?);
    let dp = |g| performance::drawbar_pull(soil, g, &flat);
    let grade = |g| performance::max_gradability(soil, g, weight_n, slip).map(f64::to_degrees);
    Ok(Table6 {
        ground_pressure_pa: PrePost {
            pre: track::ground_pressure(&pre, weight_n),
            post: track::ground_pressure(&post, weight_n),
        },
        drawbar_pull_n: PreMidPost {
            pre: dp(&pre),
            mid: dp(&mid),
            post: dp(&post),
        },
        max_gradability_deg: PrePost {
            pre: grade(&pre)?,
            post: grade(&post)?,
        },
    })
}

/// Table 6 from the analytic model with a calibration at the paper's 10 kN per track.
pub fn model(calibration: &Calibration) -> Result<Table6, TerrainError> {
    analytic(
        &calibration.soil,
        calibration.grouser_base_m,
        calibration.operating_slip,
        TRACK_WEIGHT_N,
    )
}
