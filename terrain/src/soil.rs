//! Soil parameter sets: validated on construction, read from TOML, with built-in presets.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::{ParamError, TerrainError, check_range};
use crate::shear::{HumpShear, Mobilisation};

/// The soil parameters of the Bekker–Wong and Mohr–Coulomb relations, as written in files.
///
/// Units are in the field names; angles are in degrees here and in radians in [`Soil`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SoilSpec {
    /// Short identifier, e.g. `dry-sand`.
    pub name: String,
    /// Where the numbers come from (book, table, calibration run).
    pub source: String,
    /// Cohesion c, Pa (paper eq 3).
    pub cohesion_pa: f64,
    /// Angle of internal friction φ, degrees (paper eq 3).
    pub friction_angle_deg: f64,
    /// Shear deformation modulus K of Janosi–Hanamoto, m (paper eq 3).
    pub shear_modulus_k_m: f64,
    /// Cohesive modulus of deformation kc, N/m^(n+1) (paper eq 1).
    pub kc: f64,
    /// Frictional modulus of deformation kφ, N/m^(n+2) (paper eq 1).
    pub kphi: f64,
    /// Exponent of deformation n, dimensionless (paper eq 1).
    pub n: f64,
    /// Bulk density ρ, kg/m³; the unit weight is γ = ρ·g (paper eq 14).
    pub bulk_density_kg_m3: f64,
    /// Wong's hump-shaped shear curve of a dense sand (table `[hump_shear]`); without it the
    /// shear follows Janosi–Hanamoto with K (`shear_modulus_k_m`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hump_shear: Option<HumpShear>,
}

/// A validated soil. Construct with [`Soil::new`] or load with [`Soil::from_toml_file`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "SoilSpec", into = "SoilSpec")]
pub struct Soil {
    spec: SoilSpec,
    phi: f64,
}

/// Allowed ranges (inclusive). They span Wong's Table 2.3 (heavy clay has c ≈ 69 kPa and
/// n ≈ 0.11; snow has n ≈ 1.6) with margin, and exclude φ = 0 because the Terzaghi factors
/// divide by tan φ.
pub mod limits {
    /// c, Pa.
    pub const COHESION_PA: (f64, f64) = (0.0, 200_000.0);
    /// φ, degrees.
    pub const FRICTION_ANGLE_DEG: (f64, f64) = (0.5, 50.0);
    /// K, m.
    pub const SHEAR_MODULUS_K_M: (f64, f64) = (1e-4, 0.5);
    /// kc, N/m^(n+1).
    pub const KC: (f64, f64) = (0.0, 1e8);
    /// kφ, N/m^(n+2).
    pub const KPHI: (f64, f64) = (0.0, 1e10);
    /// n, dimensionless.
    pub const N: (f64, f64) = (0.05, 2.0);
    /// ρ, kg/m³.
    pub const BULK_DENSITY_KG_M3: (f64, f64) = (100.0, 3000.0);
    /// K_r of the hump-shaped shear curve, dimensionless (1: no drop after the peak).
    pub const RESIDUAL_RATIO: (f64, f64) = (0.05, 1.0);
}

impl Soil {
    /// Validates every field of `spec`; the error names the field and its allowed range.
    pub fn new(spec: SoilSpec) -> Result<Self, ParamError> {
        let owner = format!("soil '{}'", spec.name);
        let o = owner.as_str();
        use limits::*;
        check_range(
            o,
            "cohesion_pa",
            spec.cohesion_pa,
            COHESION_PA.0,
            COHESION_PA.1,
            "Pa",
        )?;
        let phi_deg = check_range(
            o,
            "friction_angle_deg",
            spec.friction_angle_deg,
            FRICTION_ANGLE_DEG.0,
            FRICTION_ANGLE_DEG.1,
            "deg",
        )?;
        check_range(
            o,
            "shear_modulus_k_m",
            spec.shear_modulus_k_m,
            SHEAR_MODULUS_K_M.0,
            SHEAR_MODULUS_K_M.1,
            "m",
        )?;
        check_range(o, "kc", spec.kc, KC.0, KC.1, "N/m^(n+1)")?;
        check_range(o, "kphi", spec.kphi, KPHI.0, KPHI.1, "N/m^(n+2)")?;
        check_range(o, "n", spec.n, N.0, N.1, "")?;
        check_range(
            o,
            "bulk_density_kg_m3",
            spec.bulk_density_kg_m3,
            BULK_DENSITY_KG_M3.0,
            BULK_DENSITY_KG_M3.1,
            "kg/m^3",
        )?;
        if let Some(h) = &spec.hump_shear {
            check_range(
                o,
                "hump_shear.residual_ratio",
                h.residual_ratio,
                RESIDUAL_RATIO.0,
                RESIDUAL_RATIO.1,
                "",
            )?;
            check_range(
                o,
                "hump_shear.peak_displacement_m",
                h.peak_displacement_m,
                SHEAR_MODULUS_K_M.0,
                SHEAR_MODULUS_K_M.1,
                "m",
            )?;
        }
        // With kc, kφ >= 0 the sinkage modulus kc/b + kφ (Wong eq 2.1) is positive at every
        // width b > 0 unless both are 0; then no load is carried and the sinkage is infinite.
        if spec.kc == 0.0 && spec.kphi == 0.0 {
            return Err(ParamError {
                owner,
                field: "kphi",
                value: spec.kphi,
                allowed: "> 0 N/m^(n+2) when kc = 0 (the sinkage modulus kc/b + kphi would be 0 \
                          at every width: the soil would carry no load)"
                    .into(),
            });
        }
        Ok(Self {
            phi: phi_deg.to_radians(),
            spec,
        })
    }

