//! The virtual soil tests of the DEM sand at one particle scale: plate sinkage at two
//! widths (Bekker kc, kφ, n), the grousered shear plate at four normal pressures (Mohr–Coulomb
//! c, φ; Janosi–Hanamoto K: the shear a track's grousers mobilise, Wong §2.4), the direct shear
//! box at the same four (the soil-mechanics strength, peak and residual, beside it), the
//! triaxial test at the paper's 100, 200 and 300 kPa (its calibration test, beside them), bulk
//! density and angle of repose; the soil they define.

use std::time::Instant;

use serde::Serialize;

use super::bin::{BinSpec, Repose, SoilBed, angle_of_repose, bulk_density, fill};
use super::plate_sinkage::{
    DEFAULT_MAX_PRESSURE_PA, FAILURE_SIDE_MARGIN_PER_WIDTH, PlateCurve, PlateTest, press,
};
use super::shear_box::{self, ShearBox, ShearCurve};
use super::shear_plate::{self, ShearPlate};
use super::triaxial::{self, Envelope, Triaxial, TriaxialCurve};
use crate::dem::{CoarseGraining, DemParams, Interaction, Material};
use crate::error::{ParamError, check_range};
use crate::fit::{self, BekkerFit, HumpFit, JanosiFit, MohrCoulombFit, PlateData};
use crate::soil::{Soil, SoilSpec};

/// Plate widths, m: Wong's two-plate method with the suggested 0.1 and 0.2 m.
pub const PLATE_WIDTHS_M: [f64; 2] = [0.1, 0.2];
/// Normal pressures of the shear tests (plate and box), Pa: the track's range (Table 6: 34–57 kPa under
/// the tracks, a few kPa under a lightly loaded shoe).
pub const SHEAR_PRESSURES_PA: [f64; 4] = [5e3, 15e3, 30e3, 50e3];
/// Confining pressures of the triaxial tests, Pa: the paper's (§3.1).
pub const TRIAXIAL_PRESSURES_PA: [f64; 3] = [100e3, 200e3, 300e3];
/// Side of the cubic angle-of-repose column in mean particle diameters: the same grain
/// count at every scale (about 1.2 k), enough strips on the slope.
const REPOSE_COLUMN_DIAMETERS: f64 = 10.0;
/// Collapse time of the repose column, s (the run-out of a 0.3 m column ends in ≈ 0.3 s).
const REPOSE_COLLAPSE_S: f64 = 0.8;

/// The soil tests at one particle scale.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SoilTest {
    /// Particle size: Table 1's 3 mm times the scale.
    pub coarse_graining: CoarseGraining,
    /// The grains' material (Table 1's unless [`Self::with_grain_shear_modulus`]).
    pub material: Material,
    /// The plate-sinkage tests.
    pub plates: Vec<PlateTest>,
    /// The grousered shear plate.
    pub shear_plate: ShearPlate,
    /// The shear box.
    pub shear_box: ShearBox,
    /// Normal pressures of the shear tests, Pa.
    pub shear_pressures_pa: Vec<f64>,
    /// The triaxial sample.
    pub triaxial: Triaxial,
    /// Confining pressures of the triaxial tests, Pa.
    pub triaxial_pressures_pa: Vec<f64>,
    /// Plate–sand coefficients of the sinkage and shear plates (Table 1 particle–rubber: the
    /// plates stand for the track).
    pub plate_interaction: Interaction,
}

/// A test under way, for progress displays.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stage {
    /// Filling the bin of a plate and pushing it in.
    Plate {
        /// Plate width, m.
        width_m: f64,
    },
    /// Filling the shear plate's bin.
    ShearPlateFill,
    /// Dragging the shear plates at one normal pressure.
    ShearPlate {
        /// Normal pressure, Pa.
        pressure_pa: f64,
    },
    /// Filling the shear box.
    ShearFill,
    /// Shearing at one platen pressure.
    Shear {
        /// Platen pressure, Pa.
        pressure_pa: f64,
    },
    /// Filling the triaxial sample.
    TriaxialFill,
    /// Compressing the triaxial sample at one confining pressure.
    Triaxial {
        /// Confining pressure, Pa.
        pressure_pa: f64,
    },
    /// The angle-of-repose column.
    Repose,
}

