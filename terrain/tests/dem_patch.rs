//! The moving DEM patch (`terrain::dem::rigs::patch`) under a belt whose motion is prescribed the
//! way the vehicle model prescribes it: the dead-load rig (`patch_rig`: a belt free to sink,
//! mass W/g, moving forward at v with its surface running backward at u, so the slip is
//! i = 1 − v/u).

use terrain::dem::rigs::belt::BeltSpec;
use terrain::dem::rigs::bench::post_track_belt;
use terrain::dem::rigs::bin::equal_volume_surface;
use terrain::dem::rigs::patch::{BeltState, DemPatch, LaneSize, PatchSpec};
use terrain::dem::rigs::patch_rig::{DeadLoadRig, RigRun};
use terrain::dem::{Rot3, V3};

const LOAD_N: f64 = 1500.0;
/// Forward speed, m/s.
const V: f64 = 0.3;
/// Vehicle step, s.
const DT: f64 = 0.004;

fn belt() -> BeltSpec {
    BeltSpec {
        length_m: 0.25,
        width_m: 0.15,
        grouser_height_m: 0.02,
        grouser_spacing_m: 0.1,
        grouser_thickness_m: 0.01,
        v_angle_rad: 0.0,
        plate_thickness_m: 0.05,
    }
}

/// A lane smaller than the default (which is sized for the vehicle's tracks), for speed, under
/// [`belt`] with 50 mm idlers: 0.1 m each side, `depth_m` deep, `trail_m` of trail, slabs of
/// `slab_m`, particles `scale` × 3 mm.
fn small_lane(scale: f64, depth_m: f64, trail_m: f64, slab_m: f64) -> PatchSpec {
    let b = belt();
    PatchSpec {
        width_m: b.width_m + 0.2,
        depth_m,
        trail_m,
        slab_m,
        idler_radius_m: 0.05,
        ..PatchSpec::for_belt(&b, scale, LaneSize::default()).unwrap()
    }
}

/// The rig at slip `slip`, carriage at V: rest `settle_s`, travel `travel_s`, mean over the
/// last `window_s` s.
fn run(patch: &DemPatch, slip: f64, settle_s: f64, travel_s: f64, window_s: f64) -> RigRun {
    DeadLoadRig {
        load_n: LOAD_N,
        belt_speed_m_s: V / (1.0 - slip),
        slip,
        settle_s,
        travel_s,
        window_s,
        dt_s: DT,
    }
    .run(&mut patch.clone(), V3::ZERO)
    .unwrap()
}

#[test]
fn patch_carries_the_belt_recycles_and_grips_harder_with_slip() {
    // This test is about the coupling, not the converged figures (`dem_patch_study.rs`).
    let (b, spec) = (belt(), small_lane(5.0, 0.25, 0.1, 0.15));
    let patch = DemPatch::new(&spec, b, V3::new(0.0, 0.0, 0.0)).unwrap();
    let rolling = run(&patch, 0.0, 0.15, 0.6, 0.3);
    let slipping = run(&patch, 0.5, 0.15, 0.6, 0.3);
    for (name, r) in [("i = 0", &rolling), ("i = 0.5", &slipping)] {
        eprintln!(
            "{name}: tractive {:.0} N, vertical {:.0} N (load {LOAD_N} N), sinkage {:.1} mm, \
             particles {} → {}, recycled +{} −{}",
            r.tractive_n,
            r.vertical_n,
            r.sinkage_m * 1e3,
            r.particles.0,
            r.particles.1,
            r.recycled.0,
            r.recycled.1
        );
    }
    for r in [&rolling, &slipping] {
        // The belt neither floats nor falls through: the sand carries the dead load on
        // average (the rig's vertical momentum balance) and the grousers are in it (the
        // plate itself may ride above the mean top, which is rough by a grain).
        assert!(
            (r.vertical_n - LOAD_N).abs() < 0.15 * LOAD_N,
            "vertical {} N",
            r.vertical_n
        );
        let tips = r.sinkage_m + b.grouser_height_m;
        assert!(
            tips > 0.0 && tips < spec.depth_m,
            "sinkage {} m",
            r.sinkage_m
        );
        // 0.18 m of travel against a 0.25 m lead: slabs were appended in front, sand
        // dropped behind, and the patch stays about its size.
        assert!(r.recycled.0 > 0 && r.recycled.1 > 0, "{:?}", r.recycled);
        let (a, b) = (r.particles.0 as f64, r.particles.1 as f64);
        assert!((b - a).abs() < 0.25 * a, "{a} → {b} particles");
    }
    // Janosi–Hanamoto in spirit (Wong, Theory of Ground Vehicles, §2.4): thrust grows with
    // slip.
    assert!(
        slipping.tractive_n > rolling.tractive_n + 0.1 * LOAD_N,
        "i = 0.5: {} N, i = 0: {} N",
        slipping.tractive_n,
        rolling.tractive_n
    );
}