    /// Parses and validates a soil from TOML text; `origin` names the source in errors.
    pub fn from_toml_str(text: &str, origin: &Path) -> Result<Self, TerrainError> {
        let bad = |message: String| TerrainError::Parse {
            path: origin.to_path_buf(),
            message,
        };
        let spec: SoilSpec = toml::from_str(text).map_err(|e| bad(e.to_string()))?;
        // Reports and errors name the soil by `name`; `source` is its citation.
        for (field, value) in [("name", &spec.name), ("source", &spec.source)] {
            if value.trim().is_empty() {
                return Err(bad(format!(
                    "field `{field}` is empty: allowed any non-blank text"
                )));
            }
        }
        Soil::new(spec).map_err(|e| bad(e.to_string()))
    }

    /// Reads a soil TOML file.
    pub fn from_toml_file(path: &Path) -> Result<Self, TerrainError> {
        Self::from_toml_str(&crate::error::read_text(path)?, path)
    }

    /// A built-in preset by name (see [`PRESET_NAMES`]).
    pub fn preset(name: &str) -> Result<Self, TerrainError> {
        let text = PRESETS
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, t)| *t)
            .ok_or_else(|| TerrainError::UnknownSoil(name.to_string()))?;
        Self::from_toml_str(text, &PathBuf::from(format!("<built-in {name}>")))
    }

    /// A preset name or, failing that, a path to a TOML file.
    pub fn resolve(name_or_path: &str) -> Result<Self, TerrainError> {
        if PRESET_NAMES.contains(&name_or_path) {
            return Self::preset(name_or_path);
        }
        let path = Path::new(name_or_path);
        if path.extension().is_some_and(|e| e == "toml") || path.exists() {
            return Self::from_toml_file(path);
        }
        Err(TerrainError::UnknownSoil(name_or_path.to_string()))
    }

    /// Bekker's sinkage modulus k = kc/b + kφ under a track `width_m` wide, N/m^(n+2) (Wong
    /// eq 2.1), checked positive and finite, and stiff enough that the static sinkage
    /// z = (p/k)^(1/n) under the ground pressure `pressure_pa` is at most `max_sinkage_m`
    /// (`f64::INFINITY`: no bound).
    ///
    /// A soil file cannot know the track it will carry, so the mission layer calls this with
    /// its vehicle's width, pressure W/(bL) and the depth the track may sink before the hull
    /// bottoms out. Every loaded soil has k > 0 at every b > 0, but k can still be absurdly
    /// small: kc = 990, kφ = 0, n = 1.1 sinks 9.3 m under the post track (b = 0.34 m,
    /// 33.8 kPa), far outside the plate sinkages the relation was fitted to.
    pub fn check_sinkage_modulus(
        &self,
        width_m: f64,
        pressure_pa: f64,
        max_sinkage_m: f64,
    ) -> Result<f64, ParamError> {
        let owner = format!("soil '{}'", self.spec.name);
        let positive = |field: &'static str, value: f64, unit: &str| {
            if value > 0.0 && value.is_finite() {
                Ok(value)
            } else {
                Err(ParamError {
                    owner: owner.clone(),
                    field,
                    value,
                    allowed: format!("> 0 {unit}, finite"),
                })
            }
        };
        positive("width_m", width_m, "m")?;
        if !(pressure_pa >= 0.0 && pressure_pa.is_finite()) {
            return Err(ParamError {
                owner,
                field: "pressure_pa",
                value: pressure_pa,
                allowed: ">= 0 Pa, finite".into(),
            });
        }
        if max_sinkage_m.is_nan() || max_sinkage_m <= 0.0 {
            return Err(ParamError {
                owner,
                field: "max_sinkage_m",
                value: max_sinkage_m,
                allowed: "> 0 m".into(),
            });
        }
        let k = positive(
            "kc/b + kphi",
            crate::bekker::stiffness(self, width_m),
            "N/m^(n+2)",
        )?;
        let z = crate::bekker::sinkage(self, width_m, pressure_pa);
        if z > max_sinkage_m {
            // The modulus that would sink exactly max_sinkage_m: k = p / z_max^n (eq 1).
            let k_min = pressure_pa / max_sinkage_m.powf(self.spec.n);
            return Err(ParamError {
                owner,
                field: "kc/b + kphi",
                value: k,
                allowed: format!(
                    ">= {k_min:.4e} N/m^(n+2) at track width {width_m} m: under {pressure_pa:.0} Pa \
                     it sinks {z:.3} m, more than the {max_sinkage_m} m allowed"
                ),
            });
        }
        Ok(k)
    }

    /// The parameters as given.
    pub fn spec(&self) -> &SoilSpec {
        &self.spec
    }
    /// Name of the soil.
    pub fn name(&self) -> &str {
        &self.spec.name
    }
    /// Cohesion c, Pa.
    pub fn cohesion(&self) -> f64 {
        self.spec.cohesion_pa
    }
    /// Angle of internal friction φ, rad.
    pub fn friction_angle(&self) -> f64 {
        self.phi
    }
    /// Janosi–Hanamoto shear deformation modulus K, m.
    pub fn shear_modulus_k(&self) -> f64 {
        self.spec.shear_modulus_k_m
    }
    /// The shear stress–displacement curve: Wong's hump where the soil has one, else
    /// Janosi–Hanamoto with K.
    pub fn mobilisation(&self) -> Mobilisation {
        match self.spec.hump_shear {
            Some(h) => Mobilisation::Hump(h),
            None => Mobilisation::Exponential {
                k_m: self.spec.shear_modulus_k_m,
            },
        }
    }
    /// Bekker kc, N/m^(n+1).
    pub fn kc(&self) -> f64 {
        self.spec.kc
    }
    /// Bekker kφ, N/m^(n+2).
    pub fn kphi(&self) -> f64 {
        self.spec.kphi
    }
    /// Bekker exponent n.
    pub fn n(&self) -> f64 {
        self.spec.n
    }
    /// Bulk density ρ, kg/m³.
    pub fn bulk_density(&self) -> f64 {
        self.spec.bulk_density_kg_m3
    }
    /// Unit weight γ = ρ·g, N/m³.
    pub fn unit_weight(&self) -> f64 {
        self.spec.bulk_density_kg_m3 * crate::GRAVITY
    }
}

