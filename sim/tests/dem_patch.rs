//! One track of the drawbar-pull rig on a moving DEM sand patch (`sim::soil::dem_patch`), the
//! other three on the analytic station bed.

use sim::rigs::{Setup, climb_point, drawbar_point, drawbar_point_with};
use sim::soil::dem_patch::{DemPatchOptions, DemPatchSoil};
use sim::soil::shared::SharedSoil;
use sim::{Discard, Recorder, Sim, SimConfig, SimError, TrackSoils};
use terrain::dem::rigs::bin::highest_top;
use terrain::dem::rigs::patch::trail_for_depth;
use vehicle_models::{TRACKS, Track};

mod fixtures;

fn setup() -> Setup {
    fixtures::setup("post")
}

/// The belt's idler radius: the sidecar's sprocket pitch radius, m.
fn sprocket(s: &Setup) -> f64 {
    s.vehicle.sidecar.drivetrain.sprocket_radius_m
}

/// A patch of 24 mm particles (scale 8) laid under `track` at its rig start, from the default
/// fill seed.
fn patch_under(s: &Setup, track: Track) -> DemPatchSoil {
    let o: DemPatchOptions = toml::from_str("scale = 8.0").unwrap();
    o.model(&s.geometry, sprocket(s), s.ground_run_start(track))
        .unwrap()
}

fn env(name: &str, default: f64) -> f64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// The comparison the patch is for, sized by `DEM_PATCH_SLIP`, `DEM_PATCH_SETTLE_S`,
/// `DEM_PATCH_MEASURE_S` and `DEM_PATCH_SCALE`; prints the patched and analytic tracks.
#[test]
#[ignore = "experiment, run explicitly (minutes)"]
fn patched_track_against_analytic_experiment() {
    let s = setup();
    let slip = env("DEM_PATCH_SLIP", 0.1);
    let settle = env("DEM_PATCH_SETTLE_S", 2.0);
    let measure = env("DEM_PATCH_MEASURE_S", 1.0);
    let scale = env("DEM_PATCH_SCALE", 5.0);
    let t0 = std::time::Instant::now();
    let base = drawbar_point(
        &s,
        TrackSoils::analytic(),
        slip,
        1.0,
        settle,
        measure,
        &mut Discard,
    )
    .unwrap();
    let t_base = t0.elapsed().as_secs_f64();
    let fl = base.tracks[Track::Fl];
    eprintln!(
        "analytic-only FL track: tractive {:.0} N, normal {:.0} N, sinkage {:.1} mm",
        fl.tractive_n,
        fl.normal_n,
        fl.sinkage_m * 1e3
    );
    let t0 = std::time::Instant::now();
    let patch = DemPatchOptions {
        track: Track::Fl,
        scale,
        seed: 11,
        depth_m: None,
        wall_gap_m: None,
        free_m: None,
    };
    let (_, p) =
        drawbar_point_with(&s, slip, 1.0, settle, measure, Some(&patch), &mut Discard).unwrap();
    let p = p.expect("a patched point");
    let t_dem = t0.elapsed().as_secs_f64();
    eprintln!(
        "slip {slip}: analytic-only rig DP/track {:.0} N ({t_base:.1} s wall); patched rig \
         DP/track {:.0} N, patched track tractive {:.0} N, normal {:.0} N, sinkage {:.1} mm; \
         analytic RL track tractive {:.0} N, normal {:.0} N; {} particles, {} substeps/step, {t_dem:.1} s wall \
         for {:.2} s simulated + 0.75 s settling",
        base.drawbar_pull_n,
        p.point.drawbar_pull_n,
        p.patch_tractive_n,
        p.patch_normal_n,
        p.patch_sinkage_m * 1e3,
        p.analytic_tractive_n,
        p.analytic_normal_n,
        p.particles,
        p.substeps,
        settle + measure
    );
}

