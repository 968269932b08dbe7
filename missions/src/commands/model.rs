//! `uatv model`: the full single-track breakdown.

use clap::Args;
use serde::Serialize;
use terrain::performance::{self, Operating, TractionBreakdown};
use terrain::{Soil, TrackGeometry, resistance};
use vehicle_models::{TRACK_WEIGHT_N, TrackDesign};

use super::{SoilArgs, print_json};
use crate::error::Error;

/// Track geometry: a named design, optionally with dimensions overridden.
#[derive(Debug, Clone, Args)]
pub struct TrackArgs {
    /// Start from a paper design: pre, mid or post.
    #[arg(long, default_value = "post")]
    pub design: String,
    /// Track width b, mm.
    #[arg(long, value_parser = super::range(1.0, 5000.0, "mm"))]
    pub width_mm: Option<f64>,
    /// Ground contact length L, mm.
    #[arg(long, value_parser = super::range(1.0, 20000.0, "mm"))]
    pub length_mm: Option<f64>,
    /// Grouser height h, mm.
    #[arg(long, value_parser = super::range(0.0, 500.0, "mm"))]
    pub grouser_height_mm: Option<f64>,
    /// Grouser spacing l, mm.
    #[arg(long, value_parser = super::range(1.0, 2000.0, "mm"))]
    pub spacing_mm: Option<f64>,
    /// V-shaped grouser angle α, degrees.
    #[arg(long, value_parser = super::range(0.0, 89.0, "deg"))]
    pub v_angle_deg: Option<f64>,
    /// Grouser base length d, mm; default: the calibrated value.
    #[arg(long, value_parser = super::range(0.0, 2000.0, "mm (at most the spacing)"))]
    pub grouser_base_mm: Option<f64>,
}

impl TrackArgs {
    /// The validated geometry; `default_base_m` is used when `--grouser-base-mm` is absent.
    pub fn geometry(&self, default_base_m: f64) -> Result<TrackGeometry, Error> {
        let d = TrackDesign::by_name(&self.design).ok_or_else(|| {
            Error::Usage(format!(
                "--design `{}`: allowed values are pre, mid, post",
                self.design
            ))
        })?;
        Ok(TrackGeometry::from_mm_deg(
            self.width_mm.unwrap_or(d.width_mm),
            self.length_mm.unwrap_or(d.length_mm),
            self.grouser_height_mm.unwrap_or(d.grouser_height_mm),
            self.spacing_mm.unwrap_or(d.grouser_spacing_mm),
            self.v_angle_deg.unwrap_or(d.v_angle_deg),
            self.grouser_base_mm.unwrap_or(default_base_m * 1e3),
        )?)
    }
}

/// Flags of `uatv model`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct ModelArgs {
    #[command(flatten)]
    track: TrackArgs,
    #[command(flatten)]
    soil: SoilArgs,
    /// Weight carried by the track W, N.
    #[arg(long, default_value_t = TRACK_WEIGHT_N, value_parser = super::range(1e-3, 1e8, "N"))]
    load_n: f64,
    /// Slip i (0–1); default: the calibrated operating slip.
    #[arg(long, value_parser = super::range(0.0, 1.0, ""))]
    slip: Option<f64>,
    /// Slope θ, degrees.
    #[arg(long, default_value_t = 0.0, value_parser = super::range(-85.0, 85.0, "deg"))]
    slope_deg: f64,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

/// Every input the model used, in SI.
#[derive(Debug, Serialize)]
pub struct ModelInputs {
    /// Soil name.
    pub soil_name: String,
    /// c, Pa.
    pub cohesion_pa: f64,
    /// φ, rad.
    pub friction_angle_rad: f64,
    /// K, m.
    pub shear_modulus_k_m: f64,
    /// The shear stress–displacement curve the model used (Janosi–Hanamoto K, or Wong's hump).
    pub mobilisation: terrain::shear::Mobilisation,
    /// kc, N/m^(n+1).
    pub kc: f64,
    /// kφ, N/m^(n+2).
    pub kphi: f64,
    /// n.
    pub n: f64,
    /// γ, N/m³.
    pub unit_weight_n_m3: f64,
    /// b, m.
    pub width_m: f64,
    /// L, m.
    pub length_m: f64,
    /// h, m.
    pub grouser_height_m: f64,
    /// l, m.
    pub grouser_spacing_m: f64,
    /// α, rad.
    pub v_angle_rad: f64,
    /// d, m.
    pub grouser_base_m: f64,
    /// W, N.
    pub load_n: f64,
    /// i.
    pub slip: f64,
    /// θ, rad.
    pub slope_rad: f64,
    /// f.
    pub rolling_coefficient: f64,
}