impl TryFrom<SoilSpec> for Soil {
    type Error = ParamError;
    fn try_from(spec: SoilSpec) -> Result<Self, Self::Error> {
        Soil::new(spec)
    }
}

impl From<Soil> for SoilSpec {
    fn from(s: Soil) -> Self {
        s.spec
    }
}

/// Names of the built-in presets, in the order `uatv` lists them.
pub const PRESET_NAMES: [&str; 10] = [
    "beach-sand",
    "dry-sand",
    "lete-sand",
    "sandy-loam",
    "clay",
    "saturated-sand",
    "swash-sand",
    "dem-sand",
    "joint-sand",
    "joint-dry-sand",
];

/// The preset files in `assets/soils/`, embedded so the program runs from any folder.
const PRESETS: [(&str, &str); 10] = [
    (
        "beach-sand",
        include_str!("../../assets/soils/beach-sand.toml"),
    ),
    ("dry-sand", include_str!("../../assets/soils/dry-sand.toml")),
    (
        "lete-sand",
        include_str!("../../assets/soils/lete-sand.toml"),
    ),
    (
        "sandy-loam",
        include_str!("../../assets/soils/sandy-loam.toml"),
    ),
    ("clay", include_str!("../../assets/soils/clay.toml")),
    (
        "saturated-sand",
        include_str!("../../assets/soils/saturated-sand.toml"),
    ),
    (
        "swash-sand",
        include_str!("../../assets/soils/swash-sand.toml"),
    ),
    // Measured on the DEM sand by `uatv soil-test --dem` (README, *Virtual soil tests*).
    ("dem-sand", include_str!("../../assets/soils/dem-sand.toml")),
    // Fitted to Table 6 and the DEM shoe drags at once by `uatv calibrate --joint` (README,
    // *Three sands*).
    (
        "joint-sand",
        include_str!("../../assets/soils/joint-sand.toml"),
    ),
    // joint-sand dried, for the one-sand beach's berm (its comments give the assumptions).
    (
        "joint-dry-sand",
        include_str!("../../assets/soils/joint-dry-sand.toml"),
    ),
];
