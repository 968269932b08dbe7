//! Runs a mission file on a vehicle: the drawbar-pull sweep, the grade-climb search and the
//! beach tow (`super::beach_tow`).

use sim::rigs::{STEADY_CV_LIMIT, Setup, climb_point};
use sim::soil::station;
use sim::{Discard, Observer, Recorder, SimError, Tee, TrackSoils};
use terrain::performance::{self, Operating};
use terrain::{Soil, resistance, track};
use vehicle_models::Vehicle;

use super::results::{DrawbarResults, GradeResults, Header, Results, RunTrace};
use super::spec::{DrawbarPullSection, GradeClimbSection, Mission, MissionFile, kind_name};
use crate::calibration::Calibration;
use crate::error::Error;
use crate::progress::Progress;

/// Keep one sample in this many steps for the CSV and plots.
pub(super) const TRACE_EVERY: usize = 10;

/// A finished (or stopped) mission: its results, traces, and the error that stopped it.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The results, partial when `error` is set.
    pub results: Results,
    /// Recorded samples of each run.
    pub traces: Vec<RunTrace>,
    /// Why the run stopped early.
    pub error: Option<SimError>,
}

/// Runs `mission` on `vehicle` with the soil and grouser base of `calibration` (the mission's
/// `soil` replaces the calibrated soil when given), reporting progress on `progress`, without
/// a recording ([`run_observed`] with [`sim::Discard`]).
pub fn run(
    mission: &MissionFile,
    vehicle: Vehicle,
    calibration: &Calibration,
    progress: &dyn Progress,
) -> Result<Outcome, Error> {
    run_observed(mission, vehicle, calibration, progress, &mut Discard)
}

/// [`run`], feeding every step and mission event to `sink` too (a recording).
pub fn run_observed(
    mission: &MissionFile,
    vehicle: Vehicle,
    calibration: &Calibration,
    progress: &dyn Progress,
    sink: &mut dyn Observer,
) -> Result<Outcome, Error> {
    let (setup, header) = prepare(mission, vehicle, calibration)?;
    Ok(match &mission.mission {
        Mission::DrawbarPull(d) => drawbar(&setup, d, header, progress, sink),
        Mission::GradeClimb(g) => grade(&setup, g, header, progress, sink),
        Mission::BeachTow(b) => super::beach_tow::run(
            &setup,
            b,
            header,
            progress,
            &super::beach_tow::RunOptions {
                mission_path: &mission.path,
                soil: mission.soil.as_deref(),
                start_m: None,
                segments: None,
            },
            sink,
        )?,
    })
}

/// The set-up (vehicle, geometry, soil, numerics) and result header of `mission` on `vehicle`.
pub fn prepare(
    mission: &MissionFile,
    vehicle: Vehicle,
    calibration: &Calibration,
) -> Result<(Setup, Header), Error> {
    let soil = match mission.soil()? {
        Some(s) => s,
        None => calibration.soil.clone(),
    };
    let vehicle_path = vehicle.path.clone();
    let setup = Setup::new(
        vehicle,
        soil,
        calibration.grouser_base_m,
        mission.sim.config(),
    )
    .map_err(|e| Error::value(vehicle_path, e))?;
    // The beach tow's soils are its zones', each met only part of the way.
    if !matches!(mission.mission, Mission::BeachTow(_)) {
        let weight = setup.vehicle.mass_kg() * terrain::GRAVITY / vehicle_models::TRACKS as f64;
        crate::validity::check_soil_carries(
            &setup.soil,
            &format!("{} (soil {})", mission.path.display(), setup.soil.name()),
            &setup.geometry,
            weight,
            setup.vehicle.belly_clearance_m(),
        )?;
    }
    let header = Header {
        mission: mission.name.clone(),
        kind: kind_name(mission.kind()).into(),
        vehicle: setup.vehicle.name.clone(),
        soil: setup.soil.name().into(),
        sim: mission.sim,
        error: None,
    };
    Ok((setup, header))
}

/// The sweep's slips, sorted, with the operating slip included once.
fn sweep_slips(d: &DrawbarPullSection) -> Vec<f64> {
    let mut slips = d.slips.clone();
    if !slips.contains(&d.operating_slip) {
        slips.push(d.operating_slip);
    }
    slips.sort_by(f64::total_cmp);
    slips.dedup();
    slips
}

/// Difference between measured and imposed slip beyond which the rig did not impose its slip
/// (the motors saturated), dimensionless.
const SLIP_MISMATCH: f64 = 0.01;

