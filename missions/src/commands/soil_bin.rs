//! `uatv soil-bin`: the DEM soil bin and single-shoe drag test (paper §3.1–3.3), side by
//! side with the analytic shoe model (eqs 8–18). All physics lives in `terrain::dem`.

use std::fmt::Write as _;
use std::ops::ControlFlow;
use std::path::PathBuf;

use clap::Args;
use recording::dem_sink::{DemRecorders, ShoeSample};
use serde::Serialize;
use terrain::dem::rigs::shoe::{GROUSER_THICKNESS_M, ShoeSpec};
use terrain::dem::rigs::shoe_drag::{
    DragCampaign, DragRecord, DragSample, DragTest, ForceParts, QUICK_SCALE, Timeline,
};
use terrain::shoe_plate::{self, PlateThrust, Reading};
use terrain::{Soil, TrackGeometry, grouser};

use super::print_json;
use super::record_args::{RecordArgs, print_live, print_written};
use crate::error::Error;
use crate::output::{create_dir, write_file};
use crate::plot::{self, Chart, Series};
use crate::table2;

/// Flags of `uatv soil-bin`.
#[derive(Args, Debug)]
pub struct SoilBinArgs {
    /// Run the DEM soil bin (required: the analytic model alone is `uatv shoe`).
    #[arg(long)]
    pub dem: bool,
    /// Drag every shoe of the paper's Table 2 instead of the one given by the shoe flags.
    #[arg(long)]
    pub table2: bool,
    /// Quick mode: 7.5 mm particles (2.5× coarse-grained; `--scale` for others) in a 0.4 ×
    /// 0.34 × 0.1 m bin on a 0.5 s timeline, seconds per shoe. Without it: the paper's 2.5 × 1 ×
    /// 0.2 m bin and 2 s timeline.
    #[arg(long)]
    pub quick: bool,
    /// Particle size over the paper's 3 mm (coarse graining; default 2.5 with `--quick`, where
    /// the bed must be four grains deep and four grains wider than the shoe, so at most 2.5 for
    /// the 280 mm shoe; else 1, the paper's ~2.7 million particles, hours per shoe; the cost
    /// grows about as scale⁻⁴).
    #[arg(long, value_parser = super::range(1.0, 20.0, "(× the paper's 3 mm particle)"))]
    pub scale: Option<f64>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// Shoe width b, mm (the paper does not give it; Table 4's 280 mm track).
    #[arg(long, default_value_t = table2::SHOE_WIDTH_MM, value_parser = super::range(1.0, 5000.0, "mm"))]
    pub width_mm: f64,
    /// Grouser height h, mm.
    #[arg(long, default_value_t = 15.0, value_parser = super::range(0.0, 500.0, "mm"))]
    pub grouser_height_mm: f64,
    /// Grouser spacing l = shoe pitch, mm.
    #[arg(long, default_value_t = 100.0, value_parser = super::range(1.0, 2000.0, "mm"))]
    pub spacing_mm: f64,
    /// V-shaped angle α, degrees (0 = straight grouser).
    #[arg(long, default_value_t = 0.0, value_parser = super::range(0.0, 80.0, "deg"))]
    pub v_angle_deg: f64,
    /// Vertical load on the shoe, N.
    #[arg(long, default_value_t = 1000.0, value_parser = super::range(0.0, 1e6, "N"))]
    pub load_n: f64,
    /// Drag plates of this length, mm, each carrying round(L / l) grousers l apart, instead
    /// of one-pitch shoes (e.g. 200 for Table 2's spacing set at a fixed shoe length, as in
    /// `terrain/tests/dem_soil_bin.rs`; the bin must hold the plate and its travel).
    #[arg(long, value_parser = super::range(1.0, 10000.0, "mm"))]
    pub plate_mm: Option<f64>,
    /// Packings: drag every shoe through this many independently packed beds (generator
    /// seeds 1…N) and report the mean over them with the spread between packings (one bed's
    /// drag moves by about ±10 % from one packing to the next). Not with recordings.
    #[arg(long, default_value_t = 1, value_parser = super::range(1u64, 32, "(packed beds)"))]
    pub packings: u64,
    /// Soil of the analytic shoe beside the DEM (a preset or a soil TOML file; e.g. `dem-sand`,
    /// the DEM sand's own measured parameters); default: the calibrated beach sand.
    #[arg(long)]
    pub soil: Option<String>,
    /// Directory for `thrust_vs_time.csv` and `thrust_vs_time.png`.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Recordings of each drag test (`FILE.shoe<k>.rrd` with `--table2`): particles coloured
    /// by speed, the shoe, thrust, vertical reaction and sinkage.
    #[command(flatten)]
    pub record: RecordArgs,
}