impl std::fmt::Display for Stage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Stage::Plate { width_m } => write!(f, "plate sinkage, b = {width_m} m"),
            Stage::ShearPlateFill => write!(f, "filling the shear plate's bin"),
            Stage::ShearPlate { pressure_pa } => {
                write!(f, "shear plate, {} kPa", pressure_pa * 1e-3)
            }
            Stage::ShearFill => write!(f, "filling the shear box"),
            Stage::Shear { pressure_pa } => write!(f, "shear box, {} kPa", pressure_pa * 1e-3),
            Stage::TriaxialFill => write!(f, "filling the triaxial sample"),
            Stage::Triaxial { pressure_pa } => write!(f, "triaxial, {} kPa", pressure_pa * 1e-3),
            Stage::Repose => write!(f, "angle of repose"),
        }
    }
}

/// The soil parameters derived from the tests (the fields of a soil file).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Derived {
    /// Cohesion c, Pa (Mohr–Coulomb on the shear plate's τmax).
    pub cohesion_pa: f64,
    /// Angle of internal friction φ, degrees (the same line).
    pub friction_angle_deg: f64,
    /// Shear deformation modulus K, m (least squares on the shear plate's pooled curves).
    pub shear_modulus_k_m: f64,
    /// Cohesive modulus kc, N/m^(n+1).
    pub kc: f64,
    /// Frictional modulus kφ, N/m^(n+2).
    pub kphi: f64,
    /// Exponent n, dimensionless.
    pub n: f64,
    /// Interior bulk density of the wider plate's bed, kg/m³.
    pub bulk_density_kg_m3: f64,
    /// Angle of repose, degrees (not a soil-file field: the calibration check of Table 1).
    pub angle_of_repose_deg: f64,
}

/// The fits behind [`Derived`], with their residuals.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fits {
    /// Bekker's relation on both plates.
    pub bekker: BekkerFit,
    /// The shear plate's curves: the soil's c, φ and K.
    pub shear_plate: PlateShearFits,
    /// The shear box's curves: the sand's peak and residual strength, beside the plate's.
    pub shear_box: BoxShearFits,
    /// The triaxial peaks' envelope, beside both (not in the soil).
    pub triaxial: Envelope,
}

/// The fits of the shear plate's curves. Its τ(j) shows stick–slip of ±30–50 % about a level
/// (shear bands forming and failing every 20–30 mm of travel) and no softening that stands out
/// of it, so each curve is fitted whole by Janosi–Hanamoto least squares in Pa, and its τmax,
/// not its largest sample, is the strength.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlateShearFits {
    /// Per test: Janosi–Hanamoto least squares on the whole curve (τmax and rms in Pa).
    pub janosi_by_test: Vec<JanosiFit>,
    /// Per test: the mean normal stress over the drag, Pa.
    pub normal_by_test_pa: Vec<f64>,
    /// The Mohr–Coulomb line on (mean σ, τmax).
    pub mohr_coulomb: MohrCoulombFit,
    /// Janosi–Hanamoto least squares on the pooled curves, each over its τmax (τmax and rms
    /// fractions of τmax): the soil's K.
    pub k_least_squares: JanosiFit,
    /// K by the paper's eq 4 on the same points, m, beside it: eq 4 reads the stick–slip about
    /// the plateau as mobilisation still under way and comes out several times longer.
    pub k_eq4_m: f64,
}

/// The fits of the shear box's curves, which have clear peaks (a dense sand's dilatant peak
/// and its softening to a residual).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BoxShearFits {
    /// The Mohr–Coulomb line on the peak strengths.
    pub mohr_coulomb: MohrCoulombFit,
    /// The Mohr–Coulomb line on the residual strengths (the mean τ over the last quarter).
    pub residual_mohr_coulomb: MohrCoulombFit,
    /// K by eq 4 on the pooled rising branches, each normalised by its peak, m.
    pub k_eq4_m: f64,
    /// Janosi–Hanamoto least squares on the same pooled, normalised points (its τmax and rms
    /// are fractions of the peak, not Pa).
    pub k_least_squares: JanosiFit,
    /// Per shear test: K by eq 4 (τmax = its peak), m.
    pub k_eq4_by_test_m: Vec<f64>,
    /// Per shear test: the least-squares fit.
    pub k_least_squares_by_test: Vec<JanosiFit>,
    /// Wong's K_r as he reads it off the curves: the residual (the mean τ over the last
    /// quarter of the travel) over the peak, averaged over the tests.
    pub residual_ratio: f64,
    /// Per shear test: residual over peak.
    pub residual_ratio_by_test: Vec<f64>,
    /// Wong's K_w as he reads it: the displacement at the peak, averaged over the tests, m.
    pub peak_shear_displacement_m: f64,
    /// A check on the two readings: Wong's hump fitted by least squares to the pooled whole
    /// curves, each over its peak (rms a fraction of the peak).
    pub hump: HumpFit,
    /// Per shear test: Wong's hump on its whole curve over its peak.
    pub hump_by_test: Vec<HumpFit>,
}

