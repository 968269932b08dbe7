//! The virtual soil tests of the DEM sand at one particle scale: plate sinkage at two
//! widths (Bekker kc, kφ, n), the direct shear box at four normal stresses (Mohr–Coulomb
//! c, φ; Janosi–Hanamoto K), bulk density and angle of repose; the soil they define.

use std::time::Instant;

use serde::Serialize;

use super::bin::{BinSpec, Repose, angle_of_repose, bulk_density, fill};
use super::plate_sinkage::{PlateCurve, PlateTest, press};
use super::shear_box::{ShearBox, ShearCurve, shear};
use crate::dem::{CoarseGraining, DemParams, Interaction};
use crate::error::{ParamError, check_range};
use crate::fit::{self, BekkerFit, HumpFit, JanosiFit, MohrCoulombFit, PlateData};
use crate::shear::HumpShear;
use crate::soil::{Soil, SoilSpec};

/// Plate widths, m: Wong's two-plate method with the suggested 0.1 and 0.2 m.
pub const PLATE_WIDTHS_M: [f64; 2] = [0.1, 0.2];
/// Platen pressures of the shear tests, Pa: the track's range (Table 6: 34–57 kPa under
/// the tracks, a few kPa under a lightly loaded shoe).
pub const SHEAR_PRESSURES_PA: [f64; 4] = [5e3, 15e3, 30e3, 50e3];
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
    /// The plate-sinkage tests.
    pub plates: Vec<PlateTest>,
    /// The shear box.
    pub shear_box: ShearBox,
    /// Platen pressures of the shear tests, Pa.
    pub shear_pressures_pa: Vec<f64>,
    /// Plate–sand coefficients (Table 1 particle–rubber: the plates stand for the track).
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
    /// Filling the shear box.
    ShearFill,
    /// Shearing at one platen pressure.
    Shear {
        /// Platen pressure, Pa.
        pressure_pa: f64,
    },
    /// The angle-of-repose column.
    Repose,
}

impl std::fmt::Display for Stage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Stage::Plate { width_m } => write!(f, "plate sinkage, b = {width_m} m"),
            Stage::ShearFill => write!(f, "filling the shear box"),
            Stage::Shear { pressure_pa } => write!(f, "shear box, {} kPa", pressure_pa * 1e-3),
            Stage::Repose => write!(f, "angle of repose"),
        }
    }
}

/// The soil parameters derived from the tests (the fields of a soil file).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Derived {
    /// Cohesion c, Pa (Mohr–Coulomb on the peak strengths).
    pub cohesion_pa: f64,
    /// Angle of internal friction φ, degrees.
    pub friction_angle_deg: f64,
    /// Shear deformation modulus K, m (eq 4 on the pooled rising branches).
    pub shear_modulus_k_m: f64,
    /// Cohesive modulus kc, N/m^(n+1).
    pub kc: f64,
    /// Frictional modulus kφ, N/m^(n+2).
    pub kphi: f64,
    /// Exponent n, dimensionless.
    pub n: f64,
    /// Interior bulk density of the wider plate's bed, kg/m³.
    pub bulk_density_kg_m3: f64,
    /// K_r of Wong's hump: residual over peak shear stress (mean over the tests), dimensionless.
    pub residual_ratio: f64,
    /// K_w of Wong's hump: shear displacement at the peak (mean over the tests), m.
    pub peak_shear_displacement_m: f64,
    /// Angle of repose, degrees (not a soil-file field: the calibration check of Table 1).
    pub angle_of_repose_deg: f64,
}

/// The fits behind [`Derived`], with their residuals.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fits {
    /// Bekker's relation on both plates.
    pub bekker: BekkerFit,
    /// The Mohr–Coulomb line on the peak strengths.
    pub mohr_coulomb: MohrCoulombFit,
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
    /// The shear box the shear curves were measured in.
    pub box_spec: ShearBox,
    /// Shear stress–displacement, one per normal stress.
    pub shear_box: Vec<ShearCurve>,
    /// The repose test's surface profile and angle.
    pub repose: Repose,
}

/// Wall-clock time of each test on this machine, s.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WallTimes {
    /// Each plate: fill and penetration.
    pub plates_s: Vec<f64>,
    /// Filling the shear box.
    pub shear_fill_s: f64,
    /// Each shear test.
    pub shear_s: Vec<f64>,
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
    /// Mean particle radius, m.
    pub particle_radius_m: f64,
    /// Particles in each plate's bin, the shear box and the repose column.
    pub particles: Vec<usize>,
    /// Wall-clock time of the whole run, s.
    pub wall_s: f64,
    /// Wall-clock time of each test, s.
    pub wall_by_test: WallTimes,
}

impl SoilTest {
    /// The tests with particles `scale` times Table 1's 3 mm radius.
    pub fn at_scale(scale: f64) -> Result<Self, ParamError> {
        Ok(Self {
            coarse_graining: CoarseGraining::table1(scale)?,
            plates: PLATE_WIDTHS_M
                .iter()
                .map(|&b| PlateTest::for_width(b))
                .collect::<Result<_, _>>()?,
            shear_box: ShearBox::STANDARD,
            shear_pressures_pa: SHEAR_PRESSURES_PA.to_vec(),
            plate_interaction: Interaction::TABLE1_PARTICLE_RUBBER,
        })
    }

