//! The rigid belt of the DEM patch: a track's ground run as a plate with grousers below it.

use serde::Serialize;

use super::grouser::{check_grouser, push_grouser};
use crate::dem::{Rot3, Shape, V3};
use crate::error::{ParamError, check_range};

/// The belt's ground run, SI units, in the module frame (x forward, z up; origin on the
/// belt's outer surface at the middle of the ground run).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BeltSpec {
    /// Ground-run length L, m.
    pub length_m: f64,
    /// Belt width b, m.
    pub width_m: f64,
    /// Grouser height h below the belt surface, m (0: a smooth belt).
    pub grouser_height_m: f64,
    /// Grouser spacing (pitch) along the belt, m.
    pub grouser_spacing_m: f64,
    /// Grouser thickness along the belt, m (the grouser base d).
    pub grouser_thickness_m: f64,
    /// V-angle α of each rib from the transverse direction, rad (0: straight).
    pub v_angle_rad: f64,
    /// Plate thickness above the belt surface, m (thick enough that no particle rides over it).
    pub plate_thickness_m: f64,
}

impl BeltSpec {
    /// Checks every field; the error names it and its allowed range.
    pub fn validate(&self) -> Result<(), ParamError> {
        let o = "DEM patch belt";
        check_range(o, "length_m", self.length_m, 0.01, 20.0, "m")?;
        check_range(o, "width_m", self.width_m, 0.01, 5.0, "m")?;
        check_range(
            o,
            "grouser_spacing_m",
            self.grouser_spacing_m,
            1e-3,
            self.length_m,
            "m (at most the ground run)",
        )?;
        check_grouser(
            o,
            self.grouser_height_m,
            self.v_angle_rad,
            self.grouser_thickness_m,
            (self.grouser_spacing_m, "m (at most the spacing)"),
        )?;
        check_range(
            o,
            "plate_thickness_m",
            self.plate_thickness_m,
            1e-3,
            1.0,
            "m",
        )?;
        Ok(())
    }

    /// The plate: a box on top of the ground run, in the module frame.
    pub fn plate(&self) -> Shape {
        Shape::Box {
            center: V3::new(0.0, 0.0, 0.5 * self.plate_thickness_m),
            rot: Rot3::IDENTITY,
            half: V3::new(
                0.5 * self.length_m,
                0.5 * self.width_m,
                0.5 * self.plate_thickness_m,
            ),
        }
    }

    /// The grouser boxes in the module frame, advanced `phase_m` m backward along the ground
    /// run. The ribs of a V open towards −x, the way the grousers move through the soil when
    /// the track slips (the shoe test's V opens along its drag).
    pub fn grousers(&self, phase_m: f64) -> Vec<Shape> {
        let (l, b, h, t) = (
            self.length_m,
            self.width_m,
            self.grouser_height_m,
            self.grouser_thickness_m,
        );
        let mut shapes = Vec::new();
        if h <= 0.0 {
            return shapes;
        }
        let s = self.grouser_spacing_m;
        let a = self.v_angle_rad;
        // The V's along-belt extent: its rib centres sit at the grouser's x.
        let frac = phase_m.rem_euclid(s);
        let mut x = 0.5 * l - frac;
        while x >= -0.5 * l {
            // The patch's V points the other way along x from the drag-test shoe's.
            push_grouser(&mut shapes, x, b, h, t, -a);
            x -= s;
        }
        shapes
    }
}
