//! The drained triaxial compression test (ASTM D7181; Bishop & Henkel, *The measurement of soil
//! properties in the triaxial test*, 1962) as DEM practice runs it with rigid servo walls (a
//! cuboidal sample: Cundall & Strack 1979; Thornton, Géotechnique 50 (2000) 43): a square prism
//! of sand on a fixed floor, under a top platen and between four side walls. The walls and the
//! platen are servo-held at the confining pressure σ3 until the sample is isotropically
//! consolidated; then the platen moves down at a constant speed while the side walls keep σ3.
//! The record is the deviator stress q = σ1 − σ3 and the volumetric strain against the axial
//! strain, the paper's Figure 9 (its calibration test at 100, 200 and 300 kPa).
//!
//! All walls are frictionless, standing in for the membrane (which carries no shear) and
//! lubricated end platens (which keep the sample uniform; Rowe & Barden 1964). The floor is the
//! filled bin's, so gravity stays on: σ1 is the mean of the platen's and the floor's reactions,
//! which takes out the sample's own weight to first order (ρgH/2 ≈ 3 kPa in a 0.33 m sample).
//!
//! What it shows on Table 1's sand: the grains are soft (G = 11.5 MPa, EDEM's calibrated value),
//! so at 100–300 kPa the sample's strain is mostly the grains' Hertzian compression. Its
//! stiffness is the effective-medium one of Hertz–Mindlin spheres (Walton, J. Mech. Phys. Solids
//! 35 (1987) 213; Mavko, Mukerji & Dvorkin, *The rock physics handbook*, §5.4: E of a few MPa,
//! growing as σ3^(1/3) at fixed fabric, faster as contacts are added; Makse et al., Phys. Rev.
//! Lett. 83 (1999) 5070), against tens of MPa for real sand, so the strength peak comes late
//! (beyond 10 % axial strain) or, at 300 kPa, after the test's 15 %.

use serde::Serialize;

use super::bin::{BinSpec, SoilBed, highest_top};
use crate::dem::{DemWorld, Interaction, RigidBody, Shape, V3};
use crate::error::{ParamError, check_range};
use crate::fit::{self, MohrCoulombFit};

/// Speed of a wall's servo at a load error equal to the load, m/s: v = V·(F − σ3·A)/(σ3·A), as
/// the shear box's platen. Against a sample of stiffness E·A/L the load relaxes with time
/// constant σ3·L/(E·V): about 9 ms at 100 kPa on Table 1's sand (E ≈ 3 MPa, 0.26 m side), a
/// tenth of the consolidation and 1.5 % of the shearing.
const SERVO_SPEED_M_S: f64 = 1.0;
/// Largest inertial number I = ε̇·d·√(ρs/σ3) of the shearing, dimensionless: below 10⁻³ a
/// granular sample deforms quasi-statically, its stresses independent of the rate (GDR MiDi,
/// Eur. Phys. J. E 14 (2004) 341; da Cruz et al., Phys. Rev. E 72 (2005) 021309).
const INERTIAL_NUMBER: f64 = 1e-3;
/// Smallest sample side in largest grain diameters, dimensionless: ASTM D7181 asks for a
/// diameter of at least six largest grains; ten keeps the wall layers a small part.
const SIDE_PER_LARGEST_DIAMETER: f64 = 10.0;

/// A triaxial sample and its test, SI units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Triaxial {
    /// Side of the square cross-section as filled, m.
    pub side_m: f64,
    /// Height of the struck-off sample, m (ASTM D7181: 2 to 2.5 sides).
    pub height_m: f64,
    /// Isotropic consolidation under σ3 before shearing, s.
    pub consolidate_s: f64,
    /// Axial strain rate of the shearing (platen speed over the consolidated height), 1/s.
    pub strain_rate_per_s: f64,
    /// Axial strain at the end of the test, dimensionless.
    pub axial_strain_end: f64,
    /// Sampling interval (each sample is the mean over it), s.
    pub sample_s: f64,
}

impl Triaxial {
    /// The sample for grains of mean radius `radius_m` (±10 %) confined to at least
    /// `min_confining_pa`: a side of the larger of 0.1 m and ten largest grains, twice as
    /// tall, consolidated 0.1 s and sheared to 15 % axial strain (a real dense sand peaks by
    /// 2–6 %; the soft Table 1 grains need more, see the module) at the rate whose inertial number at the
    /// lowest confinement is [`INERTIAL_NUMBER`], with Table 1's solid density.
    pub fn for_grains(radius_m: f64, min_confining_pa: f64) -> Result<Self, ParamError> {
        let o = "triaxial test";
        check_range(o, "radius_m", radius_m, 1e-4, 0.1, "m")?;
        check_range(o, "min_confining_pa", min_confining_pa, 1e3, 1e7, "Pa")?;
        let largest = 2.0 * 1.1 * radius_m;
        let side = (SIDE_PER_LARGEST_DIAMETER * largest).max(0.1);
        let solid_density = crate::dem::Material::TABLE1_SAND.density_kg_m3;
        let rate = INERTIAL_NUMBER / (2.0 * radius_m * (solid_density / min_confining_pa).sqrt());
        let spec = Self {
            side_m: side,
            height_m: 2.0 * side,
            consolidate_s: 0.1,
            strain_rate_per_s: rate,
            axial_strain_end: 0.15,
            sample_s: 2.5e-3,
        };
        spec.validate()?;
        Ok(spec)
    }