/// The raw curves.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Curves {
    /// Pressure–sinkage, one per plate.
    pub plate_sinkage: Vec<PlateCurve>,
    /// The shear plates the plate curves were measured with.
    pub plate_spec: ShearPlate,
    /// The shear plate's interior shear stress–displacement, one per normal pressure.
    pub shear_plate: Vec<ShearCurve>,
    /// The shear box the shear curves were measured in.
    pub box_spec: ShearBox,
    /// Shear stress–displacement, one per normal stress.
    pub shear_box: Vec<ShearCurve>,
    /// The triaxial sample the triaxial curves were measured on.
    pub triaxial_spec: Triaxial,
    /// Deviator stress and volumetric strain against axial strain, one per confinement.
    pub triaxial: Vec<TriaxialCurve>,
    /// The repose test's surface profile and angle.
    pub repose: Repose,
}

/// Wall-clock time of each test on this machine, s.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WallTimes {
    /// Each plate: fill and penetration.
    pub plates_s: Vec<f64>,
    /// Filling the shear plate's bin.
    pub shear_plate_fill_s: f64,
    /// Each shear-plate pressure (both plates).
    pub shear_plate_s: Vec<f64>,
    /// Filling the shear box.
    pub shear_fill_s: f64,
    /// Each shear test.
    pub shear_s: Vec<f64>,
    /// Filling the triaxial sample.
    pub triaxial_fill_s: f64,
    /// Each triaxial test.
    pub triaxial_s: Vec<f64>,
    /// The repose column: fill and collapse.
    pub repose_s: f64,
}

/// Everything the soil tests found at one scale.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SoilTestReport {
    /// The derived parameters.
    pub derived: Derived,
    /// The fits and their residuals.
    pub fits: Fits,
    /// The raw curves.
    pub tests: Curves,
    /// Coarse-graining scale (particle radius over Table 1's 3 mm).
    pub scale: f64,
    /// Shear modulus of the grains, Pa (Table 1: 1.15e7).
    pub grain_shear_modulus_pa: f64,
    /// Mean particle radius, m.
    pub particle_radius_m: f64,
    /// Particles in each plate's bin, the shear plate's bin, the shear box, the triaxial sample
    /// and the repose column.
    pub particles: Vec<usize>,
    /// Wall-clock time of the whole run, s.
    pub wall_s: f64,
    /// Wall-clock time of each test, s.
    pub wall_by_test: WallTimes,
}

impl SoilTest {
    /// The tests with particles `scale` times Table 1's 3 mm radius.
    pub fn at_scale(scale: f64) -> Result<Self, ParamError> {
        let coarse_graining = CoarseGraining::table1(scale)?;
        Ok(Self {
            coarse_graining,
            material: Material::TABLE1_SAND,
            plates: PLATE_WIDTHS_M
                .iter()
                .map(|&b| PlateTest::for_width(b))
                .collect::<Result<_, _>>()?,
            shear_plate: ShearPlate::STANDARD,
            shear_box: ShearBox::STANDARD,
            shear_pressures_pa: SHEAR_PRESSURES_PA.to_vec(),
            triaxial: Triaxial::for_grains(coarse_graining.radius(), TRIAXIAL_PRESSURES_PA[0])?,
            triaxial_pressures_pa: TRIAXIAL_PRESSURES_PA.to_vec(),
            plate_interaction: Interaction::TABLE1_PARTICLE_RUBBER,
        })
    }

