//! The rigid belt of the DEM patch: a track's ground run between two idlers, and the
//! grousers that travel round the belt's loop.
//!
//! Module frame: x forward, z up, origin on the belt's outer surface at the middle of the
//! ground run. The belt runs round a loop: the ground run (z = 0, from x = L/2 back to
//! −L/2), the rear idler (radius R, axis at (−L/2, 0, R)), the top run (z = 2R, forward) and
//! the front idler (axis at (L/2, 0, R)), so its front meets the sand along the idler's arc
//! rather than with a vertical face, as a real track's front idler does (Wong, *Theory of
//! Ground Vehicles*, §2.1: a sunk track's front is the idler arc that compacts and
//! bulldozes the soil ahead). The grousers stay on the belt the whole way round: none
//! appears in or vanishes from the sand.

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
    /// Plate thickness above the belt surface, m (the module is at least the idler diameter
    /// tall: see [`BeltLoop`]).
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
}

/// Which stretch of the loop a point is on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stretch {
    /// The ground run or the top run: the belt translates there.
    Run,
    /// Round an idler whose axis passes through this module-frame point, m: the belt turns
    /// about it at u/R.
    Idler(V3),
}

/// A point of the belt's loop: where it is, how the belt is oriented there, which stretch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopPoint {
    /// The point on the belt's outer surface, m (module frame).
    pub origin: V3,
    /// Rotation from the ground run's frame to the belt's local frame there: local −z is
    /// the outward normal, local x the direction opposite to the belt's travel.
    pub rotation: Rot3,
    /// Its stretch.
    pub stretch: Stretch,
}

/// The belt on its loop round two idlers of radius R: the module's surfaces and its grousers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeltLoop {
    /// The belt.
    pub belt: BeltSpec,
    /// Idler radius R, m.
    pub idler_radius_m: f64,
}

impl BeltLoop {
    /// The belt `belt` round idlers of radius `idler_radius_m` (1 cm to 1 m), checked.
    pub fn new(belt: BeltSpec, idler_radius_m: f64) -> Result<Self, ParamError> {
        belt.validate()?;
        check_range(
            "DEM patch belt",
            "idler_radius_m",
            idler_radius_m,
            0.01,
            1.0,
            "m",
        )?;
        Ok(Self {
            belt,
            idler_radius_m,
        })
    }

    /// Loop length 2L + 2πR, m.
    pub fn length_m(&self) -> f64 {
        2.0 * self.belt.length_m + 2.0 * std::f64::consts::PI * self.idler_radius_m
    }

    /// Half the module's length over its idlers, L/2 + R: centre to either end, m.
    pub fn half_reach_m(&self) -> f64 {
        0.5 * self.belt.length_m + self.idler_radius_m
    }

    /// The idler axes' points in the module frame: front, rear, m.
    pub fn axes(&self) -> [V3; 2] {
        let (l, r) = (self.belt.length_m, self.idler_radius_m);
        [V3::new(0.5 * l, 0.0, r), V3::new(-0.5 * l, 0.0, r)]
    }

    /// The module between the idler axes: a box on top of the ground run, as tall as the
    /// idlers (at least the plate thickness), module frame.
    pub fn plate(&self) -> Shape {
        let b = &self.belt;
        let h = b.plate_thickness_m.max(2.0 * self.idler_radius_m);
        Shape::Box {
            center: V3::new(0.0, 0.0, 0.5 * h),
            rot: Rot3::IDENTITY,
            half: V3::new(0.5 * b.length_m, 0.5 * b.width_m, 0.5 * h),
        }
    }

    /// The front and rear idlers' outer halves, module frame.
    pub fn idlers(&self) -> [Shape; 2] {
        let [front, rear] = self.axes();
        let idler = |center: V3, facing: f64| Shape::Idler {
            center,
            radius: self.idler_radius_m,
            half_width: 0.5 * self.belt.width_m,
            facing,
        };
        [idler(front, 1.0), idler(rear, -1.0)]
    }

    /// The point at loop distance `s` m from the ground run's front end, counted in the
    /// belt's direction of travel (back along the ground run, up the rear idler, forward
    /// along the top run, down the front idler); `s` is taken modulo the loop length.
    pub fn point(&self, s: f64) -> LoopPoint {
        let (l, r) = (self.belt.length_m, self.idler_radius_m);
        let arc = std::f64::consts::PI * r;
        let s = s.rem_euclid(self.length_m());
        let [front, rear] = self.axes();
        if s < l {
            LoopPoint {
                origin: V3::new(0.5 * l - s, 0.0, 0.0),
                rotation: Rot3::IDENTITY,
                stretch: Stretch::Run,
            }
        } else if s < l + arc {
            // Angle θ from the rear idler's bottom; the outward normal (−sin θ, 0, −cos θ).
            let t = (s - l) / r;
            LoopPoint {
                origin: rear + V3::new(-r * t.sin(), 0.0, -r * t.cos()),
                rotation: Rot3::about_y(t),
                stretch: Stretch::Idler(rear),
            }
        } else if s < 2.0 * l + arc {
            LoopPoint {
                origin: V3::new(-0.5 * l + (s - l - arc), 0.0, 2.0 * r),
                rotation: Rot3::about_y(std::f64::consts::PI),
                stretch: Stretch::Run,
            }
        } else {
            // Angle θ from the front idler's bottom, falling from π to 0; the outward normal
            // (sin θ, 0, −cos θ).
            let t = std::f64::consts::PI - (s - 2.0 * l - arc) / r;
            LoopPoint {
                origin: front + V3::new(r * t.sin(), 0.0, -r * t.cos()),
                rotation: Rot3::about_y(-t),
                stretch: Stretch::Idler(front),
            }
        }
    }

    /// Grousers on the loop at the belt's spacing: floor(loop / spacing) of them (none on a
    /// smooth belt; a real track has a whole number of links, so one gap is longer, by less
    /// than one spacing).
    pub fn grouser_count(&self) -> usize {
        if self.belt.grouser_height_m <= 0.0 {
            return 0;
        }
        (self.length_m() / self.belt.grouser_spacing_m).floor() as usize
    }

    /// Grouser `k`'s boxes in the module frame with the belt advanced `phase_m` m round the
    /// loop, and the loop point it stands on. The ribs of a V open against the belt's travel
    /// (towards −x on the ground run), the way they move through the soil when the track slips.
    pub fn grouser(&self, k: usize, phase_m: f64) -> (Vec<Shape>, LoopPoint) {
        let b = &self.belt;
        let at = self.point(phase_m + k as f64 * b.grouser_spacing_m);
        let mut local = Vec::new();
        // The patch's V points the other way along x from the drag-test shoe's.
        push_grouser(
            &mut local,
            0.0,
            b.width_m,
            b.grouser_height_m,
            b.grouser_thickness_m,
            -b.v_angle_rad,
        );
        let shapes = local
            .into_iter()
            .map(|s| match s {
                Shape::Box { center, rot, half } => Shape::Box {
                    center: at.origin + at.rotation.apply(center),
                    rot: at.rotation.then(&rot),
                    half,
                },
                other => other,
            })
            .collect();
        (shapes, at)
    }
}
