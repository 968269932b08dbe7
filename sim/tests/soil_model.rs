//! The soil-model interface (`sim::soil`): a model's failure stops the step with an error
//! naming the track and the model, and the analytic station bed behind the interface gives
//! the loads it gave when it was wired into the world.

use sim::rigs::{DrawbarPoint, drawbar_point};
use sim::soil::station::StationSoil;
use sim::soil::{SoilError, SoilModel, TrackLoad, TrackState};
use sim::{Discard, Sim, SimError, TrackSoils};
use terrain::heightfield::Heightfield;
use vehicle_models::{TRACKS, Track};

mod fixtures;

/// A soil model that carries the track until `fail_from_s` of its own time, then fails.
struct FailingSoil {
    elapsed_s: f64,
    fail_from_s: f64,
}

impl SoilModel for FailingSoil {
    fn name(&self) -> &'static str {
        "failing test soil"
    }

    fn step(
        &mut self,
        _state: &TrackState,
        _bed: &mut Heightfield,
        dt_s: f64,
    ) -> Result<TrackLoad, SoilError> {
        self.elapsed_s += dt_s;
        if self.elapsed_s > self.fail_from_s {
            return Err(SoilError("the sand ran out".into()));
        }
        Ok(TrackLoad::default())
    }
}

#[test]
fn a_failing_soil_model_stops_the_step_naming_the_track_and_model() {
    let s = fixtures::setup("post");
    let mut sim = Sim::new(
        &s.vehicle,
        s.geometry,
        s.bed(2.0),
        0.0,
        [0.0, 0.0],
        s.config,
    )
    .with_soil_model(
        Track::Rr,
        Box::new(FailingSoil {
            elapsed_s: 0.0,
            fail_from_s: 0.1,
        }),
    );
    let err = sim.run(1.0, &mut Discard).unwrap_err();
    eprintln!("{err}");
    let SimError::Soil {
        time_s,
        track,
        model,
        reason,
    } = &err
    else {
        panic!("expected a soil-model error, got {err}");
    };
    assert_eq!(*track, Track::Rr, "{err}");
    assert_eq!(*model, "failing test soil", "{err}");
    assert_eq!(reason, "the sand ran out", "{err}");
    // It failed on the step after its 0.1 s, not at the end of the run.
    assert!((time_s - 0.1).abs() <= s.config.dt_s, "{err}");
    let text = err.to_string();
    assert!(
        text.contains("track rr") && text.contains("failing test soil"),
        "{text}"
    );
}

/// The rig's point before the soil-model interface (commit 08a311a, where `Sim::step` called
/// the station model directly): post vehicle on the calibrated sand, slip 0.1, belts at
/// 1 m/s, 1 s settling, 0.5 s measured.
const PINNED: DrawbarPoint = DrawbarPoint {
    slip: 0.1,
    measured_slip: 0.1000452873408646,
    drawbar_pull_n: 4042.543171231709,
    sinkage_m: 0.0004610438687479242,
    normal_n: 9998.06909130732,
    normal_load_cv: 0.00011179113333171964,
    tracks: [sim::rigs::TrackMeans {
        tractive_n: 0.0,
        normal_n: 0.0,
        sinkage_m: 0.0,
    }; TRACKS],
};

/// Behind the interface, set by default or explicitly, the analytic station bed gives the
/// drawbar point it gave wired into the world, to the bit.
#[test]
fn the_analytic_station_bed_through_the_interface_gives_the_loads_of_before() {
    let s = fixtures::setup("post");
    let by_default =
        drawbar_point(&s, TrackSoils::analytic(), 0.1, 1.0, 1.0, 0.5, &mut Discard).unwrap();
    let explicit = Track::ALL
        .into_iter()
        .fold(TrackSoils::analytic(), |soils, t| {
            soils.with(
                t,
                Box::new(StationSoil::new(
                    s.geometry,
                    s.config.stations,
                    s.config.contact,
                    s.track_weight_n() / terrain::GRAVITY,
                )),
            )
        });
    let explicit = drawbar_point(&s, explicit, 0.1, 1.0, 1.0, 0.5, &mut Discard).unwrap();
    assert_eq!(by_default, explicit);
    let without_tracks = DrawbarPoint {
        tracks: PINNED.tracks,
        ..by_default
    };
    assert_eq!(without_tracks, PINNED);
    // The per-track means are the tracks' own: together they carry the mean normal load.
    let mean_normal = by_default.tracks.iter().map(|t| t.normal_n).sum::<f64>() / TRACKS as f64;
    assert!(
        (mean_normal - by_default.normal_n).abs() < 1e-9 * by_default.normal_n,
        "{mean_normal} against {}",
        by_default.normal_n
    );
}

/// Where the rigs lay a soil of a track's own (`Setup::ground_run_start`) is where the world
/// puts that track's ground run: under its pivot, on the bed's surface.
#[test]
fn the_rigs_ground_run_start_is_where_the_world_puts_each_track() {
    let s = fixtures::setup("post");
    let sim = Sim::new(
        &s.vehicle,
        s.geometry,
        s.bed(2.0),
        0.0,
        [0.0, 0.0],
        s.config,
    );
    for t in Track::ALL {
        let at = sim.track_state(t).ground_run_centre();
        let start = s.ground_run_start(t);
        // The world holds poses in f32: agreement to its rounding at the vehicle's size.
        let gap = (0..3).map(|k| (at[k] - start[k]).abs()).fold(0.0, f64::max);
        assert!(gap < 1e-6, "track {t}: world {at:?}, rigs {start:?}");
    }
}
