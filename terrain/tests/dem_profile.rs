//! A fixed DEM workload for profiling: a small settled bed stepped a fixed number of times.
//! The steps run on rayon's worker threads, so count them with `RAYON_NUM_THREADS=1
//! valgrind --tool=callgrind --dump-before='*steady_steps*'` (the last dump is the steps) or
//! as the difference from a run with `DEM_PROFILE_STEPS=0`. Ignored by default: it measures
//! nothing, it is a harness. `DEM_PROFILE_N` (particles, default 1000) and
//! `DEM_PROFILE_STEPS` (default 200) size it; `DEM_PROFILE_SKIN` sets the Verlet skin in
//! minimum radii; `DEM_PROFILE_TILE` = k tiles the settled bed k × k (a large bed without
//! settling it). It prints a checksum of the final positions to compare builds bit for bit.

use terrain::dem::rigs::bin::{BinSpec, FILL_FRICTION, fill};
use terrain::dem::{DemParams, DemWorld};

fn env(name: &str, default: usize) -> usize {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

#[inline(never)]
fn steady_steps(world: &mut DemWorld, steps: usize) {
    world.run(steps);
}

#[test]
#[ignore = "profiling harness, run explicitly"]
fn profile_settled_bed() {
    let n = env("DEM_PROFILE_N", 1000);
    let steps = env("DEM_PROFILE_STEPS", 200);
    let r = 6e-3;
    let v = n as f64 * 4.0 / 3.0 * std::f64::consts::PI * r * r * r / 0.62;
    let side = (2.0 * v).cbrt();
    let spec = BinSpec {
        length_m: side,
        width_m: side,
        depth_m: 0.5 * side,
        radius_m: r,
        radius_spread: 0.1,
        settle_s: 0.05,
        fill_friction: FILL_FRICTION,
        seed: 1,
    };
    let mut params = DemParams::table1(spec.min_radius()).unwrap();
    if let Some(k) = std::env::var("DEM_PROFILE_SKIN")
        .ok()
        .and_then(|v| v.parse::<f64>().ok())
    {
        params.skin_m = k * spec.min_radius();
    }
    let mut bed = fill(&spec, params).unwrap();
    let tile = env("DEM_PROFILE_TILE", 1);
    if tile > 1 {
        bed = terrain::dem::rigs::bench::tiled(&bed, tile, tile).unwrap();
    }
    let t0 = std::time::Instant::now();
    steady_steps(&mut bed.world, steps);
    let s = t0.elapsed().as_secs_f64();
    let np = bed.world.particles.len();
    // A checksum of the final state, to compare builds bit for bit.
    let sum = bed.world.particles.pos.iter().fold(0u64, |h, p| {
        [p.x, p.y, p.z]
            .iter()
            .fold(h, |h, c| h.rotate_left(5) ^ c.to_bits())
    });
    eprintln!(
        "{np} particles, {steps} steps: {:.3} M particle-steps/s, state checksum {sum:016x}",
        (np * steps) as f64 / s / 1e6
    );
}
