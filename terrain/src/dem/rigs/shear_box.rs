//! The direct shear box (Casagrande; ASTM D3080): a square box of sand split at mid-height,
//! a dead-loaded platen on top, the upper half driven sideways at constant speed while the
//! force it takes is recorded: the shear stress–displacement curve at one normal stress, and
//! from several of them the Mohr–Coulomb c and φ.
//!
//! The box walls are frictionless, so the whole platen load and the upper sand's weight
//! reach the shear plane (with rough walls part of it hangs on them); the platen is rough
//! (sand on sand), as the serrated platens of real boxes grip the sand.

use serde::Serialize;

use super::bin::{BinSpec, SoilBed, highest_top};
use crate::dem::{DemWorld, Interaction, RigidBody, Rot3, Shape, V3};
use crate::error::{ParamError, check_range};

/// Thickness of the box walls and the platen, m (rigid: only their faces touch sand).
const WALL_THICKNESS_M: f64 = 0.05;
/// Speed of the platen's servo at a load error equal to the load, m/s: the platen moves at
/// v = V·(F − W)/W, the servo-controlled wall of DEM practice (Cundall & Strack 1979; Itasca
/// PFC), relaxing the load in a few milliseconds without the bounce of a dead weight.
/// A stiff servo keeps the error small while the sand contracts under shear (at 0.5 m/s a
/// contraction of 0.03 m/s leaves 6 %), and the curve records the normal stress reached.
const SERVO_SPEED_M_S: f64 = 0.5;

/// A direct shear box and its test, SI units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ShearBox {
    /// Inside side of the square box, m.
    pub side_m: f64,
    /// Height of the struck-off sand, m; the shear plane is at half of it.
    pub height_m: f64,
    /// Settling under the normal load before shearing, s.
    pub consolidate_s: f64,
    /// Shearing speed of the upper half, m/s.
    pub speed_m_s: f64,
    /// Shear displacement at the end of the test, m.
    pub travel_m: f64,
    /// Sampling interval (each sample is the mean over it), s.
    pub sample_s: f64,
}

impl ShearBox {
    /// A 0.3 m box with 0.2 m of sand (ASTM D3080 asks for a side of at least 10 and a height
    /// of at least 6 largest grain diameters: met for grains up to 30 mm across, a mean radius
    /// of 13.6 mm with the ±10 % spread, scale 4.5 of Table 1's 3 mm; coarser, the box holds
    /// fewer grains across), consolidated 0.15 s and sheared at 0.1 m/s to 120 mm (40 % of the
    /// side, beyond ASTM's 10–20 %: the dense DEM sand peaks at 17–54 mm and reaches its
    /// residual strength only by about 90 mm, which Wong's hump curve needs; τ and σ are both
    /// over the nominal area, so their ratio holds as the halves' overlap shrinks).
    pub const STANDARD: ShearBox = ShearBox {
        side_m: 0.3,
        height_m: 0.2,
        consolidate_s: 0.15,
        speed_m_s: 0.1,
        travel_m: 0.12,
        sample_s: 2.5e-3,
    };

    /// Checks every field; the error names it and its allowed range.
    pub fn validate(&self) -> Result<(), ParamError> {
        let o = "shear box";
        check_range(o, "side_m", self.side_m, 0.02, 5.0, "m")?;
        check_range(o, "height_m", self.height_m, 0.01, 5.0, "m")?;
        check_range(o, "consolidate_s", self.consolidate_s, 0.0, 100.0, "s")?;
        check_range(o, "speed_m_s", self.speed_m_s, 1e-4, 1.0, "m/s")?;
        check_range(
            o,
            "travel_m",
            self.travel_m,
            1e-3,
            0.5 * self.side_m,
            "m (at most half the side)",
        )?;
        check_range(o, "sample_s", self.sample_s, 1e-5, 1.0, "s")?;
        Ok(())
    }

    /// The bin the box is filled as: its inside, particles of mean radius `radius_m` (±10 %).
    pub fn bin(&self, radius_m: f64, seed: u64) -> BinSpec {
        BinSpec::settled(self.side_m, self.side_m, self.height_m, radius_m, seed)
    }
}

