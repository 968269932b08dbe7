//! The plate-sinkage (bevameter) test: a rigid rectangular plate pushed into a soil bin at a
//! constant speed while the soil's reaction is recorded, the pressure–sinkage curve that
//! Bekker's kc, kφ and n are fitted to (Wong, Theory of Ground Vehicles, 4th ed., §2.2.1:
//! plates of two or more widths, of a length several widths).

use serde::Serialize;

use super::bin::{BinSpec, SoilBed, highest_top};
use crate::dem::{Interaction, RigidBody, Rot3, Shape, V3};
use crate::error::{ParamError, check_range};

/// Sand beside each long side of the plate in a standard test, in plate widths: the bin's x
/// is 3 b, so the walls stand one width from the plate's edges (at the track's pressures the
/// curves are those of a bin three times as wide within a millimetre).
const SIDE_MARGIN_PER_WIDTH: f64 = 1.0;
/// Sand beside each long side of a plate pushed to bearing failure, in plate widths. Walls at
/// one width hold the failure back (22 Dec, scale 4: the 0.2 m plate sinks 66 mm at 400 kPa);
/// at three it fails at 366 kPa, 7 % under Terzaghi's ½γBN_γ with the box's peak φ (Terzaghi,
/// *Theoretical Soil Mechanics*, 1943). Prandtl's mechanism reaches the surface farther out
/// (2·r0·e^((π/2)·tan φ)·cos(45° − φ/2) with r0 = (b/2)/cos(45° + φ/2): 4.3 b beside the plate
/// at φ = 30°, 8 b at 40°), so three widths is a compromise with the cost, the particles
/// growing with the bin's width.
pub const FAILURE_SIDE_MARGIN_PER_WIDTH: f64 = 3.0;
/// Sand beyond each end of the plate, in plate widths.
const END_MARGIN_PER_WIDTH: f64 = 0.5;
/// Depth of the bed in plate widths: the plate sinks at most 0.75 b (see
/// [`PlateTest::for_width`]), leaving more than a width of sand under it.
const DEPTH_PER_WIDTH: f64 = 2.0;
/// Pressure at which the plate is taken to have reached the sand, Pa: the datum of the
/// fitted sinkage (see [`PlateCurve::points`]), 2 % of the 50 kPa the test must reach.
pub const CONTACT_PRESSURE_PA: f64 = 1e3;
/// Pressure at which a standard test ends, Pa: above the track's 34–57 kPa (Table 6).
pub const DEFAULT_MAX_PRESSURE_PA: f64 = 60e3;
/// Plate thickness, m (rigid: only its bottom and the first millimetres of its sides touch sand).
const PLATE_THICKNESS_M: f64 = 0.02;

/// One plate-sinkage test, SI units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PlateTest {
    /// Plate width b (x, the smaller side: Bekker's b), m.
    pub width_m: f64,
    /// Plate length (y), m.
    pub length_m: f64,
    /// Constant penetration speed, m/s.
    pub speed_m_s: f64,
    /// The test ends when the mean pressure of a sample reaches this, Pa.
    pub max_pressure_pa: f64,
    /// The test ends at this sinkage below the bed surface if the pressure has not been reached, m.
    pub max_sinkage_m: f64,
    /// Sampling interval (each sample is the mean over it), s.
    pub sample_s: f64,
    /// Sand beside each long side of the plate, in plate widths.
    pub side_margin_widths: f64,
}

impl PlateTest {
    /// A plate `width_m` wide and 3 widths long pushed in at 0.1 m/s up to
    /// [`DEFAULT_MAX_PRESSURE_PA`] or 0.75 widths of sinkage, sampled every 5 ms.
    ///
    /// 0.1 m/s keeps the test quasi-static: the soil's inertial pressure ρv² ≈ 16 Pa is
    /// a thousandth of the pressures measured.
    pub fn for_width(width_m: f64) -> Result<Self, ParamError> {
        let t = Self {
            width_m,
            length_m: 3.0 * width_m,
            speed_m_s: 0.1,
            max_pressure_pa: DEFAULT_MAX_PRESSURE_PA,
            max_sinkage_m: 0.75 * width_m,
            sample_s: 5e-3,
            side_margin_widths: SIDE_MARGIN_PER_WIDTH,
        };
        t.validate()?;
        Ok(t)
    }

