//! Studies of the DEM patch on the dead-load rig (`terrain::dem::rigs::patch_rig`), ignored by
//! default (minutes each); they print tables. `cargo test --workspace --locked --test
//! dem_patch_study -- --ignored --nocapture <name>`.
//!
//! - `profile`: where the wall clock goes at 15 mm particles (scale 5) under the post
//!   vehicle's track (0.87 × 0.34 m, 10 kN: its static share of 4079 kg), slip 0.1 at 1 m/s.
//! - `lane`: sinkage and tractive force of that track against lane depth and width.
//! - `resolution`: a shorter track with grousers resolved at the finest of three particle
//!   scales, at slips 0.1 and 0.3; the finest is the reference, each coarser one's error.
//! - `long_advance`: particle count and resident memory over 100 m of recycling.

use std::time::Instant;

use terrain::dem::V3;
use terrain::dem::rigs::belt::BeltSpec;
use terrain::dem::rigs::bench::{POST_TRACK_LOAD_N, post_track_belt, post_track_rig};
use terrain::dem::rigs::patch::{DemPatch, LaneSize, PatchSpec};
use terrain::dem::rigs::patch_rig::{DeadLoadRig, RigRun};

fn env_f64(name: &str, default: f64) -> f64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// A comma-separated list of reals from the environment variable `name`, else `default`.
fn env_list(name: &str, default: &str) -> Vec<f64> {
    std::env::var(name)
        .unwrap_or_else(|_| default.into())
        .split(',')
        .map(|v| v.trim().parse().unwrap())
        .collect()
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
    let belt = post_track_belt();
    let default = PatchSpec::for_belt(&belt, scale, LaneSize::default()).unwrap();
    // `DEM_PATCH_SKIN` (minimum radii) times other skins.
    let spec = PatchSpec {
        skin_per_radius: env_f64("DEM_PATCH_SKIN", default.skin_per_radius),
        ..default
    };
    let t0 = Instant::now();
    let mut patch = DemPatch::new(&spec, belt, V3::ZERO).unwrap();
    eprintln!("fill: {:.1} s wall", t0.elapsed().as_secs_f64());
    let cpu0 = cpu_s();
    let r = post_track_rig(env_f64("DEM_PATCH_TRAVEL_S", 0.4))
        .run(&mut patch, V3::ZERO)
        .unwrap();
    eprintln!(
        "CPU (this process, all threads) {:.2} s per sim s",
        (cpu_s() - cpu0) / r.sim_s
    );
    print_run(&format!("scale {scale}"), &r);
}

/// CPU time of this process so far, user + system, s (Linux; 0 elsewhere).
fn cpu_s() -> f64 {
    std::fs::read_to_string("/proc/self/stat")
        .ok()
        .and_then(|s| {
            // Fields 14 and 15 (utime, stime, clock ticks), after the parenthesised name.
            let rest = s.rsplit_once(')')?.1;
            let f: Vec<&str> = rest.split_whitespace().collect();
            Some((f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?) / 100.0)
        })
        .unwrap_or(0.0)
}

/// The rig of the lane and resolution studies: `load_n` on the belt, belts at 1 m/s, rest
/// 0.1 s, travel `travel_s` (mean over its last 0.1 s).
fn rig(load_n: f64, slip: f64, travel_s: f64) -> DeadLoadRig {
    DeadLoadRig {
        load_n,
        belt_speed_m_s: 1.0,
        slip,
        settle_s: 0.1,
        travel_s,
        window_s: 0.1,
        dt_s: 0.004,
    }
}

#[test]
#[ignore = "lane study, minutes; run explicitly"]
fn lane() {
    let belt = post_track_belt();
    let scale = env_f64("DEM_PATCH_SCALE", 5.0);
    let base = PatchSpec::for_belt(&belt, scale, LaneSize::default()).unwrap();
    let travel = env_f64("DEM_PATCH_TRAVEL_S", 0.4);
    let gap = 0.5 * (base.width_m - belt.width_m);
    let mut cases: Vec<(f64, f64)> = env_list("DEM_PATCH_DEPTHS", "0.25,0.4,0.55")
        .into_iter()
        .map(|d| (d, gap))
        .collect();
    cases.extend(
        env_list("DEM_PATCH_GAPS", "0.1,0.3")
            .into_iter()
            .map(|g| (base.depth_m, g)),
    );
    eprintln!("scale {scale}, slip 0.1, {travel} s of travel");
    eprintln!(
        "| depth m | wall gap m | particles | tractive N | vertical N | sinkage mm | sinking mm/s | wall s per sim s |"
    );
    eprintln!("| --- | --- | --- | --- | --- | --- | --- | --- |");
    for (depth, gap) in cases {
        let spec = PatchSpec {
            depth_m: depth,
            width_m: belt.width_m + 2.0 * gap,
            ..base
        };
        let mut patch = DemPatch::new(&spec, belt, V3::ZERO).unwrap();
        let r = rig(POST_TRACK_LOAD_N, 0.1, travel)
            .run(&mut patch, V3::ZERO)
            .unwrap();
        eprintln!(
            "| {depth} | {gap:.2} | {} | {:.0} | {:.0} | {:.1} | {:+.0} | {:.1} |",
            r.particles.0,
            r.tractive_n,
            r.vertical_n,
            r.sinkage_m * 1e3,
            r.sinkage_rate_m_s * 1e3,
            r.wall_s_per_sim_s()
        );
    }
}

