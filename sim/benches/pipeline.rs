//! Cost of a 20-segment pipeline towed on flat sand by a 10 t body at the vehicle world's
//! settings (4 ms step, 2 solver iterations): the pipeline's own forces, and forces plus the
//! rapier step (the pipeline's share of a beach-tow step; the towing body alone is negligible).

use criterion::{Criterion, criterion_group, criterion_main};
use glam::{DVec3, Vec3};
use rapier3d::prelude::*;
use sim::pipeline::{Pipeline, PipelineNumerics, PipelineSpec};

struct Tow {
    world: PhysicsWorld,
    pipe: Pipeline,
    vehicle: RigidBodyHandle,
}

const SPEED_M_S: f32 = 0.5;

fn flat(_: f64, _: f64) -> f64 {
    0.0
}

impl Tow {
    fn new() -> Self {
        let mut world = PhysicsWorld {
            gravity: Vec3::new(0.0, 0.0, -terrain::GRAVITY as f32),
            integration_parameters: IntegrationParameters {
                dt: 0.004,
                num_solver_iterations: 2,
                ..IntegrationParameters::default()
            },
            ..PhysicsWorld::default()
        };
        let spec = PipelineSpec::default();
        let front = DVec3::new(0.0, 0.0, 0.5 * spec.outer_diameter_m);
        let mut pipe = Pipeline::build(
            spec,
            PipelineNumerics::default(),
            &mut world.bodies,
            &mut world.impulse_joints,
            front,
            DVec3::NEG_X,
        )
        .unwrap();
        let vehicle = world.insert_body(
            RigidBodyBuilder::dynamic()
                .translation(front.as_vec3())
                .additional_mass(10_000.0)
                .lock_rotations()
                .enabled_translations(true, true, false)
                .linvel(Vec3::new(SPEED_M_S, 0.0, 0.0))
                .gravity_scale(0.0)
                .can_sleep(false),
        );
        pipe.hitch(vehicle, [0.0; 3]);
        let mut tow = Self {
            world,
            pipe,
            vehicle,
        };
        // Reach steady towing before measuring.
        for _ in 0..500 {
            tow.step();
        }
        tow
    }

    fn forces(&mut self) -> f64 {
        let rb = &mut self.world.bodies[self.vehicle];
        rb.reset_forces(true);
        let drive = 2.0e5 * (SPEED_M_S - rb.linvel().x);
        rb.add_force(Vec3::new(drive, 0.0, 0.0), true);
        self.pipe
            .apply_forces(&mut self.world.bodies, None, &flat)
            .hitch_tension_n
    }

    fn step(&mut self) {
        self.forces();
        self.world.step();
    }
}

fn bench(c: &mut Criterion) {
    let mut tow = Tow::new();
    c.bench_function("pipeline_20_forces", |b| b.iter(|| tow.forces()));
    let mut tow = Tow::new();
    c.bench_function("pipeline_20_step", |b| b.iter(|| tow.step()));
}

criterion_group!(benches, bench);
criterion_main!(benches);
