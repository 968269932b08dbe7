//! `uatv shoe`: single-shoe soil thrust (eqs 8–18) and the paper's Table 2 matrix.

use clap::Args;
use serde::Serialize;
use terrain::grouser::{self, ShoeThrust};
use terrain::shoe_plate::{self, DEFAULT_READING, PlateThrust, Reading};
use terrain::{Soil, TrackGeometry};

use super::{SoilArgs, print_json};
use crate::error::Error;
use crate::table2::{self, Table2Row};

/// Flags of `uatv shoe`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct ShoeArgs {
    /// Shoe width b, mm.
    #[arg(long, default_value_t = table2::SHOE_WIDTH_MM, value_parser = super::range(1.0, 5000.0, "mm"))]
    width_mm: f64,
    /// Grouser height h, mm.
    #[arg(long, default_value_t = 15.0, value_parser = super::range(0.0, 500.0, "mm"))]
    grouser_height_mm: f64,
    /// Shoe pitch = grouser spacing l, mm.
    #[arg(long, default_value_t = 100.0, value_parser = super::range(1.0, 2000.0, "mm"))]
    spacing_mm: f64,
    /// V-shaped angle α, degrees (0 = straight grouser).
    #[arg(long, default_value_t = 0.0, value_parser = super::range(0.0, 89.0, "deg"))]
    v_angle_deg: f64,
    /// Grouser base length d, mm; default: the calibrated value.
    #[arg(long, value_parser = super::range(0.0, 2000.0, "mm (at most the spacing)"))]
    grouser_base_mm: Option<f64>,
    /// Vertical load on the shoe, N.
    #[arg(long, conflicts_with = "pressure_kpa", value_parser = super::range(0.0, 1e6, "N"))]
    load_n: Option<f64>,
    /// Vertical load as base pressure, kPa (load = p·b·l).
    #[arg(long, value_parser = super::range(0.0, 1e4, "kPa"))]
    pressure_kpa: Option<f64>,
    /// Slip i: shear displacement j = i·x along the shoe. 1.0 (default) is a shoe dragged
    /// over undisturbed soil, the soil-bin test.
    #[arg(long, default_value_t = 1.0, value_parser = super::range(0.0, 1.0, ""))]
    slip: f64,
    #[command(flatten)]
    soil: SoilArgs,
    /// Model the shoe as a plate this long, mm, carrying round(L/l) grousers l apart
    /// (`terrain::shoe_plate`), in each reading (printed eq 2, vertical equilibrium, and
    /// equilibrium with the tip-plane failure), beside the one-pitch shoe.
    #[arg(long, value_parser = super::range(1.0, 10000.0, "mm"))]
    plate_mm: Option<f64>,
    /// Run the paper's Table 2 matrix instead of one shoe.
    #[arg(long)]
    table2: bool,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// T1..T5 of one shoe.
#[derive(Debug, Serialize)]
pub struct Terms {
    /// T1, N.
    pub t1: f64,
    /// T2, N.
    pub t2: f64,
    /// T3 + T4, N.
    pub t3_t4: f64,
    /// T5, N.
    pub t5: f64,
}

#[derive(Debug, Serialize)]
struct ShoeReport {
    thrust_n: f64,
    terms: Terms,
    pressure_pa: f64,
    sinkage_m: f64,
    load_n: f64,
    equilibrium_load_n: f64,
    slip: f64,
    geometry: TrackGeometry,
    soil: String,
    /// The plate readings, with `--plate-mm`.
    #[serde(skip_serializing_if = "Option::is_none")]
    plate: Option<PlateReport>,
}

/// A plate of `--plate-mm` in every reading.
#[derive(Debug, Serialize)]
struct PlateReport {
    length_mm: f64,
    /// The reading `thrust_n` reports.
    default_reading: Reading,
    /// Its thrust, N.
    thrust_n: f64,
    readings: Vec<PlateThrust>,
}

