//! Physical checks of the full-vehicle simulation: static sinkage, parking, holding and
//! sliding on slopes, multi-pass ruts, skid steering, divergence detection.

use sim::rigs::Setup;
use sim::{Recorder, Sample, Sim, SimError, TrackCommand};
use terrain::{Soil, resistance, shear, track};
use vehicle_models::{Side, TRACKS, Track};

mod fixtures;

use fixtures::setup;

fn run(sim: &mut Sim, seconds: f64) -> Vec<Sample> {
    let mut rec = Recorder::new(10);
    sim.run(seconds, &mut rec).unwrap();
    rec.samples
}

#[test]
fn static_sinkage_is_bekkers() {
    for name in ["pre", "post"] {
        let s = setup(name);
        let sim = s.sim(2.0, 0.0).unwrap();
        // Each track against Bekker at the load it carries (front and rear share the weight
        // to within about 2 %, set by the statically indeterminate four-point support) ...
        for t in &sim.sample().tracks {
            let bekker = resistance::track_sinkage(&s.soil, &s.geometry, t.normal_n);
            let err = t.sinkage_m / bekker - 1.0;
            assert!(
                err.abs() < 0.02,
                "{name}: {:.4} mm vs Bekker {:.4} mm",
                t.sinkage_m * 1e3,
                bekker * 1e3
            );
        }
        // ... and the vehicle's mean sinkage against Bekker at W = 10 kN per track.
        let bekker = resistance::track_sinkage(&s.soil, &s.geometry, s.track_weight_n());
        let mean = sim.sample().tracks.iter().map(|t| t.sinkage_m).sum::<f64>() / TRACKS as f64;
        assert!(
            (mean / bekker - 1.0).abs() < 0.02,
            "{name}: mean {mean} vs {bekker}"
        );
        // The soil carries the whole weight.
        let carried: f64 = sim.sample().tracks.iter().map(|t| t.normal_n).sum();
        assert!(
            (carried / (TRACKS as f64 * s.track_weight_n()) - 1.0).abs() < 0.005,
            "{name}: {carried} N"
        );
    }
}

#[test]
fn a_near_rigid_soil_sinks_to_the_toe_the_step_and_the_f32_pose_allow() {
    // joint-sand: Bekker's sinkage under a track is micrometres (7.9 µm for pre), below the
    // linear toe at either step, so each track sinks the toe's z = (N/W)·z_toe. z_toe is
    // g·dt² at the step's bound (ω·dt = 1: 157 µm at 4 ms) or 256 f32 spacings of the hull
    // origin's height (0.5 m over the rig's bed at z = 0: 15.3 µm), the larger.
    let soil = Soil::preset("joint-sand").unwrap();
    for name in ["pre", "post"] {
        for dt_s in [0.004, 0.0005] {
            let mut s = setup(name);
            s.soil = soil.clone();
            s.config.dt_s = dt_s;
            let w = s.track_weight_n();
            let z_toe = (terrain::GRAVITY * dt_s * dt_s).max(256.0 * 0.5 * f64::from(f32::EPSILON));
            let bekker = resistance::track_sinkage(&s.soil, &s.geometry, w);
            assert!(bekker < 0.6 * z_toe, "{name}: Bekker {bekker} m");
            let mut sim = s.sim(2.0, 0.0).unwrap();
            let samples = run(&mut sim, 0.5);
            for t in &samples.last().unwrap().tracks {
                let toe = z_toe * t.normal_n / w;
                assert!(
                    (t.sinkage_m / toe - 1.0).abs() < 0.02,
                    "{name} at {dt_s} s: {:.2} µm vs the toe's {:.2} µm",
                    t.sinkage_m * 1e6,
                    toe * 1e6
                );
            }
            // At rest the load holds: no f32 rounding chatter.
            for k in 0..TRACKS {
                let loads: Vec<f64> = samples.iter().map(|x| x.tracks[k].normal_n).collect();
                let swing = loads
                    .iter()
                    .fold(0.0_f64, |m, n| m.max((n - loads[0]).abs()));
                assert!(
                    swing < 0.005 * w,
                    "{name} at {dt_s} s: track {k} swings {swing} N"
                );
            }
        }
    }
}

#[test]
fn parked_vehicle_creeps_less_than_a_millimetre_in_ten_seconds() {
    let s = setup("post");
    let mut sim = s.sim(2.0, 0.0).unwrap();
    sim.command([TrackCommand::Hold; TRACKS]);
    let start = sim.sample().clone();
    let samples = run(&mut sim, 10.0);
    let end = samples.last().unwrap();
    let dx = end.position_m[0] - start.position_m[0];
    let dy = end.position_m[1] - start.position_m[1];
    assert!(dx.hypot(dy) < 1e-3, "crept {:.3} mm", dx.hypot(dy) * 1e3);
    // Nor does it keep sinking: parked, the soil does not ratchet.
    let sink = |s: &Sample| s.tracks.iter().map(|t| t.sinkage_m).sum::<f64>() / TRACKS as f64;
    assert!((sink(end) / sink(&start) - 1.0).abs() < 0.01);
}

/// Slope at which the fully mobilised soil thrust of a held track (base shear at full
/// strength, eq 3 with j → ∞, plus F2 and F3) equals the grade resistance W sin θ, rad.
fn friction_limit(s: &Setup) -> f64 {
    let w = s.track_weight_n();
    let hold = |theta: f64| {
        let n = w * theta.cos();
        let area = s.geometry.contact_area();
        area * shear::strength(&s.soil, n / area)
            + track::grouser_thrust(&s.soil, &s.geometry, n)
            + track::flank_shear(&s.geometry, n)
            - w * theta.sin()
    };
    let (mut lo, mut hi) = (0.0, 1.4);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if hold(mid) > 0.0 { lo = mid } else { hi = mid }
    }
    lo
}