#[test]
fn belt_loop_is_continuous_and_its_normals_point_out() {
    use terrain::dem::rigs::belt::BeltLoop;
    let l = BeltLoop::new(belt(), 0.05).unwrap();
    let total = l.length_m();
    assert!((total - (2.0 * 0.25 + 2.0 * std::f64::consts::PI * 0.05)).abs() < 1e-12);
    let n = 2000;
    let ds = total / n as f64;
    for k in 0..n {
        let (a, b) = (l.point(k as f64 * ds), l.point((k + 1) as f64 * ds));
        // Consecutive points one step apart along the loop (a chord on the idlers).
        let gap = (b.origin - a.origin).norm();
        assert!(
            gap <= ds * (1.0 + 1e-9) && gap > 0.99 * ds,
            "at {k}: {gap} m"
        );
        // The outward normal (local −z) is perpendicular to the travel and points away from
        // the module's inside (the plate between the axes, z in 0..2R).
        let normal = a.rotation.apply(V3::new(0.0, 0.0, -1.0));
        let along = (b.origin - a.origin) * (1.0 / gap);
        assert!(normal.dot(along).abs() < 0.01, "at {k}");
        let inside = a.origin - normal * 0.01;
        assert!(inside.z > -1e-9 && inside.z < 0.1 + 1e-9 && inside.x.abs() < 0.125 + 0.05);
    }
    // The last grouser wraps onto the first: the loop closes.
    assert!((l.point(total).origin - l.point(0.0).origin).norm() < 1e-12);
}

#[test]
fn a_grain_rests_on_the_front_idler_and_falls_past_its_back_half() {
    use terrain::dem::{DemParams, DemWorld, RigidBody, Shape};
    let r = 5e-3;
    let params = DemParams::table1(r).unwrap();
    let mut world = DemWorld::new(params).unwrap();
    let law = world
        .surface_law(
            Some(&params.material),
            &terrain::dem::Interaction::TABLE1_PARTICLE_RUBBER,
        )
        .unwrap();
    let idler = Shape::Idler {
        center: V3::ZERO,
        radius: 0.05,
        half_width: 0.05,
        facing: 1.0,
    };
    world.add_body(RigidBody::new(V3::ZERO, vec![idler], law));
    // On the crest of the front half (x = +1 mm), and on the back half (x = −10 mm).
    world
        .add_particle(V3::new(1e-3, 0.0, 0.05 + r + 1e-3), V3::ZERO, r)
        .unwrap();
    world
        .add_particle(V3::new(-0.01, 0.0, 0.05 + r + 1e-3), V3::ZERO, r)
        .unwrap();
    world.run((0.15 / world.dt()) as usize);
    let p = &world.particles;
    // Resting on the round face: its centre R + r from the axis, less a Hertz overlap.
    let d = (p.pos[0].x.powi(2) + p.pos[0].z.powi(2)).sqrt();
    assert!(d > 0.05 + 0.99 * r && d < 0.05 + r, "{d} m from the axis");
    // The back half is the plate's: nothing there holds the grain.
    assert!(p.pos[1].z < 0.0, "{:?}", p.pos[1]);
}

/// The Verlet skin only decides how often the neighbour list is rebuilt: a fill (walls at
/// rest) comes out the same to the last bit with a 0.3 R and a 1.0 R skin.
#[test]
fn skin_does_not_change_a_fill() {
    use terrain::dem::DemParams;
    use terrain::dem::rigs::bin::{BinSpec, FILL_FRICTION, fill};
    let spec = BinSpec {
        length_m: 0.12,
        width_m: 0.12,
        depth_m: 0.06,
        radius_m: 6e-3,
        radius_spread: 0.1,
        settle_s: 0.05,
        fill_friction: FILL_FRICTION,
        seed: 3,
    };
    let bits = |skin: f64| {
        let params = DemParams {
            skin_m: skin * spec.min_radius(),
            ..DemParams::table1(spec.min_radius()).unwrap()
        };
        let bed = fill(&spec, params).unwrap();
        bed.world
            .particles
            .pos
            .iter()
            .flat_map(|p| p.to_array())
            .map(f64::to_bits)
            .collect::<Vec<u64>>()
    };
    let (a, b) = (bits(0.3), bits(1.0));
    assert!(a == b, "positions differ with the skin");
}