    /// Checks every field; the error names it and its allowed range.
    pub fn validate(&self) -> Result<(), ParamError> {
        let o = "triaxial test";
        check_range(o, "side_m", self.side_m, 0.02, 5.0, "m")?;
        check_range(o, "height_m", self.height_m, 0.02, 10.0, "m")?;
        check_range(o, "consolidate_s", self.consolidate_s, 0.0, 100.0, "s")?;
        check_range(
            o,
            "strain_rate_per_s",
            self.strain_rate_per_s,
            1e-4,
            10.0,
            "1/s",
        )?;
        check_range(o, "axial_strain_end", self.axial_strain_end, 1e-3, 0.5, "")?;
        check_range(o, "sample_s", self.sample_s, 1e-5, 1.0, "s")?;
        Ok(())
    }

    /// The bin the sample is filled as: its inside, particles of mean radius `radius_m`.
    pub fn bin(&self, radius_m: f64, seed: u64) -> BinSpec {
        BinSpec::settled(self.side_m, self.side_m, self.height_m, radius_m, seed)
    }
}

/// One triaxial test's record, SI units (compression and contraction positive).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TriaxialCurve {
    /// Confining pressure applied, Pa.
    pub confining_pa: f64,
    /// Mean stress on the side walls at the end of consolidation, Pa.
    pub consolidated_pa: f64,
    /// Volumetric strain of the consolidation, 1 − V/V_filled (V_filled: the bin's cross-section
    /// times the highest grain top).
    pub consolidation_volumetric_strain: f64,
    /// Axial strain at the end of each sample: platen travel over the consolidated height.
    pub axial_strain: Vec<f64>,
    /// Deviator stress σ1 − σ3 (both measured), mean over each sample, Pa.
    pub deviator_pa: Vec<f64>,
    /// Confining stress σ3 measured on the side walls, mean over each sample, Pa.
    pub lateral_pa: Vec<f64>,
    /// Volumetric strain 1 − V/V0 from the consolidated volume (dilation negative).
    pub volumetric_strain: Vec<f64>,
    /// Largest deviator stress, Pa.
    pub peak_deviator_pa: f64,
    /// Axial strain at the peak.
    pub peak_axial_strain: f64,
    /// True when the peak lies before the last tenth of the strain range: a peak at the end
    /// is a lower bound of the strength, not the peak.
    pub peak_reached: bool,
    /// Largest σ1/σ3 over the test, dimensionless.
    pub peak_ratio: f64,
    /// Friction angle of the peak, asin((σ1 − σ3)/(σ1 + σ3)) at the largest σ1/σ3 (c = 0), deg.
    pub peak_friction_angle_deg: f64,
    /// The same over the last quarter of the strain (mean σ1/σ3): the critical state, deg.
    pub residual_friction_angle_deg: f64,
}

/// Mobilised friction angle of the principal stress ratio σ1/σ3 (c = 0), deg.
fn friction_angle_deg(ratio: f64) -> f64 {
    ((ratio - 1.0) / (ratio + 1.0)).asin().to_degrees()
}

impl TriaxialCurve {
    /// The curve of samples (ε_a, q Pa, σ3 Pa, ε_v) at confinement `confining_pa`, consolidated
    /// to `consolidated` (σ3 reached, Pa; volumetric strain).
    pub fn from_samples(
        confining_pa: f64,
        consolidated: (f64, f64),
        samples: &[[f64; 4]],
    ) -> Result<Self, ParamError> {
        if samples.is_empty() {
            return Err(ParamError {
                owner: "triaxial test".into(),
                field: "samples",
                value: 0.0,
                allowed: ">= 1 sample".into(),
            });
        }
        let ratio = |s: &[f64; 4]| (s[1] + s[2]) / s[2];
        let peak = samples
            .iter()
            .max_by(|a, b| a[1].total_cmp(&b[1]))
            .copied()
            .unwrap_or_default();
        let peak_ratio = samples.iter().map(ratio).fold(f64::NEG_INFINITY, f64::max);
        let tail = &samples[samples.len() * 3 / 4..];
        let residual = tail.iter().map(ratio).sum::<f64>() / tail.len() as f64;
        let end = samples[samples.len() - 1][0];
        Ok(Self {
            confining_pa,
            consolidated_pa: consolidated.0,
            consolidation_volumetric_strain: consolidated.1,
            axial_strain: samples.iter().map(|s| s[0]).collect(),
            deviator_pa: samples.iter().map(|s| s[1]).collect(),
            lateral_pa: samples.iter().map(|s| s[2]).collect(),
            volumetric_strain: samples.iter().map(|s| s[3]).collect(),
            peak_deviator_pa: peak[1],
            peak_axial_strain: peak[0],
            peak_reached: peak[0] < 0.9 * end,
            peak_ratio,
            peak_friction_angle_deg: friction_angle_deg(peak_ratio),
            residual_friction_angle_deg: friction_angle_deg(residual),
        })
    }
}