    /// The tests with the plates pushed to `pa` instead of [`DEFAULT_MAX_PRESSURE_PA`]
    /// (a heavier vehicle's range, or past the sand's bearing capacity), Pa. Above the default
    /// the bins are widened to [`FAILURE_SIDE_MARGIN_PER_WIDTH`], room for the sand to fail
    /// (the plate passes cost about three times as long).
    pub fn with_plate_max_pressure(mut self, pa: f64) -> Result<Self, ParamError> {
        for p in &mut self.plates {
            p.max_pressure_pa = pa;
            if pa > DEFAULT_MAX_PRESSURE_PA {
                p.side_margin_widths = FAILURE_SIDE_MARGIN_PER_WIDTH;
            }
            p.validate()?;
        }
        Ok(self)
    }

    /// The tests on grains of shear modulus `pa` instead of Table 1's 11.5 MPa, Pa (the grains'
    /// stiffness sets how much of a test's strain is their Hertzian compression; the step
    /// shrinks as 1/√G, so the cost grows as √G).
    pub fn with_grain_shear_modulus(mut self, pa: f64) -> Result<Self, ParamError> {
        check_range("soil test", "grain_shear_modulus_pa", pa, 1e6, 1e11, "Pa")?;
        self.material.shear_modulus_pa = pa;
        Ok(self)
    }

    /// The stages in the order [`Self::run`] runs them.
    pub fn stages(&self) -> Vec<Stage> {
        let mut s: Vec<Stage> = self
            .plates
            .iter()
            .map(|p| Stage::Plate { width_m: p.width_m })
            .collect();
        s.push(Stage::ShearPlateFill);
        s.extend(
            self.shear_pressures_pa
                .iter()
                .map(|&p| Stage::ShearPlate { pressure_pa: p }),
        );
        s.push(Stage::ShearFill);
        s.extend(
            self.shear_pressures_pa
                .iter()
                .map(|&p| Stage::Shear { pressure_pa: p }),
        );
        s.push(Stage::TriaxialFill);
        s.extend(
            self.triaxial_pressures_pa
                .iter()
                .map(|&p| Stage::Triaxial { pressure_pa: p }),
        );
        s.push(Stage::Repose);
        s
    }