/// One shear test's record, SI units.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ShearCurve {
    /// Applied platen pressure, Pa.
    pub applied_pa: f64,
    /// Normal stress on the shear plane at the peak: the platen's measured reaction (mean
    /// over the samples from the start to the peak) plus the weight of the sand above the
    /// plane, over the box area, Pa.
    pub normal_pa: f64,
    /// Shear displacement of the upper half at the end of each sample, m.
    pub displacement_m: Vec<f64>,
    /// Shear force over the box area (nominal area, as ASTM D3080), mean over each sample, Pa.
    pub shear_pa: Vec<f64>,
    /// Normal stress on the shear plane (platen reaction and the upper sand's weight over the
    /// box area), mean over each sample, Pa.
    pub normal_by_sample_pa: Vec<f64>,
    /// Rise of the platen since the start of shearing (dilation positive), m.
    pub dilation_m: Vec<f64>,
    /// Largest sample of `shear_pa`: the peak shear strength, Pa.
    pub peak_pa: f64,
    /// Displacement at the peak, m.
    pub peak_displacement_m: f64,
}

impl ShearCurve {
    /// The curve of samples (j m, τ Pa, σ Pa, dilation m) under the applied pressure
    /// `applied_pa`: its peak is the largest τ, its normal stress the mean σ up to the peak.
    pub fn from_samples(applied_pa: f64, samples: impl IntoIterator<Item = [f64; 4]>) -> Self {
        let mut curve = ShearCurve {
            applied_pa,
            normal_pa: f64::NAN,
            displacement_m: Vec::new(),
            shear_pa: Vec::new(),
            normal_by_sample_pa: Vec::new(),
            dilation_m: Vec::new(),
            peak_pa: f64::NEG_INFINITY,
            peak_displacement_m: 0.0,
        };
        for [j, tau, sigma, dilation] in samples {
            curve.displacement_m.push(j);
            curve.shear_pa.push(tau);
            curve.normal_by_sample_pa.push(sigma);
            curve.dilation_m.push(dilation);
            if tau > curve.peak_pa {
                curve.peak_pa = tau;
                curve.peak_displacement_m = j;
            }
        }
        let to_peak = curve.rising_branch().len();
        curve.normal_pa = curve.normal_by_sample_pa[..to_peak].iter().sum::<f64>() / to_peak as f64;
        curve
    }

    /// The (j, τ) points from the start of shearing to the peak: the rising branch that
    /// Janosi–Hanamoto's relation describes (a dense sand softens after its peak).
    pub fn rising_branch(&self) -> Vec<(f64, f64)> {
        self.displacement_m
            .iter()
            .zip(&self.shear_pa)
            .take_while(|(j, _)| **j <= self.peak_displacement_m)
            .map(|(&j, &t)| (j, t))
            .collect()
    }

    /// Mean shear stress over the last quarter of the travel, Pa: the residual strength once a
    /// dense sand has softened past its peak (Wong's τ_r, §2.4.3).
    pub fn residual_pa(&self) -> f64 {
        let tail = &self.shear_pa[self.shear_pa.len() * 3 / 4..];
        tail.iter().sum::<f64>() / tail.len().max(1) as f64
    }

    /// The whole curve as (j m, τ Pa) points.
    pub fn points(&self) -> Vec<(f64, f64)> {
        self.displacement_m
            .iter()
            .copied()
            .zip(self.shear_pa.iter().copied())
            .collect()
    }

    /// Mean normal stress over the whole curve, Pa.
    pub fn mean_normal_pa(&self) -> f64 {
        let n = &self.normal_by_sample_pa;
        n.iter().sum::<f64>() / n.len().max(1) as f64
    }

    /// The whole curve, each τ over the peak: (j m, τ/τ_peak).
    pub fn normalised(&self) -> Vec<(f64, f64)> {
        self.displacement_m
            .iter()
            .zip(&self.shear_pa)
            .map(|(&j, &t)| (j, t / self.peak_pa))
            .collect()
    }
}

/// Four frictionless wall boxes around the square `side`, between heights `z0` and `z1`;
/// the ±y walls reach `reach` beyond the ±x ones so that no gap opens at the corners when
/// the upper half moves.
fn box_walls(side: f64, z0: f64, z1: f64, reach: f64) -> Vec<Shape> {
    let t = WALL_THICKNESS_M;
    let (zc, hz) = (0.5 * (z0 + z1), 0.5 * (z1 - z0));
    let wall = |center: V3, half: V3| Shape::Box {
        center,
        rot: Rot3::IDENTITY,
        half,
    };
    let long = 0.5 * side + 2.0 * t + reach;
    vec![
        wall(V3::new(-t, 0.5 * side, zc), V3::new(t, 0.5 * side, hz)),
        wall(
            V3::new(side + t, 0.5 * side, zc),
            V3::new(t, 0.5 * side, hz),
        ),
        wall(V3::new(0.5 * side, -t, zc), V3::new(long, t, hz)),
        wall(V3::new(0.5 * side, side + t, zc), V3::new(long, t, hz)),
    ]
}

