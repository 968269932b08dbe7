//! The towed pipeline against closed forms: circular-segment buoyancy, Archimedes' draft of a
//! floating pipe, cross-flow drag, μ·W hitch tension on flat sand, and spec validation.

use glam::{DVec3, Vec3};
use rapier3d::prelude::*;
use sim::pipeline::{
    Pipeline, PipelineError, PipelineNumerics, PipelineSpec, circular_segment_area,
};
use sim::water::Water;

const DT: f32 = 0.004;

fn world() -> PhysicsWorld {
    PhysicsWorld {
        gravity: Vec3::new(0.0, 0.0, -terrain::GRAVITY as f32),
        integration_parameters: IntegrationParameters {
            dt: DT,
            num_solver_iterations: 2,
            ..IntegrationParameters::default()
        },
        ..PhysicsWorld::default()
    }
}

fn build(w: &mut PhysicsWorld, spec: PipelineSpec, front: DVec3) -> Pipeline {
    Pipeline::build(
        spec,
        PipelineNumerics::default(),
        &mut w.bodies,
        &mut w.impulse_joints,
        front,
        DVec3::NEG_X,
    )
    .unwrap()
}

/// Area of a circle of radius `r` below height `h` above its bottom, by the midpoint rule on
/// chord widths 2√(r² − y²): independent of the closed form under test.
fn segment_area_numeric(r: f64, h: f64) -> f64 {
    let n = 200_000;
    let dy = h / n as f64;
    (0..n)
        .map(|k| {
            let y = -r + (k as f64 + 0.5) * dy;
            2.0 * (r * r - y * y).max(0.0).sqrt() * dy
        })
        .sum()
}

#[test]
fn circular_segment_area_matches_integration() {
    let r = 0.125;
    for h in [0.0, 0.01, 0.05, 0.125, 0.2, 0.249, 0.25] {
        let a = circular_segment_area(r, h);
        let n = segment_area_numeric(r, h);
        assert!((a - n).abs() < 1e-9, "h {h}: {a} vs {n}");
    }
    assert!((circular_segment_area(r, r) - 0.5 * std::f64::consts::PI * r * r).abs() < 1e-15);
    assert_eq!(circular_segment_area(r, -1.0), 0.0);
    assert_eq!(circular_segment_area(r, 1.0), std::f64::consts::PI * r * r);
}

/// A pipe whose mass per metre equals ρ·A(h) floats with its bottom h below the surface.
#[test]
fn floating_pipe_settles_at_archimedes_draft() {
    let water = Water::sea(0.0);
    let r = 0.125;
    for draft in [0.3 * 2.0 * r, r, 0.8 * 2.0 * r] {
        let spec = PipelineSpec {
            segments: 3,
            mass_per_m_kg_m: water.density_kg_m3 * segment_area_numeric(r, draft),
            ..PipelineSpec::default()
        };
        let mut w = world();
        // Released level with its bottom at the surface, over a seabed 5 m down.
        let mut pipe = build(&mut w, spec, DVec3::new(0.0, 0.0, r));
        for _ in 0..(20.0 / DT) as usize {
            pipe.apply_forces(&mut w.bodies, Some(&water), &|_, _| -5.0);
            w.step();
        }
        for &h in pipe.segments() {
            let z = f64::from(w.bodies[h].translation().z);
            let got = water.level_m - (z - r);
            let err = got / draft - 1.0;
            println!("draft {got:.5} m vs {draft:.5} m: relative error {err:+.2e}");
            assert!(err.abs() < 0.01, "draft {got} vs {draft}");
        }
    }
}

