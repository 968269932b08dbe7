//! The moving DEM patch (`terrain::dem::rigs::patch`) under a belt whose motion is prescribed the
//! way the vehicle model prescribes it: a dead-loaded belt free to sink (mass W/g, the shoe
//! rig's vertical degree of freedom), moving forward at v with its surface running backward
//! at u, so the slip is i = 1 − v/u.

use terrain::dem::rigs::belt::BeltSpec;
use terrain::dem::rigs::patch::{BeltState, DemPatch, PatchSpec};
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

/// Mean tractive force, vertical force and final sinkage over the last `window_s` of
/// `travel_s` s at slip `slip` after `settle_s` s at rest; also the particle counts.
struct Run {
    tractive_n: f64,
    vertical_n: f64,
    sinkage_m: f64,
    particles: (usize, usize),
    recycled: (usize, usize),
}

fn run(patch: &DemPatch, slip: f64, settle_s: f64, travel_s: f64, window_s: f64) -> Run {
    let mut patch = patch.clone();
    let start = patch.world().particles.len();
    let mass = LOAD_N / terrain::GRAVITY;
    let mut state = BeltState {
        centre: V3::new(0.0, 0.0, 0.0),
        rotation: Rot3::IDENTITY,
        velocity: V3::ZERO,
        angular_velocity: V3::ZERO,
        belt_speed_m_s: 0.0,
    };
    let steps = ((settle_s + travel_s) / DT).round() as usize;
    let from = ((settle_s + travel_s - window_s) / DT).round() as usize;
    let (mut fx, mut fz, mut n) = (0.0, 0.0, 0);
    for k in 0..steps {
        let moving = k as f64 * DT >= settle_s;
        state.velocity.x = if moving { V } else { 0.0 };
        state.belt_speed_m_s = if moving { V / (1.0 - slip) } else { 0.0 };
        let load = patch.step(&state, DT).unwrap();
        // The rig: free vertical motion under the dead load (semi-implicit Euler).
        state.velocity.z += DT * (load.force_n[2] - LOAD_N) / mass;
        state.centre += state.velocity * DT;
        if k >= from {
            fx += load.tractive_n;
            fz += load.force_n[2];
            n += 1;
        }
    }
    Run {
        tractive_n: fx / n as f64,
        vertical_n: fz / n as f64,
        sinkage_m: patch.surface_z() - state.centre.z,
        particles: (start, patch.world().particles.len()),
        recycled: patch.recycled(),
    }
}

#[test]
fn patch_carries_the_belt_recycles_and_grips_harder_with_slip() {
    let b = belt();
    let spec = PatchSpec::for_belt(&b, 5.0).unwrap();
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
        // average (the rig's vertical momentum balance) and the belt has sunk into it.
        assert!(
            (r.vertical_n - LOAD_N).abs() < 0.15 * LOAD_N,
            "vertical {} N",
            r.vertical_n
        );
        assert!(r.sinkage_m > 0.0, "sinkage {} m", r.sinkage_m);
        // 0.18 m of travel against a 0.25 m lead: slabs were appended in front, sand
        // dropped behind, and the patch stays about its size.
        assert!(r.recycled.0 > 0 && r.recycled.1 > 0, "{:?}", r.recycled);
        let (a, b) = (r.particles.0 as f64, r.particles.1 as f64);
        assert!((b - a).abs() < 0.25 * a, "{a} → {b} particles");
    }
    // Janosi–Hanamoto in spirit (Wong, Theory of Ground Vehicles, §2.4): thrust grows with
    // slip. A freely rolling belt (i = 0) only meets resistance.
    assert!(
        slipping.tractive_n > rolling.tractive_n + 0.1 * LOAD_N,
        "i = 0.5: {} N, i = 0: {} N",
        slipping.tractive_n,
        rolling.tractive_n
    );
}
