//! DEM throughput: particle-steps per second of a settled bed with the full contact model
//! (Hertz–Mindlin, tangential history, constant-torque rolling friction, five walls), and
//! how it grows with the particle count (2 k, 8 k, 32 k and a 2 × 2 tiling of the 32 k bed).
//! Criterion's "elements/s" is particle-steps/s.

use std::time::Duration;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use terrain::dem::rigs::bench::{bed_for, tiled};

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("dem_step");
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(5));
    let mut beds: Vec<_> = [2_000usize, 8_000, 32_000]
        .into_iter()
        .map(|n| bed_for(n).unwrap())
        .collect();
    // 128 k: the 32 k bed tiled 2 × 2 (settling it from scratch would take minutes).
    let big = tiled(&beds[2], 2, 2).unwrap();
    beds.push(big);
    for mut bed in beds {
        // Untimed steps build the neighbour list (and relax a tiled bed's joints).
        bed.world.run(20);
        let particles = bed.world.particles.len();
        g.throughput(Throughput::Elements(particles as u64));
        g.bench_with_input(
            BenchmarkId::from_parameter(particles),
            &particles,
            |b, _| b.iter(|| bed.world.step()),
        );
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