/// One shoe: its geometry, load and the two thrusts.
#[derive(Debug, Serialize)]
struct Row {
    grouser_height_mm: f64,
    grouser_spacing_mm: f64,
    grousers: usize,
    v_angle_deg: f64,
    load_n: f64,
    /// Mean steady thrust over the packings, N.
    dem_thrust_n: f64,
    /// Standard deviation of the thrust samples in the steady window, mean over the packings, N.
    dem_thrust_std_n: f64,
    /// Steady thrust in each packing (seeds 1…N), N.
    dem_thrust_by_packing_n: Vec<f64>,
    /// Sample standard deviation of the steady thrust between packings, N (0 for one).
    dem_thrust_packing_sd_n: f64,
    /// Mean steady vertical reaction over the packings, N.
    dem_vertical_n: f64,
    /// Sinkage at the end of the drag, mean over the packings, mm.
    dem_final_sinkage_mm: f64,
    /// The steady thrust split by the part of the shoe it acts on (leading face, the other
    /// grousers' fronts, rears, the plate's underside, the grouser tips, flanks, top), mean
    /// over the packings, N.
    dem_thrust_parts_n: ForceParts,
    /// The steady vertical reaction split the same way (what carries the load), N.
    dem_vertical_parts_n: ForceParts,
    /// The analytic thrust the DEM is set against, N: with `--plate-mm` the plate model
    /// (`terrain::shoe_plate`) in its default reading, else the one-pitch shoe (eqs 8–18).
    analytic_thrust_n: f64,
    /// A plate as n one-pitch shoes each carrying W/n, n·T(W/n), N.
    per_pitch_thrust_n: f64,
    /// The plate model in every reading (printed, equilibrium, tip-plane), with `--plate-mm`.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    plate: Vec<PlateThrust>,
}

#[derive(Debug, Serialize)]
struct Report {
    rows: Vec<Row>,
    bulk_density_kg_m3: f64,
    gross_bulk_density_kg_m3: f64,
    mode: &'static str,
    /// Independently packed beds every shoe was dragged through.
    packings: u64,
    /// Particles in the first packing's bed.
    particles: usize,
    particle_radius_mm: f64,
    /// The bin's length, width and depth, m (lengthened for the longest shoe).
    bin_m: [f64; 3],
    coarse_graining_scale: f64,
    time_step_s: f64,
    shoe_width_mm: f64,
    /// Plate length with `--plate-mm`, mm (absent: one-pitch shoes).
    #[serde(skip_serializing_if = "Option::is_none")]
    plate_mm: Option<f64>,
    timeline: Timeline,
    model_soil: String,
    model_slip: f64,
    /// The plate reading `analytic_thrust_n` takes, with `--plate-mm`.
    #[serde(skip_serializing_if = "Option::is_none")]
    plate_reading: Option<Reading>,
}

/// A shoe as (height mm, spacing mm, V-angle °, load N).
type Case = (f64, f64, f64, f64);