/// The same with the belt moving: the skin changes when the list and the belt's contact
/// candidates are rebuilt, not what any contact does (an idler's candidates once missed
/// grains crossing its axis plane, and the runs differed with the skin).
#[test]
fn skin_does_not_change_a_moving_belt() {
    let b = belt();
    let bits = |skin: f64| {
        let spec = PatchSpec {
            skin_per_radius: skin,
            ..small_lane(8.0, 0.2, 0.1, 0.2)
        };
        let mut patch = DemPatch::new(&spec, b, V3::ZERO).unwrap();
        let r = DeadLoadRig {
            load_n: LOAD_N,
            belt_speed_m_s: 1.0,
            slip: 0.3,
            settle_s: 0.05,
            travel_s: 0.1,
            window_s: 0.1,
            dt_s: DT,
        }
        .run(&mut patch, V3::ZERO)
        .unwrap();
        let bits: Vec<u64> = patch
            .world()
            .particles
            .pos
            .iter()
            .flat_map(|p| p.to_array())
            .map(f64::to_bits)
            .collect();
        (bits, r.tractive_n.to_bits(), r.step_times.rebuilds)
    };
    let (a, b) = (bits(0.3), bits(1.0));
    assert!(
        a.2 > b.2,
        "rebuilds {} and {}: the skins did matter to the list",
        a.2,
        b.2
    );
    assert!(a.0 == b.0 && a.1 == b.1, "the run differs with the skin");
}

#[test]
fn a_set_lane_sizes_the_patch_and_a_bad_one_is_refused_with_its_range() {
    let b = belt();
    let lane = LaneSize {
        depth_m: Some(0.55),
        wall_gap_m: Some(0.3),
        ..LaneSize::default()
    };
    let spec = PatchSpec::for_belt(&b, 5.0, lane).unwrap();
    assert_eq!(spec.depth_m, 0.55);
    assert!((spec.width_m - (b.width_m + 0.6)).abs() < 1e-12);
    let default = PatchSpec::for_belt(&b, 5.0, LaneSize::default()).unwrap();
    assert_eq!(default.depth_m, 0.4);
    assert!((default.width_m - (b.width_m + 0.4)).abs() < 1e-12);
    // 15 mm particles: 8 diameters are 0.24 m of depth, 2 are 0.06 m of wall gap.
    let shallow = LaneSize {
        depth_m: Some(0.2),
        ..LaneSize::default()
    };
    let e = PatchSpec::for_belt(&b, 5.0, shallow)
        .unwrap_err()
        .to_string();
    assert!(e.contains("depth_m") && e.contains("0.24 ..= 3 m"), "{e}");
    for gap in [f64::NAN, -0.1, 0.05, 3.5] {
        let lane = LaneSize {
            wall_gap_m: Some(gap),
            ..LaneSize::default()
        };
        let e = lane.validate("lane", 5.0).unwrap_err().to_string();
        assert!(
            e.contains("wall_gap_m") && e.contains("0.06 ..= 3 m"),
            "{gap}: {e}"
        );
    }
}

#[test]
fn a_patch_too_large_to_hold_is_refused_before_it_is_filled() {
    // 3 mm particles in a 3 m deep lane: some 10^8 grains.
    let lane = LaneSize {
        depth_m: Some(3.0),
        wall_gap_m: Some(1.0),
        ..LaneSize::default()
    };
    let spec = PatchSpec::for_belt(&belt(), 1.0, lane).unwrap();
    let e = DemPatch::new(&spec, belt(), V3::ZERO)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("particle count") && e.contains("at most 5000000"),
        "{e}"
    );
}