    /// Runs every test one after the other (each DEM world is parallel itself), telling
    /// `progress` each stage as it starts, and derives the soil.
    pub fn run(&self, progress: &mut dyn FnMut(Stage)) -> Result<SoilTestReport, ParamError> {
        let start = Instant::now();
        let radius = self.coarse_graining.radius();
        let mut particles = Vec::new();
        let (mut plates, mut plates_s) = (Vec::new(), Vec::new());
        let (mut density, mut widest) = (f64::NAN, 0.0);
        for (k, test) in self.plates.iter().enumerate() {
            progress(Stage::Plate {
                width_m: test.width_m,
            });
            let t = Instant::now();
            let bin = test.bin(radius, 1 + k as u64);
            let bed = fill(&bin, sand(&bin, self.material)?)?;
            particles.push(bed.world.particles.len());
            plates.push(press(&bed, test, &self.plate_interaction)?);
            plates_s.push(t.elapsed().as_secs_f64());
            // The widest plate's bed is the largest: its interior density is the best estimate.
            if test.width_m > widest {
                widest = test.width_m;
                density = bulk_density(&bed);
            }
        }
        let plate = series(
            &self.shear_plate.bin(radius, 31),
            self.material,
            &self.shear_pressures_pa,
            Stage::ShearPlateFill,
            |p| Stage::ShearPlate { pressure_pa: p },
            &|bed, p| shear_plate::shear(bed, &self.shear_plate, p, &self.plate_interaction),
            progress,
        )?;
        let shear_box = series(
            &self.shear_box.bin(radius, 11),
            self.material,
            &self.shear_pressures_pa,
            Stage::ShearFill,
            |p| Stage::Shear { pressure_pa: p },
            &|bed, p| shear_box::shear(bed, &self.shear_box, p),
            progress,
        )?;
        let triaxial = series(
            &self.triaxial.bin(radius, 41),
            self.material,
            &self.triaxial_pressures_pa,
            Stage::TriaxialFill,
            |p| Stage::Triaxial { pressure_pa: p },
            &|bed, p| triaxial::compress(bed, &self.triaxial, p),
            progress,
        )?;
        particles.extend([plate.particles, shear_box.particles, triaxial.particles]);
        progress(Stage::Repose);
        let t = Instant::now();
        let side = REPOSE_COLUMN_DIAMETERS * 2.0 * radius;
        let column = BinSpec {
            length_m: side,
            width_m: side,
            depth_m: side,
            ..self.shear_box.bin(radius, 21)
        };
        let repose = angle_of_repose(&column, sand(&column, self.material)?, REPOSE_COLLAPSE_S)?;
        particles.push(repose.particles);
        let repose_s = t.elapsed().as_secs_f64();
        let tests = Curves {
            plate_sinkage: plates,
            plate_spec: self.shear_plate,
            shear_plate: plate.curves,
            box_spec: self.shear_box,
            shear_box: shear_box.curves,
            triaxial_spec: self.triaxial,
            triaxial: triaxial.curves,
            repose,
        };
        let fits = fit_all(&tests)?;
        Ok(SoilTestReport {
            derived: Derived {
                cohesion_pa: fits.shear_plate.mohr_coulomb.cohesion_pa,
                friction_angle_deg: fits
                    .shear_plate
                    .mohr_coulomb
                    .friction_angle_rad
                    .to_degrees(),
                shear_modulus_k_m: fits.shear_plate.k_least_squares.k_m,
                kc: fits.bekker.kc,
                kphi: fits.bekker.kphi,
                n: fits.bekker.n,
                bulk_density_kg_m3: density,
                angle_of_repose_deg: tests.repose.angle_deg,
            },
            fits,
            tests,
            scale: self.coarse_graining.scale,
            grain_shear_modulus_pa: self.material.shear_modulus_pa,
            particle_radius_m: radius,
            particles,
            wall_s: start.elapsed().as_secs_f64(),
            wall_by_test: WallTimes {
                plates_s,
                shear_plate_fill_s: plate.fill_s,
                shear_plate_s: plate.test_s,
                shear_fill_s: shear_box.fill_s,
                shear_s: shear_box.test_s,
                triaxial_fill_s: triaxial.fill_s,
                triaxial_s: triaxial.test_s,
                repose_s,
            },
        })
    }
}

/// Table 1's sand of grains of `material` for `bin`, its time step set by the bin's smallest
/// grain.
fn sand(bin: &BinSpec, material: Material) -> Result<DemParams, ParamError> {
    DemParams::table1_of(material, bin.min_radius())
}

/// One test at every pressure on copies of one bed.
struct Series<T> {
    /// One curve per pressure.
    curves: Vec<T>,
    /// Particles in the bed.
    particles: usize,
    /// Wall-clock time of the fill, s.
    fill_s: f64,
    /// Wall-clock time of each test, s.
    test_s: Vec<f64>,
}

/// Fills `bin` with grains of `material` and runs `test` on copies of it at each of `pressures` (Pa), telling `progress`
/// `fill` and then `stage(p)` as each starts.
fn series<T>(
    bin: &BinSpec,
    material: Material,
    pressures: &[f64],
    fill_stage: Stage,
    stage: fn(f64) -> Stage,
    test: &dyn Fn(&SoilBed, f64) -> Result<T, ParamError>,
    progress: &mut dyn FnMut(Stage),
) -> Result<Series<T>, ParamError> {
    progress(fill_stage);
    let t = Instant::now();
    let bed = fill(bin, sand(bin, material)?)?;
    let fill_s = t.elapsed().as_secs_f64();
    let (mut curves, mut test_s) = (Vec::new(), Vec::new());
    for &p in pressures {
        progress(stage(p));
        let t = Instant::now();
        curves.push(test(&bed, p)?);
        test_s.push(t.elapsed().as_secs_f64());
    }
    Ok(Series {
        curves,
        particles: bed.world.particles.len(),
        fill_s,
        test_s,
    })
}