/// Runs `uatv soil-bin`.
pub fn run(args: &SoilBinArgs) -> Result<(), Error> {
    if !args.dem {
        return Err(Error::Usage(
            "soil-bin needs --dem (the analytic shoe model alone is `uatv shoe`)".into(),
        ));
    }
    let recordings = args.record.recordings();
    // Refused before the bin is filled, not at the first sample after it.
    recordings.check()?;
    if args.packings > 1 && recordings.any() {
        return Err(Error::Usage(format!(
            "soil-bin: --packings {} cannot be recorded (each packing is a drag of its own); \
             record with --packings 1",
            args.packings
        )));
    }
    let cases: Vec<Case> = if args.table2 {
        table2::ROWS
            .iter()
            .map(|r| {
                (
                    r.grouser_height_mm,
                    r.grouser_spacing_mm,
                    r.v_angle_deg,
                    r.load_n,
                )
            })
            .collect()
    } else {
        vec![(
            args.grouser_height_mm,
            args.spacing_mm,
            args.v_angle_deg,
            args.load_n,
        )]
    };
    if let Some(p) = args.plate_mm
        && !(p.is_finite() && p > 0.0)
    {
        return Err(Error::Usage(format!(
            "soil-bin: --plate-mm must be a length above 0 mm, got {p}"
        )));
    }
    let grousers = |l: f64| {
        args.plate_mm
            .map_or(1, |p| ((p / l).round() as usize).max(1))
    };
    let shoes = cases
        .iter()
        .map(|&(h, l, v, w)| {
            ShoeSpec::from_mm_deg(args.width_mm, h, l, v, w)?.with_grousers(grousers(l))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let test = if args.quick {
        DragTest::quick_at(args.scale.unwrap_or(QUICK_SCALE))?
    } else {
        DragTest::paper(args.scale.unwrap_or(1.0))?
    }
    .with_room_for(&shoes);
    let soil = match &args.soil {
        Some(s) => Soil::resolve(s).map_err(|e| Error::flag(format!("--soil {s:?}"), e))?,
        None => Soil::preset("beach-sand")?,
    };
    let slip = 1.0;
    // The DEM shoe's grouser base strip is its grouser's thickness.
    let base_mm = GROUSER_THICKNESS_M * 1e3;
    let model = cases
        .iter()
        .map(|&(h, l, v, w)| {
            let g = TrackGeometry::from_mm_deg(args.width_mm, l, h, l, v, base_mm)?;
            let n = grousers(l) as f64;
            let per_pitch = n * grouser::shoe_thrust(&soil, &g, w / n, slip).thrust_n;
            let plate: Vec<PlateThrust> = match args.plate_mm {
                Some(length) => {
                    let g = TrackGeometry::from_mm_deg(args.width_mm, length, h, l, v, base_mm)?;
                    Reading::ALL
                        .iter()
                        .map(|&r| shoe_plate::plate_thrust(&soil, &g, w, slip, r))
                        .collect()
                }
                None => Vec::new(),
            };
            Ok((per_pitch, plate))
        })
        .collect::<Result<Vec<_>, Error>>()?;
    if let Some(dir) = &args.out {
        crate::output::prepare_dir("--out", dir)?;
    }
    let campaigns: Vec<DragCampaign> = if recordings.any() {
        vec![recorded_campaign(&test, &shoes, &args.record)?]
    } else {
        (1..=args.packings)
            .map(|seed| {
                let mut packed = test;
                packed.bin.seed = seed;
                packed.run(&shoes)
            })
            .collect::<Result<_, _>>()?
    };
    let campaign = &campaigns[0];
    let rows: Vec<Row> = cases
        .iter()
        .enumerate()
        .zip(&model)
        .take(campaign.records.len())
        .map(|((k, &(h, l, v, w)), (per_pitch, plate))| {
            let records: Vec<_> = campaigns.iter().map(|c| &c.records[k]).collect();
            let mean = |f: &dyn Fn(&DragRecord) -> f64| {
                records.iter().map(|r| f(r)).sum::<f64>() / records.len() as f64
            };
            let by_packing: Vec<f64> = records.iter().map(|r| r.steady_thrust_n).collect();
            let thrust = mean(&|r| r.steady_thrust_n);
            Row {
                grouser_height_mm: h,
                grouser_spacing_mm: l,
                grousers: grousers(l),
                v_angle_deg: v,
                load_n: w,
                dem_thrust_n: thrust,
                dem_thrust_std_n: mean(&|r| r.steady_thrust_std_n),
                dem_thrust_packing_sd_n: sample_sd(&by_packing, thrust),
                dem_thrust_by_packing_n: by_packing,
                dem_vertical_n: mean(&|r| r.steady_vertical_n),
                dem_final_sinkage_mm: mean(&|r| r.sinkage_m.last().copied().unwrap_or(0.0)) * 1e3,
                dem_thrust_parts_n: ForceParts::mean(
                    records.iter().map(|r| &r.steady_thrust_parts),
                ),
                dem_vertical_parts_n: ForceParts::mean(
                    records.iter().map(|r| &r.steady_vertical_parts),
                ),
                analytic_thrust_n: plate
                    .iter()
                    .find(|t| t.reading == shoe_plate::DEFAULT_READING)
                    .map_or(*per_pitch, |t| t.thrust_n),
                per_pitch_thrust_n: *per_pitch,
                plate: plate.clone(),
            }
        })
        .collect();
    if let Some(dir) = &args.out {
        write_outputs(dir, &rows, campaign)?;
    }
    let report = Report {
        rows,
        bulk_density_kg_m3: campaign.bulk_density_kg_m3,
        gross_bulk_density_kg_m3: campaign.gross_bulk_density_kg_m3,
        mode: if args.quick { "quick" } else { "full" },
        packings: args.packings,
        particles: campaign.particles,
        particle_radius_mm: test.bin.radius_m * 1e3,
        bin_m: [test.bin.length_m, test.bin.width_m, test.bin.depth_m],
        coarse_graining_scale: test.coarse_graining.scale,
        time_step_s: campaign.time_step_s,
        shoe_width_mm: args.width_mm,
        plate_mm: args.plate_mm,
        timeline: test.timeline,
        model_soil: soil.name().to_string(),
        model_slip: slip,
        plate_reading: args.plate_mm.map(|_| shoe_plate::DEFAULT_READING),
    };
    if args.json {
        return print_json(&report);
    }
    crate::say!(
        "DEM soil bin ({} mode): {:.3} × {:.3} × {:.3} m, {} particles of {:.1} mm, bulk density \
         {:.0} kg/m³, Δt = {:.2e} s",
        report.mode,
        report.bin_m[0],
        report.bin_m[1],
        report.bin_m[2],
        report.particles,
        report.particle_radius_mm,
        report.bulk_density_kg_m3,
        report.time_step_s
    );
    crate::say!(
        "  analytic on {}{}",
        report.model_soil,
        report
            .plate_reading
            .map_or(String::new(), |r| format!(", plate reading {}", r.name()))
    );
    let plate_head: Vec<String> = match report.plate_reading {
        Some(_) => Reading::ALL
            .iter()
            .map(|r| format!("{:>10}", format!("{}/N", r.name())))
            .collect(),
        None => Vec::new(),
    };
    crate::say!(
        "  h/mm  l/mm   n  α/°   W/N   DEM/N  (σ/N)  analytic/N  DEM/analytic  {}",
        plate_head.join("  ")
    );
    for r in &report.rows {
        let readings: Vec<String> = r
            .plate
            .iter()
            .map(|t| format!("{:>10.1}", t.thrust_n))
            .collect();
        crate::say!(
            "  {:4.0} {:5.0} {:3} {:4.0} {:6.0} {:7.1} ({:5.1}) {:10.1} {:13.2} {}",
            r.grouser_height_mm,
            r.grouser_spacing_mm,
            r.grousers,
            r.v_angle_deg,
            r.load_n,
            r.dem_thrust_n,
            r.dem_thrust_std_n,
            r.analytic_thrust_n,
            r.dem_thrust_n / r.analytic_thrust_n,
            readings.join("  ")
        );
    }
    print_parts(&report.rows, "thrust", |r| &r.dem_thrust_parts_n)?;
    print_parts(&report.rows, "vertical reaction", |r| {
        &r.dem_vertical_parts_n
    })?;
    Ok(())
}

/// Prints the DEM `force` (thrust or vertical reaction) of every row split by where on the
/// shoe it acts.
fn print_parts(rows: &[Row], force: &str, pick: fn(&Row) -> &ForceParts) -> Result<(), Error> {
    crate::say!(
        "  where the DEM {force} acts, N: the leading grouser's front (and the plate's edge), \
         the other grousers' fronts, the rears, the plate's underside, the grouser tips, the \
         flanks, the top"
    );
    crate::say!(
        "  h/mm  l/mm   n  α/°   W/N  leading  fronts   rears  plate base    tips  flanks    top"
    );
    for r in rows {
        let p = pick(r);
        crate::say!(
            "  {:4.0} {:5.0} {:3} {:4.0} {:6.0} {:8.1} {:7.1} {:7.1} {:11.1} {:7.1} {:7.1} {:6.1}",
            r.grouser_height_mm,
            r.grouser_spacing_mm,
            r.grousers,
            r.v_angle_deg,
            r.load_n,
            p.leading_n,
            p.inner_fronts_n,
            p.rears_n,
            p.plate_underside_n,
            p.tips_n,
            p.flanks_n,
            p.top_n
        );
    }
    Ok(())
}

/// Runs the campaign recording each shoe's test to its own files; Ctrl-C ends the test under
/// way, closes its files and keeps the shoes tested so far.
fn recorded_campaign(
    test: &DragTest,
    shoes: &[ShoeSpec],
    record: &RecordArgs,
) -> Result<DragCampaign, Error> {
    let record = record.recordings();
    let close = |r: DemRecorders| -> Result<(), Error> {
        print_written(&r.finish().map_err(Error::Recording)?)?;
        print_live(&record)
    };
    let bin_m = [test.bin.length_m, test.bin.width_m, test.bin.depth_m];
    let mut current: Option<(usize, DemRecorders)> = None;
    let mut failed = None;
    let mut observe = |k: usize, d: &DragSample<'_>| {
        if current.as_ref().is_none_or(|c| c.0 != k) {
            if let Some((_, r)) = current.take() {
                failed = failed.take().or(close(r).err());
            }
            let run = (shoes.len() > 1).then(|| format!("shoe{k}"));
            let title = format!("soil-bin shoe {k}");
            match record.open_dem(run.as_deref(), &title, bin_m, &shoes[k].shapes()) {
                Ok(r) => current = Some((k, r)),
                Err(e) => {
                    failed = Some(e);
                    return ControlFlow::Break(());
                }
            }
        }
        let shoe = &d.world.bodies[d.shoe];
        let sample = ShoeSample {
            time_s: d.time_s,
            position_m: [shoe.position.x, shoe.position.y, shoe.position.z],
            thrust_n: d.thrust_n,
            vertical_n: d.vertical_n,
            sinkage_m: d.sinkage_m,
        };
        if let Some((_, r)) = &mut current {
            r.record(&sample, d.world);
        }
        if recording::interrupt::requested() {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    };
    let campaign = test.run_observed(shoes, &mut observe);
    if let Some((_, r)) = current.take() {
        failed = failed.take().or(close(r).err());
    }
    if let Some(e) = failed {
        return Err(e);
    }
    if recording::interrupt::requested() {
        eprintln!(
            "interrupted: {} of {} shoes tested, the last one cut short",
            campaign.as_ref().map_or(0, |c| c.records.len()),
            shoes.len()
        );
    }
    Ok(campaign?)
}

fn label(r: &Row) -> String {
    format!(
        "h {} mm, l {} mm × {}, α {}°, W {} N",
        r.grouser_height_mm, r.grouser_spacing_mm, r.grousers, r.v_angle_deg, r.load_n
    )
}

/// Thrust versus time of every shoe as CSV (one column per shoe) and as a PNG chart.
fn write_outputs(
    dir: &std::path::Path,
    rows: &[Row],
    campaign: &DragCampaign,
) -> Result<(), Error> {
    create_dir(dir)?;
    let mut csv = String::from("time_s");
    for r in rows {
        write!(csv, ",\"thrust_n {}\"", label(r)).expect("writing to a String");
    }
    csv.push('\n');
    let times = campaign.records.first().map_or(&[][..], |r| &r.time_s[..]);
    for (k, t) in times.iter().enumerate() {
        write!(csv, "{t}").expect("writing to a String");
        // A test cut short by Ctrl-C has fewer samples: its cells stay empty.
        for rec in &campaign.records {
            let cell = rec.thrust_n.get(k).map_or(String::new(), |f| f.to_string());
            write!(csv, ",{cell}").expect("writing to a String");
        }
        csv.push('\n');
    }
    write_file(&dir.join("thrust_vs_time.csv"), &csv)?;
    let chart = Chart {
        title: "DEM soil thrust of a dragged track shoe".into(),
        x_label: "time / s".into(),
        y_label: "soil thrust / N".into(),
        series: rows
            .iter()
            .zip(&campaign.records)
            .map(|(r, rec)| Series {
                name: label(r),
                points: rec
                    .time_s
                    .iter()
                    .copied()
                    .zip(rec.thrust_n.iter().copied())
                    .collect(),
            })
            .collect(),
    };
    plot::write(&dir.join("thrust_vs_time.png"), &chart)
}

/// Sample standard deviation of `values` about their mean `mean` (n − 1 in the denominator; 0 for
/// fewer than two values), in their units.
fn sample_sd(values: &[f64], mean: f64) -> f64 {
    if values.len() < 2 {
        return 0.0;
    }
    let ss: f64 = values.iter().map(|v| (v - mean).powi(2)).sum();
    (ss / (values.len() - 1) as f64).sqrt()
}
