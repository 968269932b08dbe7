//! Studies of the DEM patch on the dead-load rig (`terrain::dem::rigs::patch_rig`), ignored by
//! default (minutes each); they print tables. `cargo test --workspace --locked --test
//! dem_patch_study -- --ignored --nocapture <name>`.
//!
//! - `profile`: where the wall clock goes at 15 mm particles (scale 5) under the post
//!   vehicle's track (0.87 × 0.34 m, 10 kN: its static share of 4079 kg), slip 0.1 at 1 m/s.

use std::time::Instant;

use terrain::dem::V3;
use terrain::dem::rigs::belt::BeltSpec;
use terrain::dem::rigs::patch::{DemPatch, PatchSpec};
use terrain::dem::rigs::patch_rig::{DeadLoadRig, RigRun};

fn env_f64(name: &str, default: f64) -> f64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// The post vehicle's track (`assets/vehicles/post.tracks.toml`, grouser base from the
/// calibration), as `sim::track_soil::belt_of` makes it.
fn post_belt() -> BeltSpec {
    BeltSpec {
        length_m: 0.87,
        width_m: 0.34,
        grouser_height_m: 3.864e-3,
        grouser_spacing_m: 0.113611,
        grouser_thickness_m: 0.05,
        v_angle_rad: 16.52f64.to_radians(),
        plate_thickness_m: 0.05,
    }
}

fn print_run(label: &str, r: &RigRun) {
    let t = &r.step_times;
    let per = |s: f64| s / r.sim_s;
    eprintln!(
        "{label}: tractive {:.0} N, vertical {:.0} N, sinkage {:.1} mm ({:+.1} mm/s), particles \
         {} → {}, recycled +{} −{}, {} sub-steps/step, {:.2} s wall per sim s",
        r.tractive_n,
        r.vertical_n,
        r.sinkage_m * 1e3,
        r.sinkage_rate_m_s * 1e3,
        r.particles.0,
        r.particles.1,
        r.recycled.0,
        r.recycled.1,
        r.substeps,
        r.wall_s_per_sim_s()
    );
    eprintln!(
        "  per sim s: integrate {:.2} s, rebuild {:.2} s ({} builds, {:.0} per sim s), pairs {:.2} s, \
         surfaces {:.2} s, gather {:.2} s, recycle {:.2} s, other {:.2} s ({} DEM steps per sim s)",
        per(t.integrate_s),
        per(t.rebuild_s),
        t.rebuilds,
        t.rebuilds as f64 / r.sim_s,
        per(t.pairs_s),
        per(t.surfaces_s),
        per(t.gather_s),
        per(r.recycle_s),
        per(r.wall_s - t.total_s() - r.recycle_s),
        (t.steps as f64 / r.sim_s).round()
    );
}

#[test]
#[ignore = "profile, minutes; run explicitly"]
fn profile() {
    let scale = env_f64("DEM_PATCH_SCALE", 5.0);
    let belt = BeltSpec {
        grouser_height_m: env_f64("DEM_PATCH_GROUSER_M", post_belt().grouser_height_m),
        ..post_belt()
    };
    let spec = PatchSpec::for_belt(&belt, scale).unwrap();
    let t0 = Instant::now();
    let mut patch = DemPatch::new(&spec, belt, V3::ZERO).unwrap();
    eprintln!(
        "fill: {:.1} s wall, {} particles",
        t0.elapsed().as_secs_f64(),
        patch.world().particles.len()
    );
    let rig = DeadLoadRig {
        load_n: 10_000.0,
        belt_speed_m_s: 1.0,
        slip: 0.1,
        settle_s: 0.1,
        travel_s: env_f64("DEM_PATCH_TRAVEL_S", 0.4),
        window_s: 0.1,
        dt_s: 0.004,
    };
    let r = rig.run(&mut patch, V3::ZERO).unwrap();
    print_run(&format!("scale {scale}"), &r);
    let p = &patch.world().particles;
    let mut fast: Vec<usize> = (0..p.len()).collect();
    fast.sort_by(|&a, &b| p.vel[b].norm2().total_cmp(&p.vel[a].norm2()));
    for &i in fast.iter().take(8) {
        eprintln!("  fast: {:.2} m/s at {:?}", p.vel[i].norm(), p.pos[i]);
    }
}