/// The coupling's plumbing, through the general rig with a patch model on one track: with the
/// front-left track on coarse DEM sand (24 mm particles) the rig runs without diverging, and
/// the four tracks' normal loads, the patched one included, carry the vehicle's weight
/// (vertical momentum balance of the whole vehicle).
#[test]
fn patched_vehicle_stays_in_vertical_equilibrium() {
    let s = setup();
    let soil = patch_under(&s, Track::Fl);
    let shared = SharedSoil::new(soil);
    let soils = TrackSoils::analytic().with(Track::Fl, Box::new(shared.clone()));
    let p = drawbar_point(&s, soils, 0.2, 1.0, 0.25, 0.25, &mut Discard).unwrap();
    let (particles, substeps) = shared.with(|s| (s.patch.world().particles.len(), s.substeps));
    let (patched, rear) = (p.tracks[Track::Fl], p.tracks[Track::Rl]);
    let weight = s.vehicle.mass_kg() * terrain::GRAVITY;
    let carried = TRACKS as f64 * p.normal_n;
    eprintln!(
        "patched track: normal {:.0} N, tractive {:.0} N, sinkage {:.1} mm; analytic rear-left: \
         normal {:.0} N, tractive {:.0} N; all four carry {carried:.0} N of {weight:.0} N; \
         {particles} particles, {substeps} sub-steps per step",
        patched.normal_n,
        patched.tractive_n,
        patched.sinkage_m * 1e3,
        rear.normal_n,
        rear.tractive_n,
    );
    assert!(
        (carried - weight).abs() < 0.05 * weight,
        "tracks carry {carried} N of {weight} N"
    );
    assert!(
        patched.normal_n > 0.1 * weight / TRACKS as f64,
        "{} N",
        patched.normal_n
    );
    assert!(substeps >= 10, "{substeps} DEM sub-steps per vehicle step");
}

/// A patch that cannot step (here: a vehicle step beyond the patch's 1 s range) stops the
/// simulation with the patch's own error, naming the track and the model, instead of giving
/// the track a zero load.
#[test]
fn a_patch_that_cannot_step_is_an_error_naming_the_track() {
    let s = setup();
    let soil = patch_under(&s, Track::Fr);
    let config = SimConfig {
        dt_s: 1.5,
        ..s.config
    };
    let mut sim = Sim::new(&s.vehicle, s.geometry, s.bed(2.0), 0.0, [0.0, 0.0], config)
        .with_soil_model(Track::Fr, Box::new(soil));
    let err = sim.step(&mut Recorder::new(1)).unwrap_err();
    eprintln!("{err}");
    let SimError::Soil {
        track,
        model,
        reason,
        ..
    } = &err
    else {
        panic!("expected a soil-model error, got {err}");
    };
    assert_eq!((*track, *model), (Track::Fr, "DEM patch"), "{err}");
    assert!(reason.contains("dt_s"), "{err}");
    assert!(err.to_string().contains("track fr"), "{err}");
}

/// On the grade-climb rig a slope is tilted gravity over a level bed, which a patch's level
/// sand cannot stand for: the rig stops with the patch's error instead of climbing on it.
#[test]
fn a_patch_under_tilted_gravity_is_an_error_not_a_climb() {
    let s = setup();
    let soil = patch_under(&s, Track::Rl);
    let soils = TrackSoils::analytic().with(Track::Rl, Box::new(soil));
    let err = climb_point(&s, soils, 10.0, 1.0, 0.25, 0.25, &mut Discard).unwrap_err();
    eprintln!("{err}");
    let SimError::Soil { track, reason, .. } = &err else {
        panic!("expected a soil-model error, got {err}");
    };
    assert_eq!(*track, Track::Rl, "{err}");
    assert!(reason.contains("tilted 10.00°"), "{err}");
}

/// The fill seed of `[drawbar_pull.dem_patch]` is the packing: the same seed lays the same
/// sand to the bit, another seed other sand of the same bulk (particle count, and the highest
/// grain's height above the surface within a grain radius), and a mission file without one
/// gets the README's seed.
#[test]
fn the_fill_seed_is_the_packing() {
    let s = setup();
    let lay = |seed: &str| {
        let o: DemPatchOptions = toml::from_str(&format!("scale = 8.0\n{seed}")).unwrap();
        let soil = o
            .model(&s.geometry, sprocket(&s), s.ground_run_start(Track::Fl))
            .unwrap();
        (
            o.seed,
            soil.patch.world().snapshot(),
            highest_top(soil.patch.world()) - soil.patch.surface_z(),
        )
    };
    let (default_seed, a, za) = lay("");
    assert_eq!(default_seed, terrain::dem::rigs::patch::DEFAULT_PATCH_SEED);
    let (_, again, _) = lay(&format!("seed = {default_seed}"));
    assert_eq!(a, again, "the same seed must lay the same sand");
    let (seed, b, zb) = lay("seed = 12");
    assert_eq!(seed, 12);
    assert_ne!(
        a.positions_m, b.positions_m,
        "another seed must pack other sand"
    );
    let (na, nb) = (a.radii_m.len() as f64, b.radii_m.len() as f64);
    let radius = 8.0 * 3e-3;
    eprintln!(
        "seed 11: {na} particles, highest grain {za:.4} m above the surface; seed 12: {nb}, {zb:.4} m"
    );
    assert!((na - nb).abs() < 0.02 * na, "{na} against {nb} particles");
    assert!(
        (za - zb).abs() < radius,
        "highest grain {za} against {zb} m"
    );
}

