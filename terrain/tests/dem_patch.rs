//! The moving DEM patch (`terrain::dem::rigs::patch`) under a belt whose motion is prescribed the
//! way the vehicle model prescribes it: the dead-load rig (`patch_rig`: a belt free to sink,
//! mass W/g, moving forward at v with its surface running backward at u, so the slip is
//! i = 1 − v/u).

use terrain::dem::V3;
use terrain::dem::rigs::belt::BeltSpec;
use terrain::dem::rigs::patch::{DemPatch, PatchSpec};
use terrain::dem::rigs::patch_rig::{DeadLoadRig, RigRun};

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
    let b = belt();
    // A lane smaller than the default (which is sized for the vehicle's tracks), for speed:
    // this test is about the coupling, not the converged figures (`dem_patch_study.rs`).
    let spec = PatchSpec {
        width_m: b.width_m + 0.2,
        depth_m: 0.25,
        trail_m: 0.1,
        slab_m: 0.15,
        idler_radius_m: 0.05,
        ..PatchSpec::for_belt(&b, 5.0).unwrap()
    };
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