/// The Mohr–Coulomb envelope of a set of triaxial tests.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Envelope {
    /// c and φ through the peaks (rms in (σ1 − σ3)/2, Pa).
    pub fit: MohrCoulombFit,
    /// True when some test ended before its peak: the envelope is then a lower bound.
    pub lower_bound: bool,
}

/// The Mohr–Coulomb envelope of triaxial peaks: each test's peak circle as (s, t) =
/// ((σ1 + σ3)/2, (σ1 − σ3)/2), the line t = c·cos φ + s·sin φ fitted by [`fit::mohr_coulomb`]
/// (c ≥ 0) and turned back into c and φ (Wood, *Soil behaviour and critical state soil
/// mechanics*, 1990, §4.2).
pub fn envelope(curves: &[TriaxialCurve]) -> Result<Envelope, ParamError> {
    let points: Vec<(f64, f64)> = curves
        .iter()
        .map(|c| {
            let k = c
                .deviator_pa
                .iter()
                .position(|&q| q == c.peak_deviator_pa)
                .unwrap_or(0);
            let s3 = c.lateral_pa[k];
            let s1 = s3 + c.peak_deviator_pa;
            (0.5 * (s1 + s3), 0.5 * (s1 - s3))
        })
        .collect();
    let line = fit::mohr_coulomb(&points)?;
    let sin_phi = line.friction_angle_rad.tan();
    if !(0.0..1.0).contains(&sin_phi) {
        return Err(ParamError {
            owner: "triaxial envelope".into(),
            field: "slope of t against s",
            value: sin_phi,
            allowed: "0 ..< 1 (sin φ)".into(),
        });
    }
    let phi = sin_phi.asin();
    Ok(Envelope {
        fit: MohrCoulombFit {
            cohesion_pa: line.cohesion_pa / phi.cos(),
            friction_angle_rad: phi,
            ..line
        },
        lower_bound: curves.iter().any(|c| !c.peak_reached),
    })
}

/// The walls of the sample: the side walls (−x, +x, −y, +y) and the platen, each a plane body
/// of its own; the floor stays the bin's body 0 without its sides.
struct Cell {
    sides: [usize; 4],
    platen: usize,
}

/// Outward normal axis and sign of each side wall.
const SIDES: [(usize, f64); 4] = [(0, -1.0), (0, 1.0), (1, -1.0), (1, 1.0)];

fn axis(v: V3, k: usize) -> f64 {
    [v.x, v.y, v.z][k]
}

/// Area of a side wall normal to axis `k` of a sample of `size` (x, y, z lengths), m².
fn wall_area(k: usize, [lx, ly, h]: [f64; 3]) -> f64 {
    if k == 0 { ly * h } else { lx * h }
}

fn unit(k: usize, sign: f64) -> V3 {
    let mut a = [0.0; 3];
    a[k] = sign;
    V3::new(a[0], a[1], a[2])
}

impl Cell {
    /// Replaces the filled bin's walls by the frictionless cell.
    fn build(world: &mut DemWorld, spec: &Triaxial) -> Result<Self, ParamError> {
        let smooth = Interaction {
            static_friction: 0.0,
            rolling_friction: 0.0,
            ..world.params().interaction
        };
        let law = world.surface_law(Some(&world.params().material), &smooth)?;
        let plane = |normal: V3| Shape::Plane {
            point: V3::ZERO,
            normal,
        };
        world.bodies[0] = RigidBody::new(V3::ZERO, vec![plane(V3::new(0.0, 0.0, 1.0))], law);
        let s = spec.side_m;
        let sides = SIDES.map(|(k, sign)| {
            let at = if sign < 0.0 { 0.0 } else { s };
            let mut p = [0.5 * s, 0.5 * s, 0.0];
            p[k] = at;
            world.add_body(RigidBody::new(
                V3::new(p[0], p[1], p[2]),
                vec![plane(unit(k, -sign))],
                law,
            ))
        });
        let top = highest_top(world);
        let platen = world.add_body(RigidBody::new(
            V3::new(0.5 * s, 0.5 * s, top),
            vec![plane(V3::new(0.0, 0.0, -1.0))],
            law,
        ));
        Ok(Self { sides, platen })
    }