fn env_f64(name: &str, default: f64) -> f64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// The laid sand stays where it was laid: with the belt 1 m above it, the equal-volume surface
/// under the post track's footprint falls by less than a tenth of a grain radius in 0.5 s in
/// a 0.7 m deep lane of 24 mm grains. The lane's rear end is a free face; with the old 0.15 m
/// trail its slump reached under the belt (at 15 mm grains the footprint fell 0.9, 7.3 and
/// 18.9 mm in 0.75 s in lanes 0.4, 0.55 and 0.7 m deep). As a study: `DEM_SCALE`,
/// `DEM_DEPTH_M`, `DEM_TRAIL_M`, `DEM_SETTLE_S`, with `--nocapture`.
#[test]
fn the_laid_sand_does_not_slump_under_the_belt() {
    let scale = env_f64("DEM_SCALE", 8.0);
    let settle = env_f64("DEM_SETTLE_S", 0.5);
    let belt = post_track_belt();
    let lane = LaneSize {
        depth_m: Some(env_f64("DEM_DEPTH_M", 0.7)),
        ..LaneSize::default()
    };
    let base = PatchSpec::for_belt(&belt, scale, lane).unwrap();
    let spec = PatchSpec {
        trail_m: env_f64("DEM_TRAIL_M", base.trail_m),
        ..base
    };
    let mut patch = DemPatch::new(&spec, belt, V3::ZERO).unwrap();
    let footprint = |p: &DemPatch| {
        let (hx, hy) = (0.5 * belt.length_m, 0.5 * belt.width_m);
        equal_volume_surface(p.world(), [-hx, hx], [-hy, hy])
    };
    let before = footprint(&patch);
    let state = BeltState {
        centre: V3::new(0.0, 0.0, 1.0),
        rotation: Rot3::IDENTITY,
        velocity: V3::ZERO,
        angular_velocity: V3::ZERO,
        belt_speed_m_s: 0.0,
    };
    for _ in 0..(settle / DT).round() as usize {
        patch.step(&state, DT).unwrap();
    }
    let fell = before - footprint(&patch);
    let radius = spec.coarse_graining.radius();
    eprintln!(
        "scale {scale}, {} m deep, trail {} m, {} particles: the footprint's surface fell {:.1} mm \
         in {settle} s",
        spec.depth_m,
        spec.trail_m,
        patch.world().particles.len(),
        fell * 1e3
    );
    assert!(fell.abs() < 0.1 * radius, "fell {fell} m");
}

/// The sand more than `free_m` ahead of the belt's front or behind its rear (the idlers' far
/// points) is held still, and only that sand: the free zone follows the belt as it advances,
/// and a grain held over a step has not moved.
#[test]
fn the_far_field_is_held_and_the_free_zone_follows_the_belt() {
    let b = belt();
    let spec = PatchSpec {
        free_m: 0.1,
        ..small_lane(8.0, 0.2, 0.4, 0.2)
    };
    let mut patch = DemPatch::new(&spec, b, V3::ZERO).unwrap();
    let reach = 0.5 * b.length_m + spec.idler_radius_m;
    let (mut held_seen, mut before) = (0, None::<(Vec<bool>, Vec<V3>)>);
    for k in 0..60 {
        let centre = V3::new(V * k as f64 * DT, 0.0, 0.0);
        let state = BeltState {
            centre,
            rotation: Rot3::IDENTITY,
            velocity: V3::new(V, 0.0, 0.0),
            angular_velocity: V3::ZERO,
            belt_speed_m_s: V / 0.8,
        };
        let load = patch.step(&state, DT).unwrap();
        assert!(load.tractive_n.is_finite() && load.normal_n.is_finite());
        let p = &patch.world().particles;
        // The window is set from the step's starting pose: a held grain has not moved since,
        // a free one has moved less than 5 mm in the step.
        let (lo, hi) = (centre.x - reach - 0.1, centre.x + reach + 0.1);
        for (x, &held) in p.pos.iter().zip(&p.held) {
            if held {
                assert!(x.x < lo || x.x > hi, "held at x {} in {lo} ..= {hi}", x.x);
            } else {
                assert!(x.x > lo - 5e-3 && x.x < hi + 5e-3, "free at x {}", x.x);
            }
        }
        assert_eq!(load.held, p.held.iter().filter(|h| **h).count());
        held_seen = held_seen.max(load.held);
        if let Some((h0, x0)) = &before
            && h0.len() == p.len()
        {
            for i in 0..p.len() {
                if h0[i] && p.held[i] {
                    assert_eq!(x0[i], p.pos[i], "held grain {i} moved");
                }
            }
        }
        before = Some((p.held.clone(), p.pos.clone()));
    }
    assert!(held_seen > 0, "nothing was held");
}