/// Replaces the filled bin's walls by the split box: the lower half (floor and walls to the
/// shear plane, body 0) fixed, the upper half's walls a body of their own; returns its id.
fn split_box(world: &mut DemWorld, spec: &ShearBox, travel: f64) -> Result<usize, ParamError> {
    let smooth = Interaction {
        static_friction: 0.0,
        rolling_friction: 0.0,
        ..world.params().interaction
    };
    let law = world.surface_law(Some(&world.params().material), &smooth)?;
    let plane_z = 0.5 * spec.height_m;
    let mut lower = box_walls(spec.side_m, 0.0, plane_z, travel);
    lower.push(Shape::Plane {
        point: V3::ZERO,
        normal: V3::new(0.0, 0.0, 1.0),
    });
    world.bodies[0] = RigidBody::new(V3::ZERO, lower, law);
    let upper = box_walls(spec.side_m, plane_z, 2.0 * spec.height_m, travel);
    Ok(world.add_body(RigidBody::new(V3::ZERO, upper, law)))
}

/// Shears a copy of `bed` (filled as [`ShearBox::bin`]) under the platen pressure
/// `pressure_pa`: the platen is lowered onto the highest grain, the load settles for
/// `consolidate_s`, then the upper half and the platen move +x at `speed_m_s` for
/// `travel_m`. The platen holds the load W by a servo (see [`SERVO_SPEED_M_S`]), free to
/// rise as the sand dilates.
pub fn shear(bed: &SoilBed, spec: &ShearBox, pressure_pa: f64) -> Result<ShearCurve, ParamError> {
    spec.validate()?;
    check_range("shear box", "pressure_pa", pressure_pa, 1.0, 1e7, "Pa")?;
    let o = "shear box";
    check_range(
        o,
        "bin length",
        bed.spec.length_m,
        spec.side_m,
        spec.side_m,
        "m (the box side)",
    )?;
    check_range(
        o,
        "bin width",
        bed.spec.width_m,
        spec.side_m,
        spec.side_m,
        "m (the box side)",
    )?;
    let mut world = bed.world.clone();
    let ring = split_box(&mut world, spec, spec.travel_m)?;
    let rough = world.surface_law(Some(&world.params().material), &world.params().interaction)?;
    let side = spec.side_m;
    let area = side * side;
    let load = pressure_pa * area;
    let plane_z = 0.5 * spec.height_m;
    let p = &world.particles;
    let above: f64 = (0..p.len())
        .filter(|&i| p.pos[i].z > plane_z)
        .map(|i| p.mass[i])
        .sum();
    let weight = above * crate::GRAVITY;
    let platen = world.add_body(RigidBody::new(
        V3::new(0.5 * side, 0.5 * side, highest_top(&world)),
        vec![Shape::Box {
            center: V3::new(0.0, 0.0, WALL_THICKNESS_M),
            rot: Rot3::IDENTITY,
            half: V3::new(0.5 * side, 0.5 * side, WALL_THICKNESS_M),
        }],
        rough,
    ));
    let dt = world.dt();
    let per_sample = ((spec.sample_s / dt).round() as usize).max(1);
    // One step; the platen's servo and the upper half's prescribed motion.
    let step = |world: &mut DemWorld, vx: f64| {
        world.step();
        let b = &mut world.bodies[platen];
        let vz = SERVO_SPEED_M_S * (b.force.z - load) / load;
        b.velocity = V3::new(vx, 0.0, vz);
        b.position += b.velocity * dt;
        let r = &mut world.bodies[ring];
        r.velocity = V3::new(vx, 0.0, 0.0);
        r.position += r.velocity * dt;
    };
    for _ in 0..(spec.consolidate_s / dt).ceil() as usize {
        step(&mut world, 0.0);
    }
    let z_start = world.bodies[platen].position.z;
    let samples = (spec.travel_m / spec.speed_m_s / (per_sample as f64 * dt)).ceil() as usize;
    let mut points = Vec::with_capacity(samples);
    for _ in 0..samples {
        let (mut fx, mut fz) = (0.0, 0.0);
        for _ in 0..per_sample {
            step(&mut world, spec.speed_m_s);
            fx -= world.bodies[ring].force.x + world.bodies[platen].force.x;
            fz += world.bodies[platen].force.z;
        }
        let k = per_sample as f64;
        points.push([
            world.bodies[ring].position.x,
            fx / k / area,
            (fz / k + weight) / area,
            world.bodies[platen].position.z - z_start,
        ]);
    }
    Ok(ShearCurve::from_samples(pressure_pa, points))
}
