//! A shaped bed (a beach, a real ramp) is the same physics as a level bed under tilted gravity:
//! contact along the surface normal, spawning aligned with the surface.

use sim::{Recorder, Sim, TrackCommand};
use vehicle_models::{TRACKS, Track};

mod fixtures;

fn mean_sinkage(sim: &Sim) -> f64 {
    sim.sample().tracks.iter().map(|t| t.sinkage_m).sum::<f64>() / TRACKS as f64
}

#[test]
fn parked_on_a_shaped_slope_as_under_tilted_gravity() {
    let s = fixtures::setup("post");
    let theta = 15f64.to_radians();

    // The same vehicle, settled and then parked with held tracks for 3 s, on a level bed under
    // gravity tilted by θ and on a bed shaped as a θ slope under vertical gravity.
    let park = |bed: terrain::heightfield::Heightfield, slope: f64| {
        let mut sim = Sim::new(&s.vehicle, s.geometry, bed, slope, [0.0, 0.0], s.config);
        sim.settle(0.5, 0.25).unwrap();
        sim.command([TrackCommand::Hold; TRACKS]);
        let start = sim.sample().position_m;
        sim.run(3.0, &mut Recorder::new(10)).unwrap();
        let end = sim.sample().position_m;
        let moved = ((end[0] - start[0]).powi(2) + (end[2] - start[2]).powi(2)).sqrt();
        let v = sim.sample().velocity_m_s;
        (sim, moved, (v[0] * v[0] + v[2] * v[2]).sqrt())
    };
    let (tilted, moved_tilted, speed_tilted) = park(s.bed(2.0), theta);
    let (shaped, moved, speed) = park(s.bed(2.0).with_surface(|x, _| x * theta.tan()), 0.0);

    // Each track sinks and carries as the same track under tilted gravity. (Held on a slope,
    // both sink about 4 % more than Bekker at their mean pressure: the locked belt shear makes
    // the pressure non-uniform along the track.)
    for track in Track::ALL {
        let (t, u) = (
            &shaped.sample().tracks[track],
            &tilted.sample().tracks[track],
        );
        assert!(
            (t.sinkage_m / u.sinkage_m - 1.0).abs() < 0.01,
            "track {track}: {} m vs tilted {} m",
            t.sinkage_m,
            u.sinkage_m
        );
        assert!(
            (t.normal_n / u.normal_n - 1.0).abs() < 0.01,
            "track {track}: {} N vs tilted {} N",
            t.normal_n,
            u.normal_n
        );
    }
    let (a, b) = (mean_sinkage(&tilted), mean_sinkage(&shaped));
    assert!(
        (b / a - 1.0).abs() < 0.01,
        "mean sinkage {b} m vs tilted gravity {a} m"
    );
    // Held tracks mobilise the belt shear that holds W sin θ by creeping down the slope (the
    // Janosi–Hanamoto law needs displacement, here about 13 mm to reach W sin θ/strength =
    // 0.31); the creep is the same on the shaped bed as under tilted gravity.
    assert!(
        (moved / moved_tilted - 1.0).abs() < 0.02 && moved < 0.013,
        "moved {moved} m down the slope, {moved_tilted} m under tilted gravity"
    );
    assert!(
        (speed / speed_tilted - 1.0).abs() < 0.05,
        "creeps at {speed} m/s, {speed_tilted} m/s under tilted gravity"
    );
    // The soil carries the weight's normal component.
    let carried: f64 = shaped.sample().tracks.iter().map(|t| t.normal_n).sum();
    let expected = TRACKS as f64 * s.track_weight_n() * theta.cos();
    assert!(
        (carried / expected - 1.0).abs() < 0.01,
        "{carried} N vs {expected} N"
    );
}
