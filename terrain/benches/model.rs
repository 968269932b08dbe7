//! Analytic model throughput: evaluations of the full single-track breakdown (eqs 19–28),
//! of the shoe model (eqs 8–18) and of the gradability root solve, per second.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use terrain::performance::{self, Operating};
use terrain::{Soil, TrackGeometry, grouser};

fn bench(c: &mut Criterion) {
    let soil = Soil::preset("beach-sand").unwrap();
    let track = TrackGeometry::from_mm_deg(340.0, 870.0, 3.864, 113.611, 16.52, 50.0).unwrap();
    let shoe = track.shoe();
    let op = Operating::new(10_000.0, 0.1, 0.0).unwrap();
    let mut g = c.benchmark_group("analytic");
    g.throughput(Throughput::Elements(1));
    g.bench_function("track_breakdown", |b| {
        b.iter(|| performance::evaluate(black_box(&soil), black_box(&track), black_box(&op)))
    });
    g.bench_function("shoe_thrust", |b| {
        b.iter(|| grouser::shoe_thrust(black_box(&soil), black_box(&shoe), 1000.0, 1.0))
    });
    g.bench_function("max_gradability", |b| {
        b.iter(|| performance::max_gradability(black_box(&soil), black_box(&track), 10_000.0, 0.1))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
