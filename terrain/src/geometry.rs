//! Track and grouser geometry (paper Table 4 variables plus the grouser base length d).

use serde::Serialize;

use crate::error::{ParamError, check_range};

/// V-shaped grouser geometry (paper Fig. 3 and eqs 15–17, 22, 27).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GrouserGeometry {
    /// Grouser height h, m.
    pub height_m: f64,
    /// Grouser spacing l (the shoe pitch), m.
    pub spacing_m: f64,
    /// V-shaped angle α, rad; 0 is a straight (transverse) grouser.
    pub v_angle_rad: f64,
    /// Grouser base length d along the track, m (eqs 9 and 27; the paper gives no value).
    pub base_m: f64,
}

/// A track's ground-contact geometry with its grousers.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TrackGeometry {
    /// Track (shoe) width b, m.
    pub width_m: f64,
    /// Ground contact length L, m.
    pub length_m: f64,
    /// The grousers.
    pub grouser: GrouserGeometry,
}

/// Largest accepted V-angle, rad (89°): at 90° the oblique rib is parallel to travel and
/// eq 27's d/(l cos α) is infinite.
pub const MAX_V_ANGLE: f64 = 89.0 * std::f64::consts::PI / 180.0;

impl TrackGeometry {
    /// Validates each dimension; the error names the field and its allowed range.
    pub fn new(width_m: f64, length_m: f64, grouser: GrouserGeometry) -> Result<Self, ParamError> {
        let o = "track geometry";
        check_range(o, "width_m", width_m, 1e-3, 5.0, "m")?;
        check_range(o, "length_m", length_m, 1e-3, 20.0, "m")?;
        let g = &grouser;
        check_range(o, "grouser_height_m", g.height_m, 0.0, 0.5, "m")?;
        check_range(o, "grouser_spacing_m", g.spacing_m, 1e-3, 2.0, "m")?;
        check_range(o, "v_angle_rad", g.v_angle_rad, 0.0, MAX_V_ANGLE, "rad")?;
        check_range(
            o,
            "grouser_base_m",
            g.base_m,
            0.0,
            g.spacing_m,
            "m (at most the spacing)",
        )?;
        let geometry = Self {
            width_m,
            length_m,
            grouser,
        };
        check_range(
            o,
            "grouser_base_m / (grouser_spacing_m * cos v_angle)",
            geometry.grouser_tip_fraction(),
            0.0,
            1.0,
            "(the grouser tips cannot cover more than the whole track)",
        )?;
        Ok(geometry)
    }

    /// Built from the paper's units (mm and degrees), validated.
    pub fn from_mm_deg(
        width_mm: f64,
        length_mm: f64,
        height_mm: f64,
        spacing_mm: f64,
        v_angle_deg: f64,
        base_mm: f64,
    ) -> Result<Self, ParamError> {
        // Checked in the units given, so that errors name the keys and flags users write
        // (`width_mm`, `v_angle_deg`); the ranges are `new`'s.
        let o = "track geometry";
        check_range(o, "width_mm", width_mm, 1.0, 5000.0, "mm")?;
        check_range(o, "length_mm", length_mm, 1.0, 20_000.0, "mm")?;
        check_range(o, "grouser_height_mm", height_mm, 0.0, 500.0, "mm")?;
        check_range(o, "grouser_spacing_mm", spacing_mm, 1.0, 2000.0, "mm")?;
        check_range(
            o,
            "v_angle_deg",
            v_angle_deg,
            0.0,
            MAX_V_ANGLE.to_degrees().round(),
            "deg",
        )?;
        check_range(
            o,
            "grouser_base_mm",
            base_mm,
            0.0,
            spacing_mm,
            "mm (at most the spacing)",
        )?;
        Self::new(
            width_mm * 1e-3,
            length_mm * 1e-3,
            GrouserGeometry {
                height_m: height_mm * 1e-3,
                spacing_m: spacing_mm * 1e-3,
                v_angle_rad: v_angle_deg.to_radians(),
                base_m: base_mm * 1e-3,
            },
        )
    }

    /// The same track with other grousers (validated).
    pub fn with_grouser(&self, grouser: GrouserGeometry) -> Result<Self, ParamError> {
        Self::new(self.width_m, self.length_m, grouser)
    }

    /// A single track shoe of this track: contact length = one grouser pitch.
    pub fn shoe(&self) -> Self {
        Self {
            length_m: self.grouser.spacing_m,
            ..*self
        }
    }

    /// Fraction of the contact area under grouser tips, d/(l·cos α) (eq 27).
    pub fn grouser_tip_fraction(&self) -> f64 {
        let g = &self.grouser;
        g.base_m / (g.spacing_m * g.v_angle_rad.cos())
    }

    /// Contact area b·L, m².
    pub fn contact_area(&self) -> f64 {
        self.width_m * self.length_m
    }
}