/// The resolution study's track: 0.3 × 0.15 m, 36 mm grousers at 0.1 m (2.25 particle
/// diameters at scale 2.67), 0.06 m idlers, 1530 N (the post vehicle's 34 kPa), in a lane
/// 0.1 m wider each side and 0.2 m deep, laid in 0.2 m slabs at every scale (the same lane).
fn study_patch(scale: f64) -> (BeltSpec, PatchSpec) {
    let belt = BeltSpec {
        length_m: 0.3,
        width_m: 0.15,
        grouser_height_m: 0.036,
        grouser_spacing_m: 0.1,
        grouser_thickness_m: 0.01,
        v_angle_rad: 0.0,
        plate_thickness_m: 0.05,
    };
    let spec = PatchSpec {
        width_m: belt.width_m + 0.2,
        depth_m: 0.2,
        lead_m: 0.15,
        trail_m: 0.1,
        slab_m: 0.2,
        idler_radius_m: 0.06,
        ..PatchSpec::for_belt(&belt, scale, LaneSize::default()).unwrap()
    };
    (belt, spec)
}

#[test]
#[ignore = "resolution study, tens of minutes; run explicitly"]
fn resolution() {
    let scales = env_list("DEM_PATCH_SCALES", "6,4,2.67");
    let travel = env_f64("DEM_PATCH_TRAVEL_S", 0.4);
    let mut rows = Vec::new();
    for &scale in &scales {
        let (belt, spec) = study_patch(scale);
        let t0 = Instant::now();
        let patch = DemPatch::new(&spec, belt, V3::ZERO).unwrap();
        let fill_s = t0.elapsed().as_secs_f64();
        for slip in [0.1, 0.3] {
            let r = rig(1530.0, slip, travel)
                .run(&mut patch.clone(), V3::ZERO)
                .unwrap();
            eprintln!(
                "scale {scale} (d = {:.0} mm, grouser {:.1} d), slip {slip}: tractive {:.0} N, \
                 vertical {:.0} N, sinkage {:.1} mm ({:+.0} mm/s), {} particles, fill {fill_s:.0} s, \
                 {:.1} s wall per sim s",
                6.0 * scale,
                belt.grouser_height_m / (6e-3 * scale),
                r.tractive_n,
                r.vertical_n,
                r.sinkage_m * 1e3,
                r.sinkage_rate_m_s * 1e3,
                r.particles.0,
                r.wall_s_per_sim_s()
            );
            rows.push((scale, slip, r));
        }
    }
    let finest = scales.iter().copied().fold(f64::INFINITY, f64::min);
    eprintln!("| scale | d mm | slip | tractive N | error | sinkage mm | error | particles |");
    eprintln!("| --- | --- | --- | --- | --- | --- | --- | --- |");
    for (scale, slip, r) in &rows {
        let reference = rows
            .iter()
            .find(|(s, i, _)| *s == finest && i == slip)
            .map(|x| x.2)
            .unwrap();
        let err = |a: f64, b: f64| 100.0 * (a - b) / b.abs();
        eprintln!(
            "| {scale} | {:.0} | {slip} | {:.0} | {:+.0} % | {:.1} | {:+.0} % | {} |",
            6.0 * scale,
            r.tractive_n,
            err(r.tractive_n, reference.tractive_n),
            r.sinkage_m * 1e3,
            err(r.sinkage_m, reference.sinkage_m),
            r.particles.0
        );
    }
}

/// Resident set size of this process, bytes (Linux), 0 elsewhere.
fn rss_bytes() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmRSS:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse::<u64>().ok())
        })
        .map_or(0, |kb| kb * 1024)
}

#[test]
#[ignore = "100 m of recycling, minutes; run explicitly"]
fn long_advance() {
    // Coarse sand and a fast belt: the bookkeeping of recycling, not the soil, is on test.
    let scale = env_f64("DEM_PATCH_SCALE", 10.0);
    let speed = env_f64("DEM_PATCH_SPEED", 4.0);
    let distance = env_f64("DEM_PATCH_DISTANCE_M", 100.0);
    let belt = post_track_belt();
    let spec = PatchSpec::for_belt(&belt, scale, LaneSize::default()).unwrap();
    let mut patch = DemPatch::new(&spec, belt, V3::ZERO).unwrap();
    let leg = 10.0;
    let legs = (distance / leg).ceil() as usize;
    let mut start = V3::ZERO;
    eprintln!("| travelled m | particles | recycled + | recycled − | RSS MB |");
    eprintln!("| --- | --- | --- | --- | --- |");
    for k in 0..=legs {
        if k > 0 {
            let r = DeadLoadRig {
                belt_speed_m_s: speed,
                settle_s: 0.0,
                travel_s: leg / (0.9 * speed),
                window_s: 0.1,
                ..rig(POST_TRACK_LOAD_N, 0.1, 0.0)
            }
            .run(&mut patch, start)
            .unwrap();
            start = V3::new(r.end_m[0], r.end_m[1], r.end_m[2]);
        }
        eprintln!(
            "| {:.0} | {} | {} | {} | {:.1} |",
            k as f64 * leg,
            patch.world().particles.len(),
            patch.recycled().0,
            patch.recycled().1,
            rss_bytes() as f64 / 1e6
        );
    }
}
