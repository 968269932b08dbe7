//! The paper's track designs (Tables 4–6), in the paper's units.

use serde::Serialize;
use terrain::{ParamError, TrackGeometry};

/// Weight carried by each of the four tracks, N (paper §3.2 of DESIGN: 40 kN vehicle, Table 6).
pub const TRACK_WEIGHT_N: f64 = 10_000.0;

/// A track design in millimetres and degrees, as the paper tabulates it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TrackDesign {
    /// Short name (`pre`, `mid`, `post`).
    pub name: &'static str,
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
}

/// Original track: Table 4 initial values.
pub const PRE: TrackDesign = TrackDesign {
    name: "pre",
    width_mm: 280.0,
    length_mm: 630.0,
    grouser_height_mm: 15.0,
    grouser_spacing_mm: 75.0,
    v_angle_deg: 45.0,
};

/// Optimised track: Table 5 optimisation results (unrounded, as the optimiser returned them).
pub const POST: TrackDesign = TrackDesign {
    name: "post",
    width_mm: 340.0,
    length_mm: 870.0,
    grouser_height_mm: 3.864,
    grouser_spacing_mm: 113.611,
    v_angle_deg: 16.52,
};

/// Post track length and width with the pre grousers (Table 6 "grouser optimisation only").
pub const MID: TrackDesign = TrackDesign {
    name: "mid",
    width_mm: POST.width_mm,
    length_mm: POST.length_mm,
    grouser_height_mm: PRE.grouser_height_mm,
    grouser_spacing_mm: PRE.grouser_spacing_mm,
    v_angle_deg: PRE.v_angle_deg,
};

/// The three designs of Table 6.
pub const TABLE6: [TrackDesign; 3] = [PRE, MID, POST];

impl TrackDesign {
    /// A design by name (`pre`, `mid`, `post`).
    pub fn by_name(name: &str) -> Option<TrackDesign> {
        TABLE6.into_iter().find(|d| d.name == name)
    }

    /// The validated SI geometry, with grouser base length `grouser_base_m` (not in the paper).
    pub fn geometry(&self, grouser_base_m: f64) -> Result<TrackGeometry, ParamError> {
        TrackGeometry::from_mm_deg(
            self.width_mm,
            self.length_mm,
            self.grouser_height_mm,
            self.grouser_spacing_mm,
            self.v_angle_deg,
            grouser_base_m * 1e3,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mid_has_post_track_and_pre_grousers() {
        let m = TrackDesign::by_name("mid").unwrap();
        assert_eq!((m.width_mm, m.length_mm), (340.0, 870.0));
        assert_eq!(
            (m.grouser_height_mm, m.grouser_spacing_mm, m.v_angle_deg),
            (15.0, 75.0, 45.0)
        );
        assert!(TrackDesign::by_name("other").is_none());
    }

    #[test]
    fn geometry_is_si() {
        let g = PRE.geometry(0.02).unwrap();
        assert!((g.width_m - 0.28).abs() < 1e-12 && (g.grouser.height_m - 0.015).abs() < 1e-12);
        assert!((g.grouser.v_angle_rad - 45f64.to_radians()).abs() < 1e-12);
        assert!(PRE.geometry(-0.01).is_err());
    }
}