    /// Checks every field; the error names it and its allowed range.
    pub fn validate(&self) -> Result<(), ParamError> {
        let o = "plate-sinkage test";
        check_range(o, "width_m", self.width_m, 0.01, 2.0, "m")?;
        check_range(
            o,
            "length_m",
            self.length_m,
            self.width_m,
            10.0,
            "m (at least the width)",
        )?;
        check_range(o, "speed_m_s", self.speed_m_s, 1e-4, 1.0, "m/s")?;
        check_range(o, "max_pressure_pa", self.max_pressure_pa, 1.0, 1e7, "Pa")?;
        check_range(
            o,
            "max_sinkage_m",
            self.max_sinkage_m,
            1e-3,
            DEPTH_PER_WIDTH * self.width_m - 0.01,
            "m (less than the bed depth)",
        )?;
        check_range(o, "sample_s", self.sample_s, 1e-5, 1.0, "s")?;
        check_range(
            o,
            "side_margin_widths",
            self.side_margin_widths,
            0.5,
            10.0,
            "plate widths",
        )?;
        Ok(())
    }

    /// The bin this plate is tested in: `side_margin_widths` of sand beside each long side,
    /// half a width beyond each end, two widths deep; particles of mean radius `radius_m` (±10 %).
    pub fn bin(&self, radius_m: f64, seed: u64) -> BinSpec {
        BinSpec::settled(
            self.width_m * (1.0 + 2.0 * self.side_margin_widths),
            self.length_m + 2.0 * END_MARGIN_PER_WIDTH * self.width_m,
            DEPTH_PER_WIDTH * self.width_m,
            radius_m,
            seed,
        )
    }
}

/// A measured pressure–sinkage curve, SI units.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlateCurve {
    /// The test.
    pub test: PlateTest,
    /// Height of the bed surface under the plate (see [`footprint_surface`]), m.
    pub surface_z_m: f64,
    /// Sinkage of the plate bottom below that surface, mean over each sample, m
    /// (negative before it reaches the surface: the top grains stand above it).
    pub sinkage_m: Vec<f64>,
    /// Vertical soil reaction over the plate area, mean over each sample, Pa.
    pub pressure_pa: Vec<f64>,
}

impl PlateCurve {
    /// Sinkage at which the pressure first reaches [`CONTACT_PRESSURE_PA`], m (below the
    /// footprint surface; negative when above it). NaN if it never does.
    pub fn contact_sinkage_m(&self) -> f64 {
        self.sinkage_m
            .iter()
            .zip(&self.pressure_pa)
            .find(|&(_, &p)| p >= CONTACT_PRESSURE_PA)
            .map_or(f64::NAN, |(&z, _)| z)
    }

    /// The (z, p) points Bekker's relation is fitted to: z from the first contact
    /// ([`Self::contact_sinkage_m`]), as a bevameter's load cell zeroes its sinkage, z > 0.
    ///
    /// The surface of a bed of coarse-grained particles is rough by a grain (18 mm at scale
    /// 6): measured from the footprint surface the plate carries tens of kPa at "negative
    /// sinkage" while it flattens the top grains; real sand's roughness is a fraction of a
    /// millimetre, so its surface and first contact coincide.
    pub fn points(&self) -> Vec<(f64, f64)> {
        let z0 = self.contact_sinkage_m();
        self.sinkage_m
            .iter()
            .zip(&self.pressure_pa)
            .filter(|&(&z, &p)| z > z0 && p > 0.0)
            .map(|(&z, &p)| (z - z0, p))
            .collect()
    }
}

