//! The track sidecar: track and grouser geometry and drivetrain limits of a URDF vehicle (TOML).

use std::path::Path;

use serde::Deserialize;
use terrain::error::check_range;
use terrain::{ParamError, TrackGeometry};

use crate::urdf::VehicleError;

/// Track and grouser dimensions in the paper's units, as written in the sidecar.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrackSpec {
    /// Track width b, mm.
    pub width_mm: f64,
    /// Ground contact length L, mm.
    pub length_mm: f64,
    /// Grouser height h, mm.
    pub grouser_height_mm: f64,
    /// Grouser spacing l, mm.
    pub grouser_spacing_mm: f64,
    /// V-shaped angle α, degrees.
    pub v_angle_deg: f64,
    /// Grouser base length d, mm; absent: the calibration's value is used.
    #[serde(default)]
    pub grouser_base_mm: Option<f64>,
    /// Depth of the belt's ground run below the track link origin, m.
    pub belt_depth_m: f64,
}

/// Motor and final-drive limits of one track, at the sprocket.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Drivetrain {
    /// Sprocket pitch radius, m (belt speed = ω·r).
    pub sprocket_radius_m: f64,
    /// Peak motor torque at the sprocket, N·m.
    pub max_torque_nm: f64,
    /// Peak mechanical power, W.
    pub max_power_w: f64,
    /// Motor and drive efficiency, electrical → mechanical, dimensionless (0, 1].
    pub efficiency: f64,
}

/// The whole sidecar file.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sidecar {
    /// Track and grouser geometry.
    pub track: TrackSpec,
    /// Drivetrain limits.
    pub drivetrain: Drivetrain,
}

impl Sidecar {
    /// Parses and validates sidecar text; `path` names the file in errors.
    pub fn from_toml_str(text: &str, path: &Path) -> Result<Self, VehicleError> {
        let invalid = |element: &str, message: String| VehicleError::Invalid {
            path: path.to_path_buf(),
            element: element.into(),
            message,
        };
        let sidecar: Sidecar = toml::from_str(text).map_err(|e| invalid("toml", e.to_string()))?;
        sidecar
            .validate()
            .map_err(|e| invalid(e.field, e.to_string()))?;
        Ok(sidecar)
    }

    /// Checks every value against its allowed range; the error names the field.
    pub fn validate(&self) -> Result<(), ParamError> {
        let t = &self.track;
        self.geometry(t.grouser_base_mm.unwrap_or(0.0) * 1e-3)?;
        check_range("track", "belt_depth_m", t.belt_depth_m, 0.0, 2.0, "m")?;
        let d = &self.drivetrain;
        let o = "drivetrain";
        check_range(o, "sprocket_radius_m", d.sprocket_radius_m, 0.01, 2.0, "m")?;
        check_range(o, "max_torque_nm", d.max_torque_nm, 1.0, 1e6, "N·m")?;
        check_range(o, "max_power_w", d.max_power_w, 1.0, 1e7, "W")?;
        check_range(o, "efficiency", d.efficiency, 0.01, 1.0, "")?;
        Ok(())
    }

    /// Validated SI track geometry; the sidecar's grouser base wins over `default_base_m`, m.
    pub fn geometry(&self, default_base_m: f64) -> Result<TrackGeometry, ParamError> {
        let t = &self.track;
        TrackGeometry::from_mm_deg(
            t.width_mm,
            t.length_mm,
            t.grouser_height_mm,
            t.grouser_spacing_mm,
            t.v_angle_deg,
            t.grouser_base_mm.unwrap_or(default_base_m * 1e3),
        )
    }
}
