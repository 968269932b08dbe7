//! DEM throughput: particle-steps per second of a settled bed with the full contact model
//! (Hertz–Mindlin, tangential history, constant-torque rolling friction, five walls), and
//! how it grows with the particle count. Criterion's "elements/s" is particle-steps/s.

use std::time::Duration;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use terrain::dem::bench::bed_for;

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("dem_step");
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(5));
    for n in [2_000usize, 8_000, 32_000] {
        let mut bed = bed_for(n).unwrap();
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