#[test]
fn submerged_drag_opposes_motion_grows_with_speed_and_matches_its_law() {
    let water = Water::sea(10.0);
    let spec = PipelineSpec {
        segments: 1,
        ..PipelineSpec::default()
    };
    let d = spec.outer_diameter_m;
    let l = spec.segment_length_m;
    let buoyancy = water.specific_weight() * std::f64::consts::PI * 0.25 * d * d * l;
    let mut previous = 0.0;
    for u in [0.1, 0.5, 1.0, 2.0] {
        for dir in [
            DVec3::Y,
            DVec3::new(0.0, 0.6, -0.8),
            DVec3::new(0.8, 0.6, 0.0),
        ] {
            let mut w = world();
            let mut pipe = build(&mut w, spec, DVec3::ZERO);
            let h = pipe.segments()[0];
            w.bodies[h].set_linvel((dir * u).as_vec3(), true);
            pipe.apply_forces(&mut w.bodies, Some(&water), &|_, _| -50.0);
            let drag = w.bodies[h].user_force().as_dvec3() - DVec3::Z * buoyancy;
            assert!(drag.dot(dir) < 0.0, "drag {drag:?} at {dir:?}·{u}");
            // Along the axis (x) only skin friction acts; across it ½ρC_n·D·L·u².
            let (ua, un) = (dir.x * u, (dir.y * dir.y + dir.z * dir.z).sqrt() * u);
            let law = 0.5
                * water.density_kg_m3
                * l
                * (spec.normal_drag * d * un * un)
                    .hypot(spec.axial_drag * std::f64::consts::PI * d * ua * ua);
            assert!(
                (drag.length() / law - 1.0).abs() < 1e-4,
                "{} vs {law}",
                drag.length()
            );
            if dir == DVec3::Y {
                assert!(drag.length() > previous);
                previous = drag.length();
            }
        }
    }
}

/// What tows the pipe.
#[derive(Clone, Copy)]
enum Tow {
    /// A kinematic carriage at a set speed.
    Carriage,
    /// A free 10 t body (rotations and vertical translation locked) under a proportional speed
    /// controller, the mass ratio of the vehicle pulling 100 kg segments.
    Vehicle,
}

/// Where the pipe is towed.
#[derive(Clone, Copy)]
enum Scene {
    /// Dry sand, a plane rising at this angle toward +x, rad.
    Sand(f64),
    /// Sea water at level 0 over a seabed 5 m down; the pipe's axis starts at the surface.
    Afloat,
}

/// Tows `spec` in `scene` toward +x at `speed` m/s for 10 s to reach steady state, then
/// returns the mean hitch tension over 10 s, N, after checking that the tail moves with the tow.
fn steady_tension(spec: PipelineSpec, scene: Scene, tow: Tow, speed: f64) -> f64 {
    let r = 0.5 * spec.outer_diameter_m;
    let (up, front, ground, water): (_, _, Box<dyn Fn(f64, f64) -> f64>, _) = match scene {
        Scene::Sand(slope) => {
            let normal = DVec3::new(-slope.sin(), 0.0, slope.cos());
            // Tow line along the slope: at the axis height of the pipe resting on its ground
            // spring, sunk by the static g·cos θ/ω² along the normal.
            let omega = std::f64::consts::TAU * PipelineNumerics::default().contact_frequency_hz;
            let sink = terrain::GRAVITY * slope.cos() / (omega * omega);
            let tan = slope.tan();
            (
                DVec3::new(slope.cos(), 0.0, slope.sin()),
                normal * (r - sink),
                Box::new(move |x, _| x * tan),
                None,
            )
        }
        Scene::Afloat => (
            DVec3::X,
            DVec3::ZERO,
            Box::new(|_, _| -5.0),
            Some(Water::sea(0.0)),
        ),
    };
    let mut w = world();
    let mut pipe = Pipeline::build(
        spec,
        PipelineNumerics::default(),
        &mut w.bodies,
        &mut w.impulse_joints,
        front,
        -up,
    )
    .unwrap();
    let body = match tow {
        Tow::Carriage => {
            RigidBodyBuilder::kinematic_velocity_based().linvel((up * speed).as_vec3())
        }
        Tow::Vehicle => RigidBodyBuilder::dynamic()
            .additional_mass(10_000.0)
            .lock_rotations()
            .enabled_translations(true, true, false)
            .linvel((up * speed).as_vec3())
            .gravity_scale(0.0)
            .can_sleep(false),
    };
    let tow_body = w.insert_body(body.translation(front.as_vec3()));
    pipe.hitch(tow_body, [0.0; 3]);
    let (settle, measure) = ((10.0 / DT) as usize, (10.0 / DT) as usize);
    let mut sum = 0.0;
    for k in 0..settle + measure {
        if let Tow::Vehicle = tow {
            // 2·10⁵ N·s/m: a 50 ms time constant on 10 t.
            let rb = &mut w.bodies[tow_body];
            rb.reset_forces(true);
            let drive = 2.0e5 * (speed - f64::from(rb.linvel().x));
            rb.add_force(Vec3::new(drive as f32, 0.0, 0.0), true);
        }
        let t = pipe
            .apply_forces(&mut w.bodies, water.as_ref(), &ground)
            .hitch_tension_n;
        if k >= settle {
            sum += t;
        }
        w.step();
    }
    // Joint stretch: the largest gap between consecutive segments' ends.
    let half = Vec3::new(0.5 * spec.segment_length_m as f32, 0.0, 0.0);
    let gap = pipe
        .segments()
        .windows(2)
        .map(|p| {
            let (a, b) = (&w.bodies[p[0]], &w.bodies[p[1]]);
            (a.position().transform_point(-half) - b.position().transform_point(half)).length()
        })
        .fold(0.0f32, f32::max);
    println!("max joint gap {:.2} mm", gap * 1e3);
    let tail = w.bodies[*pipe.segments().last().unwrap()]
        .linvel()
        .as_dvec3();
    let tow_speed = w.bodies[tow_body].linvel().as_dvec3();
    assert!(
        (tail - tow_speed).length() < 0.01,
        "tail {tail:?} vs tow {tow_speed:?}"
    );
    sum / measure as f64
}