/// The fits of every curve (see [`Fits`]).
pub fn fit_all(tests: &Curves) -> Result<Fits, ParamError> {
    let plates: Vec<PlateData> = tests
        .plate_sinkage
        .iter()
        .map(|c| PlateData {
            width_m: c.test.width_m,
            points: c.points(),
        })
        .collect();
    Ok(Fits {
        bekker: fit::bekker(&plates)?,
        shear_plate: fit_plate_shear(&tests.shear_plate)?,
        shear_box: fit_box_shear(&tests.shear_box)?,
        triaxial: triaxial::envelope(&tests.triaxial)?,
    })
}

/// The shear plate's fits (see [`PlateShearFits`]).
pub fn fit_plate_shear(curves: &[ShearCurve]) -> Result<PlateShearFits, ParamError> {
    let janosi_by_test = curves
        .iter()
        .map(|c| fit::janosi(&c.points()))
        .collect::<Result<Vec<_>, _>>()?;
    let normal_by_test_pa: Vec<f64> = curves.iter().map(ShearCurve::mean_normal_pa).collect();
    let strengths: Vec<(f64, f64)> = normal_by_test_pa
        .iter()
        .zip(&janosi_by_test)
        .map(|(&s, f)| (s, f.tau_max_pa))
        .collect();
    let pooled: Vec<(f64, f64)> = curves
        .iter()
        .zip(&janosi_by_test)
        .flat_map(|(c, f)| {
            c.points()
                .into_iter()
                .map(move |(j, t)| (j, t / f.tau_max_pa))
        })
        .collect();
    Ok(PlateShearFits {
        mohr_coulomb: fit::mohr_coulomb(&strengths)?,
        k_eq4_m: fit::shear_modulus_eq4(&pooled, 1.0)?,
        k_least_squares: fit::janosi(&pooled)?,
        janosi_by_test,
        normal_by_test_pa,
    })
}

/// The shear box's fits (see [`BoxShearFits`]).
pub fn fit_box_shear(curves: &[ShearCurve]) -> Result<BoxShearFits, ParamError> {
    let strengths: Vec<(f64, f64)> = curves.iter().map(|c| (c.normal_pa, c.peak_pa)).collect();
    let residuals: Vec<(f64, f64)> = curves
        .iter()
        .map(|c| (c.mean_normal_pa(), c.residual_pa()))
        .collect();
    let branches: Vec<Vec<(f64, f64)>> = curves.iter().map(ShearCurve::rising_branch).collect();
    let k_eq4_by_test_m = curves
        .iter()
        .zip(&branches)
        .map(|(c, b)| fit::shear_modulus_eq4(b, c.peak_pa))
        .collect::<Result<Vec<_>, _>>()?;
    let k_least_squares_by_test = branches
        .iter()
        .map(|b| fit::janosi(b))
        .collect::<Result<Vec<_>, _>>()?;
    let pooled: Vec<(f64, f64)> = curves
        .iter()
        .zip(&branches)
        .flat_map(|(c, b)| b.iter().map(move |&(j, t)| (j, t / c.peak_pa)))
        .collect();
    let normalised: Vec<Vec<(f64, f64)>> = curves.iter().map(ShearCurve::normalised).collect();
    let hump_by_test = normalised
        .iter()
        .map(|c| fit::hump(c))
        .collect::<Result<Vec<_>, _>>()?;
    let residual_ratio_by_test: Vec<f64> =
        curves.iter().map(|c| c.residual_pa() / c.peak_pa).collect();
    let tests_n = curves.len().max(1) as f64;
    Ok(BoxShearFits {
        mohr_coulomb: fit::mohr_coulomb(&strengths)?,
        residual_mohr_coulomb: fit::mohr_coulomb(&residuals)?,
        residual_ratio: residual_ratio_by_test.iter().sum::<f64>() / tests_n,
        peak_shear_displacement_m: curves.iter().map(|c| c.peak_displacement_m).sum::<f64>()
            / tests_n,
        residual_ratio_by_test,
        hump: fit::hump(&normalised.concat())?,
        hump_by_test,
        k_eq4_m: fit::shear_modulus_eq4(&pooled, 1.0)?,
        k_least_squares: fit::janosi(&pooled)?,
        k_eq4_by_test_m,
        k_least_squares_by_test,
    })
}

