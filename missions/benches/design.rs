//! Optimiser wall time (one WOA run, 30 whales × 500 iterations, and the grid cross-check) and
//! analytic sweep throughput (designs per second) on the calibrated beach sand.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use missions::calibration::Calibration;
use missions::optimize::woa::{self, WoaSettings};
use missions::optimize::{TrackProblem, default_max_ground_pressure, design, grid};
use missions::sweep::{self, Plan, Shard};
use terrain::constraints::PowerLimit;
use vehicle_models::design_space::TABLE4;

fn bench(c: &mut Criterion) {
    let problem = TrackProblem {
        calibration: Calibration::builtin().unwrap(),
        space: TABLE4,
        power: PowerLimit::default(),
        weight_n: 10_000.0,
        max_ground_pressure_pa: default_max_ground_pressure(),
    };
    let bounds = TABLE4.bounds();
    let mut g = c.benchmark_group("optimize");
    g.sample_size(20);
    g.bench_function("woa_30x500", |b| {
        b.iter(|| {
            let s = WoaSettings {
                whales: 30,
                iterations: 500,
                seed: black_box(1),
            };
            woa::maximise(|x| problem.fitness(&design(x)), &bounds, &s)
        })
    });
    g.sample_size(10);
    g.bench_function("grid_9x14", |b| {
        b.iter(|| grid::search(black_box(&problem), 9, 14))
    });
    g.finish();

    let plan =
        Plan::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/sweeps/grouser.toml"))
            .unwrap();
    let mut g = c.benchmark_group("sweep");
    g.throughput(Throughput::Elements(plan.total_cases() as u64));
    g.sample_size(20);
    g.bench_function("analytic_grouser_plan", |b| {
        b.iter(|| {
            sweep::run(
                black_box(&plan),
                Shard { k: 1, n: 1 },
                &Default::default(),
                || {},
            )
            .unwrap()
        })
    });
    g.finish();

    let mut vehicle_plan = Plan::load(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/sweeps/vehicle-grouser.toml"),
    )
    .unwrap();
    vehicle_plan.grid.grouser_height_mm = sweep::Axis::Values(vec![3.864]);
    let mut g = c.benchmark_group("sweep");
    g.throughput(Throughput::Elements(1));
    g.sample_size(10);
    g.bench_function("vehicle_case", |b| {
        b.iter(|| {
            sweep::run(
                black_box(&vehicle_plan),
                Shard { k: 1, n: 1 },
                &Default::default(),
                || {},
            )
            .unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