/// The warning for a soil too stiff for the step or for the f32 pose: its contact stiffness is
/// bounded (`sim::soil::station::contact_stiffness_bound`, here with the vehicle's bodies up to
/// `height_m` (m) from the world origin), so the track sinks more than Bekker's; with the step
/// that keeps Bekker's sinkage, or, where none does, the step that gives the least.
pub(crate) fn toe_warning(setup: &Setup, soil: &Soil, height_m: f64) -> Option<String> {
    if soil.n() >= 1.0 {
        return None;
    }
    let dt = setup.config.dt_s;
    let bekker = resistance::track_sinkage(soil, &setup.geometry, setup.track_weight_n());
    let toe = station::toe_sinkage_m(dt, height_m);
    let least = station::resolvable_sinkage_m(height_m);
    let name = soil.name();
    (bekker < toe).then(|| {
        if bekker >= least {
            let limit = station::bekker_step_limit(&setup.vehicle, &setup.geometry, soil);
            format!(
                "{name} is too stiff for dt_s = {dt} s: its contact stiffness is bounded for a \
                 stable step, so the track sinks more than Bekker's (bulldozing and compaction \
                 follow); dt_s ≤ {limit:.2e} s keeps Bekker's sinkage"
            )
        } else {
            let best = (least / terrain::GRAVITY).sqrt();
            format!(
                "{name} is too stiff for the f32 pose: Bekker's sinkage under the track, \
                 {bekker:.2e} m, is below the {least:.2e} m the simulation resolves, so the track \
                 sinks {toe:.2e} m at dt_s = {dt} s (bulldozing and compaction follow); no step \
                 keeps Bekker's sinkage, and dt_s ≤ {best:.2e} s gives the least"
            )
        }
    })
}

/// The warning for a measurement window whose normal loads were not steady.
fn unsteady(what: &str, cv: f64) -> String {
    format!(
        "{what}: the track normal loads varied by {:.1} % (standard deviation over mean) in the \
         measurement window, above the {:.0} % of a steady run; not a steady result",
        cv * 100.0,
        STEADY_CV_LIMIT * 100.0
    )
}

/// The drawbar-pull sweep: one rig run per slip.
pub fn drawbar(
    setup: &Setup,
    d: &DrawbarPullSection,
    header: Header,
    progress: &dyn Progress,
    sink: &mut dyn Observer,
) -> Outcome {
    let slips = sweep_slips(d);
    progress.start(slips.len() as u64);
    let w = setup.track_weight_n();
    let soil = &setup.soil;
    let mut r = DrawbarResults {
        header,
        operating_slip: d.operating_slip,
        drawbar_pull_n: None,
        dp_slip_curve: Vec::new(),
        model_dp_slip_curve: Vec::new(),
        measured_slip: Vec::new(),
        sinkage_m: Vec::new(),
        model_sinkage_m: resistance::track_sinkage(soil, &setup.geometry, w),
        ground_pressure_pa: None,
        normal_load_cv: Vec::new(),
        warnings: Vec::new(),
        dem_patch: Vec::new(),
    };
    r.warnings
        .extend(toe_warning(setup, &setup.soil, setup.bodies_height_m()));
    let mut traces = Vec::new();
    let mut error = None;
    for &i in &slips {
        progress.stage(&format!("slip {i:.2}"));
        let mut rec = Recorder::new(TRACE_EVERY);
        sink.event(0.0, &format!("drawbar-pull rig at slip {i}: start"));
        let point = sim::rigs::drawbar_point_with(
            setup,
            i,
            d.belt_speed_m_s,
            d.settle_s,
            d.measure_s,
            d.dem_patch.as_ref(),
            &mut Tee(&mut rec, sink),
        );
        let end = rec.samples.last().map_or(0.0, |s| s.time_s);
        match &point {
            Ok((p, _)) => sink.event(
                end,
                &format!("slip {i}: drawbar pull {:.1} N per track", p.drawbar_pull_n),
            ),
            Err(e) => sink.event(end, &format!("slip {i}: {e}")),
        }
        traces.push(RunTrace {
            label: i,
            samples: rec.samples,
        });
        let (p, patched) = match point {
            Ok(p) => p,
            Err(e) => {
                error = Some(e);
                break;
            }
        };
        r.dem_patch.extend(patched);
        let model = performance::drawbar_pull(
            soil,
            &setup.geometry,
            &Operating {
                weight_n: w,
                slip: i,
                slope_rad: 0.0,
            },
        );
        r.dp_slip_curve.push([i, p.drawbar_pull_n]);
        r.model_dp_slip_curve.push([i, model]);
        r.measured_slip.push(p.measured_slip);
        r.sinkage_m.push(p.sinkage_m);
        r.normal_load_cv.push(p.normal_load_cv);
        let steady = p.normal_load_cv <= STEADY_CV_LIMIT;
        if !steady {
            r.warnings
                .push(unsteady(&format!("slip {i}"), p.normal_load_cv));
        }
        if (p.measured_slip - i).abs() > SLIP_MISMATCH {
            r.warnings.push(format!(
                "slip {i}: the drivetrain cannot hold the belts at this slip (torque or power \
                 limit); the measured slip is {:.4}, and the pull is that slip's",
                p.measured_slip
            ));
        }
        if i == d.operating_slip && steady {
            r.drawbar_pull_n = Some(p.drawbar_pull_n);
            r.ground_pressure_pa = Some(track::ground_pressure(&setup.geometry, p.normal_n));
        }
        progress.advance(1);
    }
    r.header.error = error.as_ref().map(ToString::to_string);
    Outcome {
        results: Results::DrawbarPull(r),
        traces,
        error,
    }
}