/// Height of the bed surface under a footprint `[x0, x1] × [y0, y1]`, m: the mean, over
/// square cells one mean diameter wide, of each cell's highest grain top (a profilometer's
/// surface: with grains tens of millimetres across, the mean top of the highest tenth of
/// the bed lies a fraction of a grain lower and would count the first touches as sinkage).
pub fn footprint_surface(bed: &SoilBed, x: (f64, f64), y: (f64, f64)) -> f64 {
    let cell = 2.0 * bed.spec.radius_m;
    let (nx, ny) = (
        ((x.1 - x.0) / cell).ceil().max(1.0) as usize,
        ((y.1 - y.0) / cell).ceil().max(1.0) as usize,
    );
    let mut top = vec![f64::NEG_INFINITY; nx * ny];
    let p = &bed.world.particles;
    for i in 0..p.len() {
        let q = p.pos[i];
        if q.x >= x.0 && q.x < x.1 && q.y >= y.0 && q.y < y.1 {
            let (ix, iy) = (
                (((q.x - x.0) / cell) as usize).min(nx - 1),
                (((q.y - y.0) / cell) as usize).min(ny - 1),
            );
            let t = &mut top[ix * ny + iy];
            *t = t.max(q.z + p.radius[i]);
        }
    }
    let filled: Vec<f64> = top.into_iter().filter(|t| t.is_finite()).collect();
    filled.iter().sum::<f64>() / filled.len().max(1) as f64
}

/// Pushes `test`'s plate into a copy of `bed` at constant speed until the pressure or sinkage
/// limit: centred on the bed (which should be [`PlateTest::bin`]'s), its width along x, its
/// bottom starting at the highest grain. The plate–sand contact has the sand's elastic moduli
/// and `interaction`'s coefficients.
pub fn press(
    bed: &SoilBed,
    test: &PlateTest,
    interaction: &Interaction,
) -> Result<PlateCurve, ParamError> {
    test.validate()?;
    let o = "plate-sinkage test";
    let (bx, by) = (bed.spec.length_m, bed.spec.width_m);
    check_range(o, "width_m", test.width_m, 0.0, bx, "m (the bin length)")?;
    check_range(o, "length_m", test.length_m, 0.0, by, "m (the bin width)")?;
    let mut world = bed.world.clone();
    let law = world.surface_law(Some(&world.params().material), interaction)?;
    let z0 = highest_top(&world);
    let (hx, hy) = (0.5 * test.width_m, 0.5 * test.length_m);
    let surface = footprint_surface(
        bed,
        (0.5 * bx - hx, 0.5 * bx + hx),
        (0.5 * by - hy, 0.5 * by + hy),
    );
    let plate = Shape::Box {
        center: V3::new(0.0, 0.0, 0.5 * PLATE_THICKNESS_M),
        rot: Rot3::IDENTITY,
        half: V3::new(
            0.5 * test.width_m,
            0.5 * test.length_m,
            0.5 * PLATE_THICKNESS_M,
        ),
    };
    let id = world.add_body(RigidBody::new(
        V3::new(0.5 * bx, 0.5 * by, z0),
        vec![plate],
        law,
    ));
    world.bodies[id].velocity = V3::new(0.0, 0.0, -test.speed_m_s);
    let dt = world.dt();
    let per_sample = ((test.sample_s / dt).round() as usize).max(1);
    let area = test.width_m * test.length_m;
    let travel = z0 - surface + test.max_sinkage_m;
    let max_samples = (travel / test.speed_m_s / (per_sample as f64 * dt)).ceil() as usize;
    let mut curve = PlateCurve {
        test: *test,
        surface_z_m: surface,
        sinkage_m: Vec::with_capacity(max_samples),
        pressure_pa: Vec::with_capacity(max_samples),
    };
    for _ in 0..max_samples {
        let (mut fz, mut z) = (0.0, 0.0);
        for _ in 0..per_sample {
            world.step();
            let b = &mut world.bodies[id];
            fz += b.force.z;
            b.position += b.velocity * dt;
            z += surface - b.position.z;
        }
        let k = per_sample as f64;
        let (z, p) = (z / k, fz / k / area);
        curve.sinkage_m.push(z);
        curve.pressure_pa.push(p);
        if p >= test.max_pressure_pa || z >= test.max_sinkage_m {
            break;
        }
    }
    Ok(curve)
}
