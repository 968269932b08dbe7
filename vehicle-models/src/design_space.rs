//! The track design space searched by the optimiser (paper Table 4).

use std::path::Path;

use serde::{Deserialize, Serialize};

/// Names of the five design variables, in vector order (paper Table 4).
pub const VARIABLES: [&str; 5] = [
    "track_width_mm",
    "track_length_mm",
    "grouser_height_mm",
    "grouser_spacing_mm",
    "v_angle_deg",
];

/// Lower and upper bound of each design variable, in mm and degrees.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignSpace {
    /// Track width b, mm.
    pub track_width_mm: [f64; 2],
    /// Track length L, mm.
    pub track_length_mm: [f64; 2],
    /// Grouser height h, mm.
    pub grouser_height_mm: [f64; 2],
    /// Grouser spacing l, mm.
    pub grouser_spacing_mm: [f64; 2],
    /// V-shaped angle α, degrees.
    pub v_angle_deg: [f64; 2],
}

/// Table 4's bounds. Its lower bounds of 0 mm for width and length would make the ground
/// pressure W/(bL) infinite, so 1 mm stands in for them; its 90° V-angle makes eq 27's
/// d/(l cos α) infinite, so 89° stands in for it.
pub const TABLE4: DesignSpace = DesignSpace {
    track_width_mm: [1.0, 340.0],
    track_length_mm: [1.0, 870.0],
    grouser_height_mm: [0.0, 75.0],
    grouser_spacing_mm: [50.0, 150.0],
    v_angle_deg: [0.0, 89.0],
};

/// A design-space file or value that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum DesignSpaceError {
    /// Reading the file failed.
    #[error("{path}: cannot read bounds file: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// Not valid TOML for a design space (unknown variable, missing one, wrong type).
    #[error("{path}: {message}")]
    Parse {
        /// The file.
        path: String,
        /// The parser's message naming the key.
        message: String,
    },
    /// A bound pair that is not finite or has lower > upper.
    #[error(
        "{path}: `{variable}` = [{lo}, {hi}]: bounds must be finite with lower <= upper (allowed {allowed})"
    )]
    Bound {
        /// The file.
        path: String,
        /// The variable.
        variable: &'static str,
        /// Lower bound.
        lo: f64,
        /// Upper bound.
        hi: f64,
        /// The physically meaningful range.
        allowed: &'static str,
    },
}

impl DesignSpace {
    /// Bounds in [`VARIABLES`] order.
    pub fn bounds(&self) -> [[f64; 2]; 5] {
        [
            self.track_width_mm,
            self.track_length_mm,
            self.grouser_height_mm,
            self.grouser_spacing_mm,
            self.v_angle_deg,
        ]
    }

    /// Reads and validates a bounds file.
    pub fn load(path: &Path) -> Result<Self, DesignSpaceError> {
        let p = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| DesignSpaceError::Io {
            path: p.clone(),
            source,
        })?;
        Self::parse(&text, &p)
    }

    /// Parses and validates bounds from TOML text; `origin` names it in errors.
    pub fn parse(text: &str, origin: &str) -> Result<Self, DesignSpaceError> {
        let space: DesignSpace = toml::from_str(text).map_err(|e| DesignSpaceError::Parse {
            path: origin.to_string(),
            message: e.to_string(),
        })?;
        space.validate(origin)?;
        Ok(space)
    }

    /// Checks each pair is finite, ordered and within the physically meaningful range.
    pub fn validate(&self, origin: &str) -> Result<(), DesignSpaceError> {
        const ALLOWED: [(&str, f64, f64); 5] = [
            ("1 ..= 5000 mm", 1.0, 5000.0),
            ("1 ..= 20000 mm", 1.0, 20000.0),
            ("0 ..= 500 mm", 0.0, 500.0),
            ("1 ..= 2000 mm", 1.0, 2000.0),
            ("0 ..= 89 deg", 0.0, 89.0),
        ];
        for ((variable, [lo, hi]), (allowed, min, max)) in
            VARIABLES.into_iter().zip(self.bounds()).zip(ALLOWED)
        {
            if !(lo >= min && hi <= max && lo <= hi) {
                return Err(DesignSpaceError::Bound {
                    path: origin.to_string(),
                    variable,
                    lo,
                    hi,
                    allowed,
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table4_is_valid_and_bad_bounds_are_named() {
        TABLE4.validate("table4").unwrap();
        let text = toml::to_string(&TABLE4).unwrap();
        assert_eq!(DesignSpace::parse(&text, "t.toml").unwrap(), TABLE4);
        let swapped = text.replace(
            "grouser_spacing_mm = [50.0, 150.0]",
            "grouser_spacing_mm = [150.0, 50.0]",
        );
        let e = DesignSpace::parse(&swapped, "t.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("t.toml") && e.contains("`grouser_spacing_mm` = [150, 50]"),
            "{e}"
        );
        let nan = text.replace("v_angle_deg = [0.0, 89.0]", "v_angle_deg = [nan, 89.0]");
        let e = DesignSpace::parse(&nan, "t.toml").unwrap_err().to_string();
        assert!(e.contains("`v_angle_deg` = [NaN, 89]"), "{e}");
        let unknown = format!("{text}track_colour_mm = [1.0, 2.0]\n");
        let e = DesignSpace::parse(&unknown, "t.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("unknown field `track_colour_mm`"), "{e}");
    }
}