#[test]
fn held_tracks_hold_below_gradability_and_slide_above_the_friction_limit() {
    let s = setup("pre");
    let grade =
        terrain::performance::max_gradability(&s.soil, &s.geometry, s.track_weight_n(), 0.1)
            .unwrap();
    let limit = friction_limit(&s);
    assert!(limit > grade);

    let mut held = s.sim(2.0, grade - 2f64.to_radians()).unwrap();
    held.command([TrackCommand::Hold; TRACKS]);
    let x0 = held.sample().position_m[0];
    let samples = run(&mut held, 5.0);
    let end = samples.last().unwrap();
    assert!(
        (end.position_m[0] - x0).abs() < 1e-3,
        "moved {:.4} m",
        end.position_m[0] - x0
    );
    assert!(end.velocity_m_s[0].abs() < 1e-4);

    let mut slide = s.sim(2.0, limit + 3f64.to_radians()).unwrap();
    slide.command([TrackCommand::Hold; TRACKS]);
    let x0 = slide.sample().position_m[0];
    let samples = run(&mut slide, 3.0);
    let end = samples.last().unwrap();
    assert!(
        end.position_m[0] - x0 < -0.05,
        "slid only {:.4} m",
        end.position_m[0] - x0
    );
    assert!(
        end.velocity_m_s[0] < -0.01,
        "not sliding: {} m/s",
        end.velocity_m_s[0]
    );
}

#[test]
fn second_pass_over_the_ruts_sinks_less() {
    for soil in ["beach-sand", "dry-sand", "sandy-loam", "clay", "swash-sand"] {
        second_pass_on(soil);
    }
}

/// Drives the post vehicle twice over the same bed of `soil`: the second pass, on the ruts,
/// runs steadily and sinks less below the rut floor than the first did below the surface.
fn second_pass_on(soil: &str) {
    let mut s = setup("post");
    s.soil = Soil::preset(soil).unwrap();
    let drive = |sim: &mut Sim| {
        sim.command([TrackCommand::Speed(1.0); TRACKS]);
        let samples = run(sim, 3.0);
        // Front-left track half-way through, well clear of the start.
        samples.iter().find(|x| x.time_s >= 2.0).unwrap().tracks[Track::Fl].sinkage_m
    };
    let mut first = s.sim(5.0, 0.0).unwrap();
    let first_sinkage = drive(&mut first);
    let bed = first.into_bed();
    // The rut floor the second pass meets at the front-left track's path (x = 2.8 m, y = 0.85 m).
    let rut_floor = -bed.rut_surface(2.8, 0.85);
    assert!(
        rut_floor > 0.5 * first_sinkage,
        "{soil}: no rut left: {rut_floor}"
    );
    let mut second = Sim::new(&s.vehicle, s.geometry, bed, 0.0, [0.0, 0.0], s.config);
    second.settle(0.5, 0.25).unwrap();
    let second_sinkage = drive(&mut second) - rut_floor;
    assert!(
        second_sinkage < 0.5 * first_sinkage,
        "{soil}: second pass {:.4} mm vs first {:.4} mm",
        second_sinkage * 1e3,
        first_sinkage * 1e3
    );
}

#[test]
fn skid_steer_turns_in_place() {
    let s = setup("post");
    let mut sim = s.sim(2.0, 0.0).unwrap();
    // Left tracks back, right tracks forward turns left (+yaw).
    sim.command(Track::ALL.map(|t| match t.side() {
        Side::Left => TrackCommand::Speed(-0.5),
        Side::Right => TrackCommand::Speed(0.5),
    }));
    let samples = run(&mut sim, 4.0);
    let end = samples.last().unwrap();
    assert!(end.yaw_rad > 0.2, "yaw {:.3} rad", end.yaw_rad);
    // In place: the hull moves little against the 2 m each belt ran. (The rear modules run
    // inboard, so the turning centre is not exactly the centre of mass.)
    let moved = end.position_m[0].hypot(end.position_m[1]);
    assert!(
        moved < 0.2,
        "drifted {moved:.3} m while turning {:.3} rad",
        end.yaw_rad
    );
}

#[test]
fn a_blow_up_is_caught_as_divergence() {
    let mut s = setup("post");
    // Track modules with 1/500 of their rotational inertia: the soil contact's stiffness is bounded
    // for the track's 1 t share of the vehicle in heave (`sim::soil::station`), so the explicit pitch
    // step of these is unstable (ω·dt ≈ 25).
    for t in &mut s.vehicle.tracks {
        t.inertial.inertia_kg_m2 = t.inertial.inertia_kg_m2.map(|i| i / 500.0);
    }
    let err = sim::rigs::drawbar_point(
        &s,
        sim::TrackSoils::analytic(),
        0.2,
        1.0,
        2.0,
        1.0,
        &mut sim::Discard,
    )
    .unwrap_err();
    println!("{err}");
    let SimError::Diverged { time_s, what } = &err else {
        panic!("expected divergence, got {err}");
    };
    assert!(*time_s > 0.0 && *time_s < 5.0, "{err}");
    assert!(
        what.contains("runs away") || what.contains("chatters") || what.contains("not finite"),
        "{err}"
    );
}