/// Dragged steadily along flat dry sand, the hitch carries the Coulomb friction of the whole
/// pipe, μ·M·g (the regularisation v/√(v² + v₀²) costs 0.02 % at 0.5 m/s).
#[test]
fn dry_pipe_on_flat_sand_needs_mu_times_weight() {
    let long = PipelineSpec::default();
    let short = PipelineSpec {
        segments: 8,
        segment_length_m: 3.0,
        mass_per_m_kg_m: 45.0,
        friction: 0.35,
        ..PipelineSpec::default()
    };
    for (spec, tow, name) in [
        (long, Tow::Carriage, "20 × 5 m, carriage"),
        (short, Tow::Carriage, "8 × 3 m, carriage"),
        (long, Tow::Vehicle, "20 × 5 m, 10 t vehicle"),
    ] {
        let mean = steady_tension(spec, Scene::Sand(0.0), tow, 0.5);
        let expected = spec.friction * spec.mass_kg() * terrain::GRAVITY;
        let err = mean / expected - 1.0;
        println!(
            "{name}: tension {mean:.1} N vs μW {expected:.1} N: {:+.3} %",
            err * 100.0
        );
        assert!(err.abs() < 0.10, "{name}: tension {mean} vs {expected}");
    }
}

/// Up a plane slope θ the hitch carries friction on the normal load plus the weight's
/// component along the slope: M·g·(μ·cos θ + sin θ).
#[test]
fn dry_pipe_up_a_slope_needs_friction_plus_grade() {
    let spec = PipelineSpec::default();
    for deg in [5.0f64, 15.0] {
        let theta = deg.to_radians();
        let mean = steady_tension(spec, Scene::Sand(theta), Tow::Carriage, 0.5);
        let expected =
            spec.mass_kg() * terrain::GRAVITY * (spec.friction * theta.cos() + theta.sin());
        let err = mean / expected - 1.0;
        println!(
            "{deg}°: tension {mean:.1} N vs {expected:.1} N: {:+.3} %",
            err * 100.0
        );
        assert!(err.abs() < 0.10, "{deg}°: tension {mean} vs {expected}");
    }
}