fn plate_report(
    soil: &Soil,
    shoe: &TrackGeometry,
    length_mm: f64,
    load_n: f64,
    slip: f64,
) -> Result<PlateReport, Error> {
    let g = TrackGeometry::new(shoe.width_m, length_mm * 1e-3, shoe.grouser)?;
    let readings: Vec<PlateThrust> = Reading::ALL
        .iter()
        .map(|&r| shoe_plate::plate_thrust(soil, &g, load_n, slip, r))
        .collect();
    let thrust_n = readings
        .iter()
        .find(|t| t.reading == DEFAULT_READING)
        .map_or(f64::NAN, |t| t.thrust_n);
    Ok(PlateReport {
        length_mm,
        default_reading: DEFAULT_READING,
        thrust_n,
        readings,
    })
}

#[derive(Debug, Serialize)]
struct Table2Report {
    soil: String,
    slip: f64,
    shoe_width_mm: f64,
    grouser_base_mm: f64,
    rows: Vec<Table2Result>,
}

#[derive(Debug, Serialize)]
struct Table2Result {
    #[serde(flatten)]
    row: Table2Row,
    model_thrust_n: f64,
    terms: Terms,
    /// The plate readings, with `--plate-mm`.
    #[serde(skip_serializing_if = "Option::is_none")]
    plate: Option<PlateReport>,
}

fn terms(t: &ShoeThrust) -> Terms {
    Terms {
        t1: t.t1,
        t2: t.t2,
        t3_t4: t.t3_t4,
        t5: t.t5,
    }
}

/// Analytic thrust of one Table 2 row for a one-pitch shoe of width `width_mm` and base
/// `base_mm`, and the shoe.
pub fn table2_thrust(
    soil: &Soil,
    row: &Table2Row,
    width_mm: f64,
    base_mm: f64,
    slip: f64,
) -> Result<(ShoeThrust, TrackGeometry), Error> {
    let shoe = TrackGeometry::from_mm_deg(
        width_mm,
        row.grouser_spacing_mm,
        row.grouser_height_mm,
        row.grouser_spacing_mm,
        row.v_angle_deg,
        base_mm,
    )?;
    Ok((grouser::shoe_thrust(soil, &shoe, row.load_n, slip), shoe))
}

fn check_slip(slip: f64) -> Result<(), Error> {
    terrain::error::check_range("shoe", "slip", slip, 0.0, 1.0, "")?;
    Ok(())
}

