//! Beach terrain: a cross-shore elevation profile with soil zones, a water level and optional
//! along-shore undulation, read from TOML (`assets/terrain/*.toml`).
//!
//! Coordinates: x cross-shore (increasing inland), y along-shore, z up, all m. The profile is
//! piecewise linear between its points; outside them it stays level at the end heights.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::TerrainError;
use crate::soil::Soil;

/// Along-shore sinusoidal undulation of the surface (sand ripples, beach cusps).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Undulation {
    /// Amplitude, m.
    pub amplitude_m: f64,
    /// Along-shore wavelength, m.
    pub wavelength_m: f64,
}

/// One cross-shore soil zone, from `from_x_m` to the next zone's start (the last runs inland).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ZoneSpec {
    /// Zone name (offshore, swash, wet-sand, …).
    pub name: String,
    /// Soil preset name or TOML path (relative paths are relative to the beach file).
    pub soil: String,
    /// Where the zone starts, m.
    pub from_x_m: f64,
}

/// A beach file as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BeachSpec {
    /// Short name.
    pub name: String,
    /// Mean water level, m.
    pub water_level_m: f64,
    /// Along-shore width of the modelled strip, m (centred on y = 0).
    pub width_m: f64,
    /// Cross-shore profile points (x, z), m, x strictly increasing.
    pub profile: Vec<[f64; 2]>,
    /// Soil zones, `from_x_m` strictly increasing; the first starts at or before the profile.
    pub zones: Vec<ZoneSpec>,
    /// Optional along-shore undulation.
    #[serde(default)]
    pub undulation: Option<Undulation>,
    /// Half-length over which each interior profile vertex is rounded, m (default 0: sharp
    /// kinks). Within |x − x_k| < h of vertex k the two straight segments are replaced by the
    /// parabola tangent to both at x_k ∓ h (a quadratic blend, slope continuous), so the
    /// surface has no kink: a dune toe or crest is a curve of radius ≈ 2h/Δs (Δs the change of
    /// slope), as a real one is, and a rigid track belt rolls over it instead of rocking on a
    /// kink. Must be under half the shortest profile segment.
    #[serde(default)]
    pub rounding_m: f64,
    /// Width of the band over which the pressure–sinkage law grades from one zone's soil to
    /// the next, centred on each zone edge, m (default 0: sharp edges; see
    /// `Heightfield::with_transition` for the assumption).
    #[serde(default)]
    pub transition_m: f64,
}

/// Allowed ranges of a beach file's coordinates, m.
pub mod limits {
    /// Largest |x| of a profile point or zone start, m (100 km: any modelled beach fits).
    pub const CROSS_SHORE_M: f64 = 1e5;
    /// Largest |z| of a profile point or the water level, m.
    pub const ELEVATION_M: f64 = 1e4;
    /// Undulation wavelength (lo, hi), m: from sand ripples (a few cm) to beach cusps and
    /// longer; below about a centimetre sin(2πy/λ) is sampled as noise.
    pub const WAVELENGTH_M: (f64, f64) = (0.01, 1e4);
    /// Undulation amplitude (lo, hi), m.
    pub const AMPLITUDE_M: (f64, f64) = (0.0, 10.0);
}

/// A validated beach with its soils loaded.
#[derive(Debug, Clone)]
pub struct Beach {
    spec: BeachSpec,
    soils: Vec<Soil>,
}

fn parse_error(path: &Path, message: String) -> TerrainError {
    TerrainError::Parse {
        path: path.to_path_buf(),
        message,
    }
}

