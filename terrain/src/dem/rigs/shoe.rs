//! The track shoe of the single-shoe drag test: plate and grousers (paper §3.3, Table 2).

use serde::Serialize;

use super::grouser::{check_grouser, push_grouser};
use crate::dem::{Face, Rot3, Shape, V3};
use crate::error::{ParamError, check_range};

/// Grouser thickness of the Table 2 shoes, m (also the grouser base d of the analytic model).
pub const GROUSER_THICKNESS_M: f64 = 0.01;

/// Where on a dragged shoe a contact force acts (the shoe moves along +x).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShoePart {
    /// The front faces of the leading grouser and the plate's front edge: the sand pushed
    /// ahead into the free surface.
    Leading,
    /// The front faces of the grousers behind it: the sand held between the grousers pushing
    /// on them as it shears on the tip plane.
    InnerFronts,
    /// The rear faces of the plate and grousers.
    Rears,
    /// The plate's underside (between and beyond the grousers).
    PlateUnderside,
    /// The grouser tips (their undersides).
    Tips,
    /// The side faces of the plate and grousers.
    Flanks,
    /// The top of the plate (sand spilled over it).
    Top,
}

/// A track shoe with one or more straight or V-shaped grousers, SI units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ShoeSpec {
    /// Shoe width b (across the drag direction), m.
    pub width_m: f64,
    /// Grouser spacing l, m: the shoe pitch, and the plate length of a one-grouser shoe.
    pub spacing_m: f64,
    /// Grousers on the plate, `spacing_m` apart and centred on it (1: the one-pitch shoe of
    /// the paper's eqs 8–18; L/l: a plate of length L, the grousers of its eq. 22).
    pub grousers: usize,
    /// Grouser height h below the plate, m.
    pub grouser_height_m: f64,
    /// V-shaped angle α of each rib from the transverse direction, rad (0 = straight).
    pub v_angle_rad: f64,
    /// Grouser thickness along the drag, m.
    pub grouser_thickness_m: f64,
    /// Plate thickness, m.
    pub plate_thickness_m: f64,
    /// Vertical load W (the dead weight), N.
    pub load_n: f64,
}

impl ShoeSpec {
    /// A Table 2 shoe from the paper's units (mm, degrees, N) with one grouser and 10 mm
    /// plate and grouser thickness (the paper gives neither), validated.
    pub fn from_mm_deg(
        width_mm: f64,
        grouser_height_mm: f64,
        spacing_mm: f64,
        v_angle_deg: f64,
        load_n: f64,
    ) -> Result<Self, ParamError> {
        let shoe = Self {
            width_m: width_mm * 1e-3,
            spacing_m: spacing_mm * 1e-3,
            grousers: 1,
            grouser_height_m: grouser_height_mm * 1e-3,
            v_angle_rad: v_angle_deg.to_radians(),
            grouser_thickness_m: GROUSER_THICKNESS_M,
            plate_thickness_m: 0.01,
            load_n,
        };
        shoe.validate()?;
        Ok(shoe)
    }

    /// The same shoe with `grousers` grousers `spacing_m` apart (a plate `grousers`·l long),
    /// validated.
    pub fn with_grousers(self, grousers: usize) -> Result<Self, ParamError> {
        let shoe = Self { grousers, ..self };
        shoe.validate()?;
        Ok(shoe)
    }

    /// Checks every field; the error names it and its allowed range.
    pub fn validate(&self) -> Result<(), ParamError> {
        let o = "track shoe";
        check_range(o, "width_m", self.width_m, 1e-3, 5.0, "m")?;
        check_range(o, "spacing_m", self.spacing_m, 1e-3, 2.0, "m")?;
        check_range(o, "grousers", self.grousers as f64, 1.0, 100.0, "")?;
        check_grouser(
            o,
            self.grouser_height_m,
            self.v_angle_rad,
            self.grouser_thickness_m,
            (0.2, "m"),
        )?;
        check_range(
            o,
            "plate_thickness_m",
            self.plate_thickness_m,
            1e-4,
            0.2,
            "m",
        )?;
        check_range(o, "load_n", self.load_n, 0.0, 1e6, "N")?;
        Ok(())
    }