impl ModelInputs {
    /// Collects the inputs of one evaluation.
    pub fn new(soil: &Soil, g: &TrackGeometry, op: &Operating) -> Self {
        Self {
            soil_name: soil.name().to_string(),
            cohesion_pa: soil.cohesion(),
            friction_angle_rad: soil.friction_angle(),
            shear_modulus_k_m: soil.shear_modulus_k(),
            mobilisation: soil.mobilisation(),
            kc: soil.kc(),
            kphi: soil.kphi(),
            n: soil.n(),
            unit_weight_n_m3: soil.unit_weight(),
            width_m: g.width_m,
            length_m: g.length_m,
            grouser_height_m: g.grouser.height_m,
            grouser_spacing_m: g.grouser.spacing_m,
            v_angle_rad: g.grouser.v_angle_rad,
            grouser_base_m: g.grouser.base_m,
            load_n: op.weight_n,
            slip: op.slip,
            slope_rad: op.slope_rad,
            rolling_coefficient: resistance::ROLLING_COEFFICIENT,
        }
    }
}

#[derive(Debug, Serialize)]
struct ModelReport {
    inputs: ModelInputs,
    #[serde(flatten)]
    breakdown: TractionBreakdown,
    max_gradability_deg: f64,
}

/// Runs `uatv model`.
pub fn run(args: &ModelArgs) -> Result<(), Error> {
    let cal = args.soil.resolve()?;
    let geometry = args.track.geometry(cal.grouser_base_m)?;
    let slip = args.slip.unwrap_or(cal.operating_slip);
    let op = Operating::new(args.load_n, slip, args.slope_deg.to_radians())?;
    crate::validity::check_soil_carries(
        &cal.soil,
        &args
            .soil
            .soil
            .as_deref()
            .map_or("the calibrated soil".into(), |s| format!("--soil {s}")),
        &geometry,
        args.load_n,
        crate::validity::shipped_clearance_m(),
    )?;
    let breakdown = performance::evaluate(&cal.soil, &geometry, &op);
    let grade = performance::max_gradability(&cal.soil, &geometry, args.load_n, slip)?;
    let report = ModelReport {
        inputs: ModelInputs::new(&cal.soil, &geometry, &op),
        breakdown,
        max_gradability_deg: grade.to_degrees(),
    };
    if args.json {
        return print_json(&report);
    }
    let b = &report.breakdown;
    crate::say!(
        "track {} (b {:.0} mm, L {:.0} mm, h {:.2} mm, l {:.1} mm, V {:.1}°, d {:.1} mm) on {} at slip {:.3}, W {:.0} N, slope {:.1}°",
        args.track.design,
        geometry.width_m * 1e3,
        geometry.length_m * 1e3,
        geometry.grouser.height_m * 1e3,
        geometry.grouser.spacing_m * 1e3,
        geometry.grouser.v_angle_rad.to_degrees(),
        geometry.grouser.base_m * 1e3,
        cal.soil.name(),
        slip,
        args.load_n,
        args.slope_deg
    );
    for (name, v, unit) in [
        ("ground pressure p (eq 19)", b.p_pa, "Pa"),
        ("sinkage z (eq 1)", b.z_m * 1e3, "mm"),
        ("F1 base shear (eq 21)", b.f1_n, "N"),
        ("F2 grouser thrust (eq 22)", b.f2_n, "N"),
        ("F3 flank shear (eq 23)", b.f3_n, "N"),
        ("H soil thrust (eq 24)", b.h_n, "N"),
        ("bulldozing (eq 26)", b.bulldozing_n, "N"),
        ("compaction (eq 27)", b.compaction_n, "N"),
        ("rolling W f cos θ", b.rolling_n, "N"),
        ("grade W sin θ", b.grade_n, "N"),
        ("drawbar pull (eq 28)", b.drawbar_pull_n, "N"),
        ("max gradability", report.max_gradability_deg, "deg"),
    ] {
        crate::say!("  {name:<28} {v:>12.3} {unit}");
    }
    Ok(())
}