/// Towed along its axis afloat, half submerged, the pipe needs only its axial skin friction:
/// ½ρ·C_f·(πD·L·½)·u² over the wetted half of its surface.
#[test]
fn floating_pipe_towed_axially_needs_its_skin_friction() {
    let water = Water::sea(0.0);
    let r = 0.125;
    let spec = PipelineSpec {
        mass_per_m_kg_m: water.density_kg_m3 * 0.5 * std::f64::consts::PI * r * r,
        ..PipelineSpec::default()
    };
    for speed in [1.0, 2.0] {
        let mean = steady_tension(spec, Scene::Afloat, Tow::Carriage, speed);
        let wetted = std::f64::consts::PI * spec.outer_diameter_m * spec.length_m() * 0.5;
        let expected = 0.5 * water.density_kg_m3 * spec.axial_drag * wetted * speed * speed;
        let err = mean / expected - 1.0;
        println!(
            "afloat at {speed} m/s: tension {mean:.2} N vs {expected:.2} N: {:+.3} %",
            err * 100.0
        );
        assert!(err.abs() < 0.10, "tension {mean} vs {expected}");
    }
}

#[test]
fn bad_specs_name_the_field_and_range() {
    let good = PipelineSpec::default();
    assert!(good.validate().is_ok());
    let cases = [
        (
            PipelineSpec {
                segments: 0,
                ..good
            },
            "segments",
        ),
        (
            PipelineSpec {
                segment_length_m: -1.0,
                ..good
            },
            "segment_length_m",
        ),
        (
            PipelineSpec {
                outer_diameter_m: f64::NAN,
                ..good
            },
            "outer_diameter_m",
        ),
        (
            PipelineSpec {
                mass_per_m_kg_m: 1e6,
                ..good
            },
            "mass_per_m_kg_m",
        ),
        (
            PipelineSpec {
                friction: -0.1,
                ..good
            },
            "friction",
        ),
        (
            PipelineSpec {
                normal_drag: 9.0,
                ..good
            },
            "normal_drag",
        ),
        (
            PipelineSpec {
                axial_drag: -1.0,
                ..good
            },
            "axial_drag",
        ),
    ];
    for (spec, field) in cases {
        let err = spec.validate().unwrap_err();
        let PipelineError::OutOfRange { field: f, .. } = &err;
        assert_eq!(*f, field);
        let text = err.to_string();
        assert!(
            text.contains(field) && text.contains("allowed range"),
            "{text}"
        );
        let mut w = world();
        let built = Pipeline::build(
            spec,
            PipelineNumerics::default(),
            &mut w.bodies,
            &mut w.impulse_joints,
            DVec3::ZERO,
            DVec3::NEG_X,
        );
        assert_eq!(built.unwrap_err().to_string(), text);
    }
    assert_eq!(
        PipelineSpec {
            segment_length_m: 60.0,
            ..good
        }
        .validate()
        .unwrap_err()
        .to_string(),
        "pipeline segment_length_m = 60 is outside the allowed range [0.1, 50] m"
    );
}

/// A pipe laid back down a 10° ramp rests on it: every segment end sits at the resting height
/// (ground + radius) and the chain keeps its segment length.
#[test]
fn a_laid_pipe_follows_the_ground() {
    let mut w = world();
    let spec = PipelineSpec {
        segments: 8,
        segment_length_m: 1.5,
        ..PipelineSpec::default()
    };
    let r = 0.5 * spec.outer_diameter_m;
    let slope = 10f64.to_radians().tan();
    // Ground falls toward −x below x = 0 (a beach face seen from the top).
    let ground = move |x: f64, _y: f64| if x < 0.0 { x * slope } else { 0.0 };
    let pipe = Pipeline::build_laid(
        spec,
        PipelineNumerics::default(),
        &mut w.bodies,
        &mut w.impulse_joints,
        DVec3::new(2.0, 0.0, r),
        DVec3::NEG_X,
        &|x, y| ground(x, y) + r,
    )
    .unwrap();
    for &h in pipe.segments() {
        let p = w.bodies[h].position();
        let axis = (p.rotation * Vec3::X).as_dvec3();
        let c = p.translation.as_dvec3();
        let back = c - axis * 0.75;
        let front = c + axis * 0.75;
        assert!((back.z - (ground(back.x, 0.0) + r)).abs() < 1e-4, "{back}");
        assert!((front - back).length() - 1.5 < 1e-5);
    }
}