impl Beach {
    /// Validates `spec`; `origin` names the file in errors and anchors relative soil paths.
    pub fn new(spec: BeachSpec, origin: &Path) -> Result<Self, TerrainError> {
        let bad = |m: String| parse_error(origin, m);
        use limits::*;
        let x_ok = |x: f64| x.abs() <= CROSS_SHORE_M;
        let z_ok = |z: f64| z.abs() <= ELEVATION_M;
        if !z_ok(spec.water_level_m) {
            return Err(bad(format!(
                "field `water_level_m` = {}: allowed -{ELEVATION_M} ..= {ELEVATION_M} m",
                spec.water_level_m
            )));
        }
        if !(spec.width_m > 0.0 && spec.width_m <= 1e4) {
            return Err(bad(format!(
                "field `width_m` = {}: allowed 0 < width_m <= 10000 m",
                spec.width_m
            )));
        }
        if spec.profile.len() < 2 {
            return Err(bad(
                "field `profile`: needs at least two [x, z] points".into()
            ));
        }
        for (k, p) in spec.profile.iter().enumerate() {
            let rising = k == 0 || p[0] > spec.profile[k - 1][0];
            if !(x_ok(p[0]) && z_ok(p[1]) && rising) {
                return Err(bad(format!(
                    "field `profile[{k}]` = [{}, {}]: allowed |x| <= {CROSS_SHORE_M} m, \
                     |z| <= {ELEVATION_M} m, x strictly increasing",
                    p[0], p[1]
                )));
            }
        }
        if spec.zones.is_empty() {
            return Err(bad("field `zones`: needs at least one zone".into()));
        }
        for (k, z) in spec.zones.iter().enumerate() {
            if !x_ok(z.from_x_m) {
                return Err(bad(format!(
                    "field `zones[{k}].from_x_m` = {}: allowed -{CROSS_SHORE_M} ..= {CROSS_SHORE_M} m",
                    z.from_x_m
                )));
            }
            for (key, value) in [("name", &z.name), ("soil", &z.soil)] {
                if value.trim().is_empty() {
                    return Err(bad(format!(
                        "field `zones[{k}].{key}` is empty: allowed any non-blank text"
                    )));
                }
            }
        }
        if spec.zones[0].from_x_m > spec.profile[0][0] {
            return Err(bad(format!(
                "field `zones[0].from_x_m` = {}: the first zone must start at or before the profile's first x = {}",
                spec.zones[0].from_x_m, spec.profile[0][0]
            )));
        }
        for (k, w) in spec.zones.windows(2).enumerate() {
            if w[1].from_x_m <= w[0].from_x_m {
                return Err(bad(format!(
                    "field `zones[{}].from_x_m` = {}: zones must start at strictly increasing x",
                    k + 1,
                    w[1].from_x_m
                )));
            }
        }
        let narrowest = spec
            .zones
            .windows(2)
            .skip(1)
            .map(|w| w[1].from_x_m - w[0].from_x_m)
            .fold(f64::INFINITY, f64::min);
        if !(spec.transition_m >= 0.0 && spec.transition_m <= narrowest.min(10.0)) {
            return Err(bad(format!(
                "field `transition_m` = {}: allowed 0 ..= {} m (at most 10 m and no wider than \
                 the narrowest inner zone)",
                spec.transition_m,
                narrowest.min(10.0)
            )));
        }
        let shortest = spec
            .profile
            .windows(2)
            .map(|w| w[1][0] - w[0][0])
            .fold(f64::INFINITY, f64::min);
        if !(spec.rounding_m >= 0.0 && spec.rounding_m < 0.5 * shortest) {
            return Err(bad(format!(
                "field `rounding_m` = {}: allowed 0 <= rounding_m < {} m (half the shortest \
                 profile segment)",
                spec.rounding_m,
                0.5 * shortest
            )));
        }
        if let Some(u) = spec.undulation {
            for (key, value, (lo, hi)) in [
                ("amplitude_m", u.amplitude_m, AMPLITUDE_M),
                ("wavelength_m", u.wavelength_m, WAVELENGTH_M),
            ] {
                if !(value >= lo && value <= hi) {
                    return Err(bad(format!(
                        "field `undulation.{key}` = {value}: allowed {lo} ..= {hi} m"
                    )));
                }
            }
        }
        let dir = origin.parent().unwrap_or(Path::new("."));
        let soils = spec
            .zones
            .iter()
            .enumerate()
            .map(|(k, z)| {
                let candidate = dir.join(&z.soil);
                let resolved = if crate::soil::PRESET_NAMES.contains(&z.soil.as_str())
                    || !candidate.exists()
                {
                    Soil::resolve(&z.soil)
                } else {
                    Soil::from_toml_file(&candidate)
                };
                resolved.map_err(|e| bad(format!("field `zones[{k}].soil`: {e}")))
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self { spec, soils })
    }

    /// Reads a beach TOML file.
    pub fn from_toml_file(path: &Path) -> Result<Self, TerrainError> {
        Self::from_toml_str(&crate::error::read_text(path)?, path)
    }

    /// Parses a beach from TOML text; `origin` names it in errors.
    pub fn from_toml_str(text: &str, origin: &Path) -> Result<Self, TerrainError> {
        let spec: BeachSpec =
            toml::from_str(text).map_err(|e| parse_error(origin, e.to_string()))?;
        Self::new(spec, origin)
    }

    /// The built-in beach (`assets/terrain/beach.toml`).
    pub fn builtin() -> Result<Self, TerrainError> {
        Self::from_toml_str(
            include_str!("../../assets/terrain/beach.toml"),
            &PathBuf::from("<built-in assets/terrain/beach.toml>"),
        )
    }

    /// The file's contents.
    pub fn spec(&self) -> &BeachSpec {
        &self.spec
    }

    /// Mean water level, m.
    pub fn water_level(&self) -> f64 {
        self.spec.water_level_m
    }

    /// Cross-shore extent of the profile (first x, last x), m.
    pub fn x_range(&self) -> (f64, f64) {
        let p = &self.spec.profile;
        (p[0][0], p[p.len() - 1][0])
    }

    /// Profile elevation at cross-shore position `x`, m, without undulation, with the
    /// vertices rounded over `rounding_m` (see [`BeachSpec::rounding_m`]).
    pub fn profile_height(&self, x: f64) -> f64 {
        let h = self.spec.rounding_m;
        let p = &self.spec.profile;
        if h > 0.0 {
            // Interior vertex within h of x (at most one: h is under half a segment).
            let k = p.partition_point(|q| q[0] <= x);
            for v in [k.saturating_sub(1), k] {
                if v == 0 || v + 1 >= p.len() || (x - p[v][0]).abs() >= h {
                    continue;
                }
                let s1 = (p[v][1] - p[v - 1][1]) / (p[v][0] - p[v - 1][0]);
                let s2 = (p[v + 1][1] - p[v][1]) / (p[v + 1][0] - p[v][0]);
                let u = x - p[v][0] + h;
                // Line 1 through the vertex plus the parabola that turns its slope into s2
                // over 2h: z = z_v + s1·(x − x_v) + (s2 − s1)·u²/(4h).
                return p[v][1] + s1 * (x - p[v][0]) + (s2 - s1) * u * u / (4.0 * h);
            }
        }
        self.sharp_profile_height(x)
    }

    /// Profile elevation at `x` between the straight segments (vertices not rounded), m.
    fn sharp_profile_height(&self, x: f64) -> f64 {
        let p = &self.spec.profile;
        let k = p.partition_point(|q| q[0] <= x);
        match k {
            0 => p[0][1],
            k if k == p.len() => p[k - 1][1],
            k => {
                let (a, b) = (p[k - 1], p[k]);
                a[1] + (b[1] - a[1]) * (x - a[0]) / (b[0] - a[0])
            }
        }
    }

    /// Surface elevation at (x, y), m: profile plus undulation A·sin(2πy/λ).
    pub fn height(&self, x: f64, y: f64) -> f64 {
        let u = self.spec.undulation.map_or(0.0, |u| {
            u.amplitude_m * (2.0 * std::f64::consts::PI * y / u.wavelength_m).sin()
        });
        self.profile_height(x) + u
    }

    /// Cross-shore slope of the profile at `x`, rad (positive rising inland).
    pub fn slope(&self, x: f64) -> f64 {
        let h = 1e-3;
        ((self.profile_height(x + h) - self.profile_height(x - h)) / (2.0 * h)).atan()
    }

    /// Index and name of the zone at cross-shore position `x`.
    pub fn zone_at(&self, x: f64) -> (usize, &str) {
        let k = self
            .spec
            .zones
            .partition_point(|z| z.from_x_m <= x)
            .saturating_sub(1);
        (k, &self.spec.zones[k].name)
    }

    /// The soil at cross-shore position `x`.
    pub fn soil_at(&self, x: f64) -> &Soil {
        &self.soils[self.zone_at(x).0]
    }

    /// The zones' soils, in zone order.
    pub fn soils(&self) -> &[Soil] {
        &self.soils
    }

    /// Water depth above the surface at (x, y), m (0 on dry land).
    pub fn water_depth(&self, x: f64, y: f64) -> f64 {
        (self.water_level() - self.height(x, y)).max(0.0)
    }

    /// Cross-shore position where the mean profile meets the water level (the shoreline), m,
    /// or `None` if the profile never crosses it.
    pub fn shoreline_x(&self) -> Option<f64> {
        let w = self.water_level();
        self.spec.profile.windows(2).find_map(|s| {
            let (a, b) = (s[0], s[1]);
            ((a[1] - w) * (b[1] - w) <= 0.0 && a[1] != b[1])
                .then(|| a[0] + (w - a[1]) * (b[0] - a[0]) / (b[1] - a[1]))
        })
    }
}