impl SoilTestReport {
    /// The derived soil, named `name`, validated as every soil file is.
    pub fn soil(&self, name: &str) -> Result<Soil, ParamError> {
        check_range(
            "soil test",
            "bulk_density_kg_m3",
            self.derived.bulk_density_kg_m3,
            crate::soil::limits::BULK_DENSITY_KG_M3.0,
            crate::soil::limits::BULK_DENSITY_KG_M3.1,
            "kg/m³",
        )?;
        let d = &self.derived;
        Soil::new(SoilSpec {
            name: name.to_string(),
            source: format!(
                "uatv soil-test --dem --scale {}: virtual plate-sinkage, shear-plate, \
                 direct-shear and density tests on the paper's Table 1 DEM sand",
                self.scale
            ),
            cohesion_pa: d.cohesion_pa,
            friction_angle_deg: d.friction_angle_deg,
            shear_modulus_k_m: d.shear_modulus_k_m,
            kc: d.kc,
            kphi: d.kphi,
            n: d.n,
            bulk_density_kg_m3: d.bulk_density_kg_m3,
            // The plate's curves show no softening out of their stick–slip (PlateShearFits).
            hump_shear: None,
        })
    }

    /// The soil as a TOML file in the form of `assets/soils/*.toml`, its provenance (test,
    /// scale, residual) in comments.
    pub fn soil_toml(&self, name: &str) -> Result<String, ParamError> {
        let soil = self.soil(name)?;
        let f = &self.fits;
        let widths: Vec<String> = self
            .tests
            .plate_sinkage
            .iter()
            .map(|c| {
                let reached = c.pressure_pa.iter().fold(0.0f64, |a, &p| a.max(p));
                let limit = if reached < c.test.max_pressure_pa {
                    ", at the sinkage limit"
                } else {
                    ""
                };
                format!(
                    "{:.2} × {:.2} m (to {:.1} kPa{limit})",
                    c.test.width_m,
                    c.test.length_m,
                    reached * 1e-3
                )
            })
            .collect();
        let kpa = |v: &mut dyn Iterator<Item = f64>| -> String {
            v.map(|x| format!("{:.1}", x * 1e-3))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let (fp, fb) = (&f.shear_plate, &f.shear_box);
        let plate = &self.tests.plate_spec;
        let bound = |b: bool| if b { " (on its bound c >= 0)" } else { "" };
        let deg = |m: &fit::MohrCoulombFit| m.friction_angle_rad.to_degrees();
        let header = format!(
            "# Written by `uatv soil-test --dem --scale {scale}{max}`: virtual soil tests on the paper's Table 1\n\
             # DEM sand (Hertz–Mindlin, no cohesion), particles {r:.1} mm ({scale} × 3 mm), {wall:.0} s wall.\n\
             # c, phi, K: grousered shear plate (Wong's bevameter shear test), {pw} m wide, {ph:.0} mm grousers\n\
             #   {pl} m apart, plates of {n0} and {n1} grousers dragged at {pv} m/s for {pt:.0} mm, the interior shear\n\
             #   stress by their difference; Janosi–Hanamoto least squares on each whole curve gives tau_max at\n\
             #   normal stresses {pn} kPa: tau_max {pts} kPa; Mohr–Coulomb on them, rms {p_rms:.0} Pa{p_bound}.\n\
             #   K: least squares on the pooled curves (each over its tau_max), rms {p_ls_rms:.3} of tau_max; the\n\
             #   paper's eq 4 on the same points gives {p_eq4:.1} mm, misreading the stick-slip as mobilisation.\n\
             #   No hump_shear: the plate's curves show no softening that stands out of their stick-slip.\n\
             # Beside it, the direct shear box {side} m at normal stresses {normals} kPa: peak c {bc:.0} Pa,\n\
             #   phi {bphi:.1} deg (rms {mc_rms:.0} Pa{c_bound}); residual c {brc:.0} Pa, phi {brphi:.1} deg; Wong's hump\n\
             #   K_r {kr:.2}, K_w {kw:.1} mm. The box measures the dense sand's dilatant peak, which a dragged\n\
             #   grouser plate does not mobilise.\n\
             # Beside them, the triaxial test ({tside:.2} x {theight:.2} m prism, frictionless servo walls) at\n\
             #   {tconf} kPa: mobilised phi {tphi} deg ({treached}); envelope c {tc:.0} Pa,\n\
             #   phi {tenv:.1} deg{tlower}. Its strain is mostly the soft grains' Hertzian compression.\n\
             # kc, kphi, n: plate sinkage, plates {plates},\n\
             #   sinkage from first contact, least squares in pressure on both plates: rms residual {b_rms:.0} Pa\n\
             #   ({b_rel:.1} % of the mean pressure){b_bound}.\n\
             # Bulk density: interior of the {bw} m plate's settled bin. Angle of repose {repose:.1} deg.\n\
             # Regenerate with the command above; do not edit by hand.\n",
            scale = self.scale,
            max = match self.tests.plate_sinkage.first() {
                Some(c) if c.test.max_pressure_pa != DEFAULT_MAX_PRESSURE_PA => {
                    format!(" --plate-max-kpa {}", c.test.max_pressure_pa * 1e-3)
                }
                _ => String::new(),
            } + &if self.grain_shear_modulus_pa == Material::TABLE1_SAND.shear_modulus_pa {
                String::new()
            } else {
                format!(
                    " --grain-shear-modulus-mpa {}",
                    self.grain_shear_modulus_pa * 1e-6
                )
            },
            r = self.particle_radius_m * 1e3,
            wall = self.wall_s,
            pw = plate.width_m,
            ph = plate.grouser_height_m * 1e3,
            pl = plate.spacing_m,
            n0 = plate.grousers[0],
            n1 = plate.grousers[1],
            pv = plate.timeline.speed_m_s,
            pt = plate.timeline.travel() * 1e3,
            pn = kpa(&mut fp.normal_by_test_pa.iter().copied()),
            pts = kpa(&mut fp.janosi_by_test.iter().map(|j| j.tau_max_pa)),
            p_rms = fp.mohr_coulomb.rms_pa,
            p_bound = bound(fp.mohr_coulomb.cohesion_on_bound),
            p_eq4 = fp.k_eq4_m * 1e3,
            p_ls_rms = fp.k_least_squares.rms_pa,
            side = self.tests.box_spec.side_m,
            normals = kpa(&mut self.tests.shear_box.iter().map(|c| c.normal_pa)),
            bc = fb.mohr_coulomb.cohesion_pa,
            bphi = deg(&fb.mohr_coulomb),
            mc_rms = fb.mohr_coulomb.rms_pa,
            c_bound = bound(fb.mohr_coulomb.cohesion_on_bound),
            brc = fb.residual_mohr_coulomb.cohesion_pa,
            brphi = deg(&fb.residual_mohr_coulomb),
            kr = fb.residual_ratio,
            kw = fb.peak_shear_displacement_m * 1e3,
            tside = self.tests.triaxial_spec.side_m,
            theight = self.tests.triaxial_spec.height_m,
            tconf = kpa(&mut self.tests.triaxial.iter().map(|c| c.confining_pa)),
            tphi = self
                .tests
                .triaxial
                .iter()
                .map(|c| format!("{:.1}", c.peak_friction_angle_deg))
                .collect::<Vec<_>>()
                .join(", "),
            treached = self
                .tests
                .triaxial
                .iter()
                .map(|c| if c.peak_reached {
                    "peak"
                } else {
                    "no peak by the end"
                })
                .collect::<Vec<_>>()
                .join(", "),
            tc = f.triaxial.fit.cohesion_pa,
            tenv = f.triaxial.fit.friction_angle_rad.to_degrees(),
            tlower = if f.triaxial.lower_bound {
                ", a lower bound"
            } else {
                ""
            },
            plates = widths.join(" and "),
            b_rms = f.bekker.rms_pa,
            b_rel = f.bekker.relative_rms * 100.0,
            b_bound = if f.bekker.on_bound.is_empty() {
                String::new()
            } else {
                format!("; on a bound: {}", f.bekker.on_bound.join(", "))
            },
            bw = self
                .tests
                .plate_sinkage
                .last()
                .map_or(0.0, |c| c.test.width_m),
            repose = self.derived.angle_of_repose_deg,
        );
        let body = toml::to_string(soil.spec()).map_err(|e| ParamError {
            owner: "soil test".into(),
            field: "soil",
            value: f64::NAN,
            allowed: format!("a soil TOML can represent ({e})"),
        })?;
        Ok(header + &body)
    }
}