/// The grade climb: ramps of increasing slope until one needs more than the operating slip,
/// then bisection of that bracket down to `tolerance_deg`; the gradability is where the
/// steady slip, interpolated linearly across the final bracket, equals the operating slip.
///
/// This is the analytic definition read on the vehicle: at steady speed the net force is zero,
/// so the slip it settles at is the one where DP(θ, i) = 0; `max_gradability` solves
/// DP(θ, i_op) = 0 for θ.
pub fn grade(
    setup: &Setup,
    g: &GradeClimbSection,
    header: Header,
    progress: &dyn Progress,
    sink: &mut dyn Observer,
) -> Outcome {
    let w = setup.track_weight_n();
    let model = performance::max_gradability(&setup.soil, &setup.geometry, w, g.operating_slip)
        .map(f64::to_degrees)
        .unwrap_or(f64::NAN);
    let mut r = GradeResults {
        header,
        operating_slip: g.operating_slip,
        max_gradability_deg: None,
        model_max_gradability_deg: model,
        climbs: Vec::new(),
        normal_load_cv: Vec::new(),
        warnings: Vec::new(),
        limited_by_ramps: false,
    };
    r.warnings
        .extend(toe_warning(setup, &setup.soil, setup.bodies_height_m()));
    let mut traces = Vec::new();
    let bisections = ((g
        .slopes_deg
        .windows(2)
        .map(|p| p[1] - p[0])
        .fold(0.0, f64::max)
        / g.tolerance_deg)
        .log2()
        .ceil()
        .max(0.0)) as u64;
    progress.start(g.slopes_deg.len() as u64 + bisections);
    let mut climb = |slope: f64, r: &mut GradeResults| -> Result<f64, SimError> {
        progress.stage(&format!("{slope:.2} deg"));
        let mut rec = Recorder::new(TRACE_EVERY);
        sink.event(0.0, &format!("grade climb of {slope} deg: start"));
        let p = climb_point(
            setup,
            TrackSoils::analytic(),
            slope,
            g.belt_speed_m_s,
            g.settle_s,
            g.measure_s,
            &mut Tee(&mut rec, sink),
        );
        let end = rec.samples.last().map_or(0.0, |s| s.time_s);
        match &p {
            Ok(p) => sink.event(end, &format!("{slope} deg: steady slip {:.4}", p.slip)),
            Err(e) => sink.event(end, &format!("{slope} deg: {e}")),
        }
        traces.push(RunTrace {
            label: slope,
            samples: rec.samples,
        });
        progress.advance(1);
        let p = p?;
        r.climbs.push([slope, p.slip]);
        r.normal_load_cv.push(p.normal_load_cv);
        if p.normal_load_cv > STEADY_CV_LIMIT {
            r.warnings
                .push(unsteady(&format!("{slope} deg"), p.normal_load_cv));
        }
        Ok(p.slip)
    };
    let search = (|| -> Result<Option<f64>, SimError> {
        let mut ok: Option<(f64, f64)> = None;
        let mut bad: Option<(f64, f64)> = None;
        for &a in &g.slopes_deg {
            let i = climb(a, &mut r)?;
            if i <= g.operating_slip {
                ok = Some((a, i));
            } else {
                bad = Some((a, i));
                break;
            }
        }
        let (Some(mut lo), Some(mut hi)) = (ok, bad) else {
            r.limited_by_ramps = bad.is_none();
            return Ok(ok.map(|o| o.0).or(Some(0.0)));
        };
        while hi.0 - lo.0 > g.tolerance_deg {
            let mid = 0.5 * (lo.0 + hi.0);
            let i = climb(mid, &mut r)?;
            if i <= g.operating_slip {
                lo = (mid, i)
            } else {
                hi = (mid, i)
            }
        }
        let t = ((g.operating_slip - lo.1) / (hi.1 - lo.1)).clamp(0.0, 1.0);
        Ok(Some(lo.0 + t * (hi.0 - lo.0)))
    })();
    let error = match search {
        // A gradability bracketed by unsteady climbs is not a steady result.
        Ok(v) => {
            let steady = r.normal_load_cv.iter().all(|&cv| cv <= STEADY_CV_LIMIT);
            r.max_gradability_deg = v.filter(|_| steady);
            None
        }
        Err(e) => Some(e),
    };
    r.header.error = error.as_ref().map(ToString::to_string);
    progress.finish();
    Outcome {
        results: Results::GradeClimb(r),
        traces,
        error,
    }
}