    /// Lengths of the sample along x, y and z, m.
    fn size(&self, world: &DemWorld) -> [f64; 3] {
        let p = |b: usize| world.bodies[b].position;
        [
            p(self.sides[1]).x - p(self.sides[0]).x,
            p(self.sides[3]).y - p(self.sides[2]).y,
            p(self.platen).z,
        ]
    }

    /// Mean normal stress on the side walls, Pa.
    fn lateral_pa(&self, world: &DemWorld) -> f64 {
        let size = self.size(world);
        SIDES
            .iter()
            .zip(self.sides)
            .map(|(&(k, sign), b)| sign * axis(world.bodies[b].force, k) / wall_area(k, size))
            .sum::<f64>()
            / 4.0
    }

    /// Axial stress: mean of the platen's and the floor's reactions over the cross-section, Pa.
    fn axial_pa(&self, world: &DemWorld) -> f64 {
        let [lx, ly, _] = self.size(world);
        0.5 * (world.bodies[self.platen].force.z - world.bodies[0].force.z) / (lx * ly)
    }

    /// Sets each side wall's servo velocity for `sigma3` and, with `platen_speed` `None`, the
    /// platen's too (isotropic), else drives the platen down at that speed; then moves them.
    fn servo(&self, world: &mut DemWorld, sigma3: f64, platen_speed: Option<f64>) {
        let size = self.size(world);
        let dt = world.dt();
        for (&(k, sign), b) in SIDES.iter().zip(self.sides) {
            let target = sigma3 * wall_area(k, size);
            let body = &mut world.bodies[b];
            let pushed = sign * axis(body.force, k);
            body.velocity = unit(k, sign) * (SERVO_SPEED_M_S * (pushed - target) / target);
            body.position += body.velocity * dt;
        }
        let body = &mut world.bodies[self.platen];
        let vz = match platen_speed {
            Some(v) => -v,
            None => {
                let target = sigma3 * size[0] * size[1];
                SERVO_SPEED_M_S * (body.force.z - target) / target
            }
        };
        body.velocity = V3::new(0.0, 0.0, vz);
        body.position += body.velocity * dt;
    }
}

/// Compresses a copy of `bed` (filled as [`Triaxial::bin`]) at confining pressure
/// `confining_pa`: isotropic consolidation for `consolidate_s`, then the platen down at
/// `strain_rate_per_s` × the consolidated height to `axial_strain_end`, the side walls held
/// at σ3 throughout.
pub fn compress(
    bed: &SoilBed,
    spec: &Triaxial,
    confining_pa: f64,
) -> Result<TriaxialCurve, ParamError> {
    spec.validate()?;
    let o = "triaxial test";
    check_range(o, "confining_pa", confining_pa, 1e3, 1e7, "Pa")?;
    for (field, v) in [
        ("bin length", bed.spec.length_m),
        ("bin width", bed.spec.width_m),
    ] {
        check_range(o, field, v, spec.side_m, spec.side_m, "m (the sample side)")?;
    }
    let mut world = bed.world.clone();
    let cell = Cell::build(&mut world, spec)?;
    let filled = cell.size(&world).iter().product::<f64>();
    let dt = world.dt();
    for _ in 0..(spec.consolidate_s / dt).ceil() as usize {
        world.step();
        cell.servo(&mut world, confining_pa, None);
    }
    let [lx, ly, h0] = cell.size(&world);
    let v0 = lx * ly * h0;
    let consolidated = (cell.lateral_pa(&world), 1.0 - v0 / filled);
    let speed = spec.strain_rate_per_s * h0;
    let per_sample = ((spec.sample_s / dt).round() as usize).max(1);
    let samples =
        (spec.axial_strain_end / spec.strain_rate_per_s / (per_sample as f64 * dt)).ceil() as usize;
    let mut points = Vec::with_capacity(samples);
    for _ in 0..samples {
        let (mut s1, mut s3) = (0.0, 0.0);
        for _ in 0..per_sample {
            world.step();
            s1 += cell.axial_pa(&world);
            s3 += cell.lateral_pa(&world);
            cell.servo(&mut world, confining_pa, Some(speed));
        }
        let k = per_sample as f64;
        let [lx, ly, h] = cell.size(&world);
        points.push([1.0 - h / h0, (s1 - s3) / k, s3 / k, 1.0 - lx * ly * h / v0]);
    }
    TriaxialCurve::from_samples(confining_pa, consolidated, &points)
}