    /// The stages in the order [`Self::run`] runs them.
    pub fn stages(&self) -> Vec<Stage> {
        let mut s: Vec<Stage> = self
            .plates
            .iter()
            .map(|p| Stage::Plate { width_m: p.width_m })
            .collect();
        s.push(Stage::ShearFill);
        s.extend(
            self.shear_pressures_pa
                .iter()
                .map(|&p| Stage::Shear { pressure_pa: p }),
        );
        s.push(Stage::Repose);
        s
    }

    /// Runs every test one after the other (each DEM world is parallel itself), telling
    /// `progress` each stage as it starts, and derives the soil.
    pub fn run(&self, progress: &mut dyn FnMut(Stage)) -> Result<SoilTestReport, ParamError> {
        let start = Instant::now();
        let radius = self.coarse_graining.radius();
        let params = |bin: &BinSpec| DemParams::table1(bin.min_radius());
        let mut particles = Vec::new();
        let (mut plates, mut plates_s) = (Vec::new(), Vec::new());
        let (mut density, mut widest) = (f64::NAN, 0.0);
        for (k, test) in self.plates.iter().enumerate() {
            progress(Stage::Plate {
                width_m: test.width_m,
            });
            let t = Instant::now();
            let bin = test.bin(radius, 1 + k as u64);
            let bed = fill(&bin, params(&bin)?)?;
            particles.push(bed.world.particles.len());
            plates.push(press(&bed, test, &self.plate_interaction)?);
            plates_s.push(t.elapsed().as_secs_f64());
            // The widest plate's bed is the largest: its interior density is the best estimate.
            if test.width_m > widest {
                widest = test.width_m;
                density = bulk_density(&bed);
            }
        }
        progress(Stage::ShearFill);
        let t = Instant::now();
        let bin = self.shear_box.bin(radius, 11);
        let bed = fill(&bin, params(&bin)?)?;
        particles.push(bed.world.particles.len());
        let shear_fill_s = t.elapsed().as_secs_f64();
        let (mut shears, mut shear_s) = (Vec::new(), Vec::new());
        for &p in &self.shear_pressures_pa {
            progress(Stage::Shear { pressure_pa: p });
            let t = Instant::now();
            shears.push(shear(&bed, &self.shear_box, p)?);
            shear_s.push(t.elapsed().as_secs_f64());
        }
        progress(Stage::Repose);
        let t = Instant::now();
        let side = REPOSE_COLUMN_DIAMETERS * 2.0 * radius;
        let column = BinSpec {
            length_m: side,
            width_m: side,
            depth_m: side,
            ..self.shear_box.bin(radius, 21)
        };
        let repose = angle_of_repose(&column, params(&column)?, REPOSE_COLLAPSE_S)?;
        particles.push(repose.particles);
        let repose_s = t.elapsed().as_secs_f64();
        let tests = Curves {
            plate_sinkage: plates,
            box_spec: self.shear_box,
            shear_box: shears,
            repose,
        };
        let fits = fit_all(&tests)?;
        Ok(SoilTestReport {
            derived: Derived {
                cohesion_pa: fits.mohr_coulomb.cohesion_pa,
                friction_angle_deg: fits.mohr_coulomb.friction_angle_rad.to_degrees(),
                shear_modulus_k_m: fits.k_eq4_m,
                kc: fits.bekker.kc,
                kphi: fits.bekker.kphi,
                n: fits.bekker.n,
                bulk_density_kg_m3: density,
                residual_ratio: fits.residual_ratio,
                peak_shear_displacement_m: fits.peak_shear_displacement_m,
                angle_of_repose_deg: tests.repose.angle_deg,
            },
            fits,
            tests,
            scale: self.coarse_graining.scale,
            particle_radius_m: radius,
            particles,
            wall_s: start.elapsed().as_secs_f64(),
            wall_by_test: WallTimes {
                plates_s,
                shear_fill_s,
                shear_s,
                repose_s,
            },
        })
    }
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
    let bekker = fit::bekker(&plates)?;
    let strengths: Vec<(f64, f64)> = tests
        .shear_box
        .iter()
        .map(|c| (c.normal_pa, c.peak_pa))
        .collect();
    let mohr_coulomb = fit::mohr_coulomb(&strengths)?;
    let branches: Vec<Vec<(f64, f64)>> = tests
        .shear_box
        .iter()
        .map(ShearCurve::rising_branch)
        .collect();
    let k_eq4_by_test_m = tests
        .shear_box
        .iter()
        .zip(&branches)
        .map(|(c, b)| fit::shear_modulus_eq4(b, c.peak_pa))
        .collect::<Result<Vec<_>, _>>()?;
    let k_least_squares_by_test = branches
        .iter()
        .map(|b| fit::janosi(b))
        .collect::<Result<Vec<_>, _>>()?;
    let pooled: Vec<(f64, f64)> = tests
        .shear_box
        .iter()
        .zip(&branches)
        .flat_map(|(c, b)| b.iter().map(move |&(j, t)| (j, t / c.peak_pa)))
        .collect();
    let normalised: Vec<Vec<(f64, f64)>> =
        tests.shear_box.iter().map(ShearCurve::normalised).collect();
    let hump_by_test = normalised
        .iter()
        .map(|c| fit::hump(c))
        .collect::<Result<Vec<_>, _>>()?;
    let residual_ratio_by_test: Vec<f64> = tests
        .shear_box
        .iter()
        .map(|c| c.residual_pa() / c.peak_pa)
        .collect();
    let tests_n = tests.shear_box.len().max(1) as f64;
    Ok(Fits {
        residual_ratio: residual_ratio_by_test.iter().sum::<f64>() / tests_n,
        peak_shear_displacement_m: tests
            .shear_box
            .iter()
            .map(|c| c.peak_displacement_m)
            .sum::<f64>()
            / tests_n,
        residual_ratio_by_test,
        hump: fit::hump(&normalised.concat())?,
        hump_by_test,
        bekker,
        mohr_coulomb,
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
                "uatv soil-test --dem --scale {}: virtual plate-sinkage, direct-shear and \
                 density tests on the paper's Table 1 DEM sand",
                self.scale
            ),
            cohesion_pa: d.cohesion_pa,
            friction_angle_deg: d.friction_angle_deg,
            shear_modulus_k_m: d.shear_modulus_k_m,
            kc: d.kc,
            kphi: d.kphi,
            n: d.n,
            bulk_density_kg_m3: d.bulk_density_kg_m3,
            hump_shear: Some(HumpShear {
                residual_ratio: d.residual_ratio,
                peak_displacement_m: d.peak_shear_displacement_m,
            }),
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
        let normals: Vec<String> = self
            .tests
            .shear_box
            .iter()
            .map(|c| format!("{:.1}", c.normal_pa * 1e-3))
            .collect();
        let bound = |b: bool| if b { " (on its bound c >= 0)" } else { "" };
        let header = format!(
            "# Written by `uatv soil-test --dem --scale {scale}`: virtual soil tests on the paper's Table 1\n\
             # DEM sand (Hertz–Mindlin, no cohesion), particles {r:.1} mm ({scale} × 3 mm), {wall:.0} s wall.\n\
             # c, phi: direct shear box {side} m, Mohr–Coulomb line on the peak strengths at normal\n\
             #   stresses {normals} kPa; rms residual {mc_rms:.0} Pa{c_bound}.\n\
             # K: the paper's eq 4 on the rising branches (each over its peak), pooled; least-squares\n\
             #   Janosi–Hanamoto on the same points gives {k_ls:.2} mm (rms {k_ls_rms:.3} of the peak).\n\
             # hump_shear: Wong's hump-shaped curve read off the box curves (sheared to {travel:.0} mm) as he\n\
             #   reads it: K_r = residual (mean tau over the last quarter) / peak, by test {krs}; K_w = the\n\
             #   peak's displacement, by test {kws} mm; both averaged. Least squares on the whole curves\n\
             #   gives K_r {h_kr:.2}, K_w {h_kw:.1} mm (rms {h_rms:.3} of the peak{h_bound}).\n\
             # kc, kphi, n: plate sinkage, plates {plates},\n\
             #   sinkage from first contact, least squares in pressure on both plates: rms residual {b_rms:.0} Pa\n\
             #   ({b_rel:.1} % of the mean pressure){b_bound}.\n\
             # Bulk density: interior of the {bw} m plate's settled bin. Angle of repose {repose:.1} deg.\n\
             # Regenerate with the command above; do not edit by hand.\n",
            scale = self.scale,
            r = self.particle_radius_m * 1e3,
            wall = self.wall_s,
            side = self.tests.box_spec.side_m,
            normals = normals.join(", "),
            mc_rms = f.mohr_coulomb.rms_pa,
            c_bound = bound(f.mohr_coulomb.cohesion_on_bound),
            k_ls = f.k_least_squares.k_m * 1e3,
            k_ls_rms = f.k_least_squares.rms_pa,
            plates = widths.join(" and "),
            travel = self.tests.box_spec.travel_m * 1e3,
            h_rms = f.hump.rms,
            h_bound = if f.hump.on_bound { " (on a bound)" } else { "" },
            krs = f
                .residual_ratio_by_test
                .iter()
                .map(|k| format!("{k:.2}"))
                .collect::<Vec<_>>()
                .join(", "),
            kws = self
                .tests
                .shear_box
                .iter()
                .map(|c| format!("{:.0}", c.peak_displacement_m * 1e3))
                .collect::<Vec<_>>()
                .join(", "),
            h_kr = f.hump.residual_ratio,
            h_kw = f.hump.peak_displacement_m * 1e3,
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