/// Runs `uatv shoe`.
pub fn run(args: &ShoeArgs) -> Result<(), Error> {
    let cal = args.soil.resolve()?;
    check_slip(args.slip)?;
    let mut base_mm = args.grouser_base_mm.unwrap_or(cal.grouser_base_m * 1e3);
    if args.table2 {
        if args.grouser_base_mm.is_none() {
            let fits = table2::largest_grouser_base_mm();
            if fits < base_mm {
                eprintln!(
                    "note: grouser base d limited from the calibrated {base_mm:.1} mm to {fits:.1} mm, \
                     the largest whose V-grouser footprint d/cos α fits every Table 2 pitch"
                );
                base_mm = fits;
            }
        }
        let rows = table2::ROWS
            .iter()
            .map(|row| {
                let (t, shoe) = table2_thrust(&cal.soil, row, args.width_mm, base_mm, args.slip)?;
                let plate = args
                    .plate_mm
                    .map(|l| plate_report(&cal.soil, &shoe, l, row.load_n, args.slip))
                    .transpose()?;
                Ok(Table2Result {
                    row: *row,
                    model_thrust_n: t.thrust_n,
                    terms: terms(&t),
                    plate,
                })
            })
            .collect::<Result<Vec<_>, Error>>()?;
        let report = Table2Report {
            soil: cal.soil.name().into(),
            slip: args.slip,
            shoe_width_mm: args.width_mm,
            grouser_base_mm: base_mm,
            rows,
        };
        if args.json {
            return print_json(&report);
        }
        crate::say!(
            "Table 2 on {} (shoe width {} mm, d {:.1} mm, slip {})",
            report.soil,
            args.width_mm,
            base_mm,
            args.slip
        );
        let plate_head = args.plate_mm.map_or(String::new(), |l| {
            let names: Vec<String> = Reading::ALL
                .iter()
                .map(|r| format!("{}/N", r.name()))
                .collect();
            format!("  plate {l} mm: {}", names.join(" "))
        });
        crate::say!(
            "  set              h/mm  V/deg  l/mm  load/N   T1/N    T2/N  T3+T4/N   T5/N  thrust/N{plate_head}"
        );
        for r in &report.rows {
            let plate = r.plate.as_ref().map_or(String::new(), |p| {
                let t: Vec<String> = p
                    .readings
                    .iter()
                    .map(|t| format!("{:>11.1}", t.thrust_n))
                    .collect();
                format!("  {:>5} {}", "", t.join(" "))
            });
            crate::say!(
                "  {:<16} {:>4} {:>6} {:>5} {:>7} {:>7.1} {:>7.1} {:>7.1} {:>7.1} {:>8.1}{plate}",
                r.row.set,
                r.row.grouser_height_mm,
                r.row.v_angle_deg,
                r.row.grouser_spacing_mm,
                r.row.load_n,
                r.terms.t1,
                r.terms.t2,
                r.terms.t3_t4,
                r.terms.t5,
                r.model_thrust_n
            );
        }
        return Ok(());
    }
    let shoe = TrackGeometry::from_mm_deg(
        args.width_mm,
        args.spacing_mm,
        args.grouser_height_mm,
        args.spacing_mm,
        args.v_angle_deg,
        base_mm,
    )?;
    let load_n = match (args.load_n, args.pressure_kpa) {
        (Some(w), _) => w,
        (None, Some(p)) => p * 1e3 * shoe.contact_area(),
        (None, None) => 1000.0,
    };
    terrain::error::check_range("shoe", "load_n", load_n, 0.0, 1e7, "N")?;
    let t = grouser::shoe_thrust(&cal.soil, &shoe, load_n, args.slip);
    let plate = args
        .plate_mm
        .map(|l| plate_report(&cal.soil, &shoe, l, load_n, args.slip))
        .transpose()?;
    let report = ShoeReport {
        thrust_n: t.thrust_n,
        terms: terms(&t),
        pressure_pa: t.pressure_pa,
        sinkage_m: t.sinkage_m,
        load_n,
        equilibrium_load_n: t.equilibrium_load_n,
        slip: args.slip,
        geometry: shoe,
        soil: cal.soil.name().into(),
        plate,
    };
    if args.json {
        return print_json(&report);
    }
    crate::say!(
        "shoe b {} mm, l {} mm, h {} mm, V {}°, d {:.1} mm, load {:.0} N on {} at slip {}",
        args.width_mm,
        args.spacing_mm,
        args.grouser_height_mm,
        args.v_angle_deg,
        base_mm,
        load_n,
        report.soil,
        args.slip
    );
    for (name, v) in [
        ("T1 shoe base (eq 8)", t.t1),
        ("T2 grouser base (eq 9)", t.t2),
        ("T3+T4 sides (eq 13)", t.t3_t4),
        ("T5 passive (eq 17)", t.t5),
        ("T soil thrust (eq 18)", t.thrust_n),
    ] {
        crate::say!("  {name:<24} {v:>10.2} N");
    }
    if let Some(p) = &report.plate {
        crate::say!(
            "plate {} mm with {} grousers (default reading: {})",
            p.length_mm,
            p.readings[0].grousers,
            p.default_reading.name()
        );
        crate::say!(
            "  {:<12} {:>9} {:>9} {:>8} {:>8} {:>8} {:>8} {:>8} {:>9} {:>9}",
            "reading",
            "p_base/kPa",
            "p_tip/kPa",
            "z/mm",
            "T1/N",
            "T2/N",
            "T3+T4/N",
            "T5/N",
            "T/N",
            "carried/N"
        );
        for t in &p.readings {
            crate::say!(
                "  {:<12} {:>9.2} {:>9.2} {:>8.2} {:>8.1} {:>8.1} {:>8.1} {:>8.1} {:>9.1} {:>9.1}",
                t.reading.name(),
                t.base_pressure_pa * 1e-3,
                t.grouser_base_pressure_pa * 1e-3,
                t.sinkage_m * 1e3,
                t.t1,
                t.t2,
                t.t3_t4,
                t.t5,
                t.thrust_n,
                t.carried_load_n
            );
        }
    }
    Ok(())
}