    /// Plate length along the drag, m: n pitches, or longer when a wide V reaches beyond
    /// them (the ribs span (b/2)·tan α along the drag, more than a 90 mm pitch above ~33° on
    /// a 280 mm shoe); the plate always carries every grouser whole.
    pub fn plate_length(&self) -> f64 {
        let n = self.grousers as f64;
        (n * self.spacing_m).max(
            (n - 1.0) * self.spacing_m
                + 0.5 * self.width_m * self.v_angle_rad.tan()
                + self.grouser_thickness_m,
        )
    }

    /// The part of the shoe that face `face` of its shape `shape` (an index into
    /// [`Self::shapes`]) belongs to, for splitting the drag by where it acts.
    pub fn part(&self, shape: usize, face: Face) -> ShoePart {
        match face {
            Face::NegX => ShoePart::Rears,
            Face::NegY | Face::PosY => ShoePart::Flanks,
            Face::NegZ if shape == 0 => ShoePart::PlateUnderside,
            Face::NegZ => ShoePart::Tips,
            Face::PosZ => ShoePart::Top,
            Face::PosX => {
                // Shape 0 is the plate (its front edge leads); then each grouser's boxes in
                // order of x, the last grouser leading.
                let per = if self.v_angle_rad == 0.0 { 1 } else { 2 };
                if shape == 0 || (shape - 1) / per + 1 == self.grousers {
                    ShoePart::Leading
                } else {
                    ShoePart::InnerFronts
                }
            }
        }
    }

    /// The shoe's boxes in its frame: origin at the plate's bottom centre, x along the drag,
    /// z up. A V's two ribs meet on the centre line and open towards +x, the drag
    /// direction, so the soil they sweep is enclosed (paper §2.1, Fig. 3).
    pub fn shapes(&self) -> Vec<Shape> {
        let (b, h, t) = (
            self.width_m,
            self.grouser_height_m,
            self.grouser_thickness_m,
        );
        let mut shapes = vec![Shape::Box {
            center: V3::new(0.0, 0.0, 0.5 * self.plate_thickness_m),
            rot: Rot3::IDENTITY,
            half: V3::new(
                0.5 * self.plate_length(),
                0.5 * b,
                0.5 * self.plate_thickness_m,
            ),
        }];
        if h == 0.0 {
            return shapes;
        }
        let a = self.v_angle_rad;
        for k in 0..self.grousers {
            // Grouser k's centre along the drag, the row centred on the plate.
            let x = (k as f64 - 0.5 * (self.grousers as f64 - 1.0)) * self.spacing_m;
            push_grouser(&mut shapes, x, b, h, t, a);
        }
        shapes
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The leading grouser is the last one in x (the drag goes along +x): one box when straight,
    /// two ribs when V-shaped; the plate's own front edge leads too.
    #[test]
    fn the_front_of_the_last_grouser_leads() {
        for v in [0.0, 45.0] {
            let shoe = ShoeSpec::from_mm_deg(280.0, 15.0, 100.0, v, 1000.0)
                .and_then(|s| s.with_grousers(3))
                .unwrap();
            let shapes = shoe.shapes().len();
            let leading: Vec<usize> = (0..shapes)
                .filter(|&k| shoe.part(k, Face::PosX) == ShoePart::Leading)
                .collect();
            let per = shapes / 3;
            let expect: Vec<usize> = std::iter::once(0).chain(shapes - per..shapes).collect();
            assert_eq!(leading, expect, "V {v}°");
            assert_eq!(shoe.part(1, Face::PosX), ShoePart::InnerFronts);
            assert_eq!(shoe.part(shapes - 1, Face::NegX), ShoePart::Rears);
            assert_eq!(shoe.part(0, Face::NegZ), ShoePart::PlateUnderside);
            assert_eq!(shoe.part(1, Face::NegZ), ShoePart::Tips);
            assert_eq!(shoe.part(2, Face::PosY), ShoePart::Flanks);
        }
    }
}