/// A patch that cannot be set up (particles below Table 1's size) is an error naming the
/// track and the model, before any run.
#[test]
fn a_patch_that_cannot_be_set_up_names_the_track() {
    let s = setup();
    let patch = DemPatchOptions {
        track: Track::Rr,
        scale: 0.5,
        seed: 11,
        depth_m: None,
        wall_gap_m: None,
        free_m: None,
    };
    let err = patch
        .model(&s.geometry, sprocket(&s), s.ground_run_start(Track::Rr))
        .unwrap_err();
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
    assert_eq!(
        (*time_s, *track, *model),
        (0.0, Track::Rr, "DEM patch"),
        "{err}"
    );
    assert!(reason.contains("scale"), "{err}");
}

/// `depth_m` and `wall_gap_m` of `[drawbar_pull.dem_patch]` size the lane: a lane 1.5 times as
/// deep and 0.4 m from each belt edge to its wall (the default at 24 mm particles: 6 diameters,
/// 0.288 m), with the longer trail its depth asks for, holds as many more grains as its volume
/// says (the same slab
/// packing), and its sand surface starts at the same height under the belt (the placement is
/// on the equal-volume surface; placed by its highest tenth of grains, the deeper lane's
/// surface started 10.8 mm higher).
#[test]
fn the_lane_keys_size_the_patch() {
    let s = setup();
    let lay = |keys: &str| {
        let o: DemPatchOptions = toml::from_str(&format!("scale = 8.0\n{keys}")).unwrap();
        let soil = o
            .model(&s.geometry, sprocket(&s), s.ground_run_start(Track::Fl))
            .unwrap();
        let spec = *soil.patch.spec();
        let n = soil.patch.world().particles.len() as f64;
        (spec, n, soil.patch.surface_z())
    };
    let (a, na, za) = lay("");
    let (b, nb, zb) = lay("depth_m = 0.6\nwall_gap_m = 0.4");
    assert_eq!((a.depth_m, b.depth_m), (0.4, 0.6));
    let belt = s.geometry.width_m;
    assert!(
        (a.width_m - belt - 2.0 * 6.0 * 0.048).abs() < 1e-9,
        "{}",
        a.width_m
    );
    assert!((b.width_m - belt - 0.8).abs() < 1e-12, "{}", b.width_m);
    // The laid length: whole slabs over the trail (longer behind a deeper lane, whose free
    // rear face slumps further), the belt's reach and the lead.
    let reach = 0.5 * s.geometry.length_m + sprocket(&s);
    let laid = |p: &terrain::dem::rigs::patch::PatchSpec| {
        assert_eq!(p.trail_m, trail_for_depth(p.depth_m));
        ((p.trail_m + 2.0 * reach + p.lead_m) / p.slab_m).ceil() * p.slab_m
    };
    let volume_ratio = (b.depth_m * b.width_m * laid(&b)) / (a.depth_m * a.width_m * laid(&a));
    eprintln!(
        "default lane: {na} particles, surface {za:.4} m; 0.6 m deep, 0.4 m gap: {nb}, {zb:.4} m \
         (volume ratio {volume_ratio:.3}, count ratio {:.3})",
        nb / na
    );
    assert!(
        (nb / na / volume_ratio - 1.0).abs() < 0.05,
        "count ratio {} against volume ratio {volume_ratio}",
        nb / na
    );
    assert!((za - zb).abs() < 1e-9, "surface {za} against {zb} m");
}
