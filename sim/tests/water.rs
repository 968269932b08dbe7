//! Water loads against closed forms: submerged volume of a box, Archimedes' draft of a floating
//! hull, its upright stability, drag, and the propulsor's thrust law and steady speed.

use glam::{DQuat, DVec3, Quat, Vec3};
use rapier3d::prelude::*;
use sim::water::{BoxHull, Propulsor, Water};

/// UATV hull: 40 kN weight.
const MASS_KG: f64 = 4079.0;
const SIZE_M: [f64; 3] = [3.2, 1.8, 1.0];

fn world() -> PhysicsWorld {
    PhysicsWorld {
        gravity: Vec3::new(0.0, 0.0, -terrain::GRAVITY as f32),
        integration_parameters: IntegrationParameters {
            dt: 0.004,
            num_solver_iterations: 2,
            ..IntegrationParameters::default()
        },
        ..PhysicsWorld::default()
    }
}

/// A solid box hull body of `MASS_KG` with its centre at `z` and roll `roll_rad`.
fn hull_body(w: &mut PhysicsWorld, z: f64, roll_rad: f64) -> RigidBodyHandle {
    let [a, b, c] = SIZE_M;
    let m = MASS_KG;
    let inertia = Vec3::new(
        (m * (b * b + c * c) / 12.0) as f32,
        (m * (a * a + c * c) / 12.0) as f32,
        (m * (a * a + b * b) / 12.0) as f32,
    );
    w.insert_body(
        RigidBodyBuilder::dynamic()
            .pose(Pose::from_parts(
                Vec3::new(0.0, 0.0, z as f32),
                Quat::from_rotation_x(roll_rad as f32),
            ))
            .additional_mass_properties(MassProperties::new(Vec3::ZERO, m as f32, inertia))
            .can_sleep(false),
    )
}

/// Steps `seconds` with buoyancy and drag (and `thrust` command on `propulsor`), returning the
/// last loads' buoyancy, N.
fn float(
    w: &mut PhysicsWorld,
    h: RigidBodyHandle,
    hull: &BoxHull,
    water: &Water,
    propulsor: Option<(&Propulsor, f64)>,
    seconds: f64,
) -> f64 {
    let mut buoyancy = 0.0;
    for _ in 0..(seconds / 0.004).round() as usize {
        let rb = &mut w.bodies[h];
        rb.reset_forces(true);
        rb.reset_torques(true);
        buoyancy = hull.apply(rb, water).buoyancy_n;
        if let Some((p, c)) = propulsor {
            p.apply(rb, c, buoyancy / (MASS_KG * water.gravity_m_s2));
        }
        w.step();
    }
    buoyancy
}

#[test]
fn submerged_volume_of_a_level_box_is_its_draft_prism() {
    let hull = BoxHull::new(SIZE_M);
    let centre = DVec3::new(1.0, -2.0, 0.3);
    for draft in [0.0, 0.1, 0.5, 0.69, 1.0] {
        let level = centre.z - 0.5 + draft;
        let s = hull.submerged(centre, DQuat::IDENTITY, level);
        let v = SIZE_M[0] * SIZE_M[1] * draft;
        assert!(
            (s.volume_m3 - v).abs() < 1e-9,
            "draft {draft}: {} vs {v}",
            s.volume_m3
        );
        if draft > 0.0 {
            let expected = DVec3::new(centre.x, centre.y, level - 0.5 * draft);
            assert!((s.centre_m - expected).length() < 1e-9, "{:?}", s.centre_m);
        }
    }
    // Wholly under and wholly out.
    let under = hull.submerged(centre, DQuat::from_rotation_z(0.7), 10.0);
    assert!((under.volume_m3 - hull.volume()).abs() < 1e-9);
    assert!((under.centre_m - centre).length() < 1e-9);
    assert_eq!(
        hull.submerged(centre, DQuat::IDENTITY, -10.0).volume_m3,
        0.0
    );
}

/// Rolled and pitched so the surface crosses all four edges along the body's z axis, the
/// submerged part is a truncated prism: base area × the mean submerged length of those edges.
#[test]
fn submerged_volume_of_a_tilted_box_is_the_truncated_prism() {
    let hull = BoxHull::new(SIZE_M);
    let [a, b, c] = hull.half_extents_m;
    let q = DQuat::from_rotation_x(0.15) * DQuat::from_rotation_y(-0.08);
    let (t, level) = (DVec3::new(0.2, 0.1, 0.0), 0.05);
    let up = q * DVec3::Z;
    let mut mean = 0.0;
    for (sx, sy) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
        let bottom = t + q * DVec3::new(sx * a, sy * b, -c);
        let wet = (level - bottom.z) / up.z;
        assert!(wet > 0.0 && wet < 2.0 * c, "surface must cross every edge");
        mean += wet / 4.0;
    }
    let expected = 4.0 * a * b * mean;
    let s = hull.submerged(t, q, level);
    assert!(
        (s.volume_m3 / expected - 1.0).abs() < 1e-12,
        "{} vs {expected}",
        s.volume_m3
    );
    // The centre of buoyancy shifts toward the deeper side (the body's −y side here, as the
    // positive roll raises +y): the source of the righting moment.
    let deep_side = -(q * DVec3::Y).z.signum();
    assert!(((s.centre_m - t).dot(q * DVec3::Y)).signum() == deep_side);
}

#[test]
fn floating_hull_settles_at_archimedes_draft() {
    let water = Water::sea(0.0);
    let hull = BoxHull::new(SIZE_M);
    let expected = MASS_KG / (water.density_kg_m3 * SIZE_M[0] * SIZE_M[1]);
    let mut w = world();
    // Dropped from a draft of 0.3 m, well off equilibrium.
    let h = hull_body(&mut w, 0.5 - 0.3, 0.0);
    float(&mut w, h, &hull, &water, None, 40.0);
    let rb = &w.bodies[h];
    let draft = water.level_m - (f64::from(rb.translation().z) - 0.5 * SIZE_M[2]);
    let err = draft / expected - 1.0;
    println!(
        "draft {draft:.5} m vs Archimedes {expected:.5} m: relative error {:+.2e}",
        err
    );
    assert!(err.abs() < 0.02, "draft {draft} vs {expected}");
    assert!(
        rb.linvel().length() < 1e-3,
        "still moving: {:?}",
        rb.linvel()
    );
}

#[test]
fn floating_hull_rights_itself_from_a_roll() {
    let water = Water::sea(0.0);
    let hull = BoxHull::new(SIZE_M);
    let draft = MASS_KG / (water.density_kg_m3 * SIZE_M[0] * SIZE_M[1]);
    let mut w = world();
    let h = hull_body(&mut w, 0.5 - draft, 15f64.to_radians());
    let tilt = |w: &PhysicsWorld| {
        let up = (w.bodies[h].rotation() * Vec3::Z).as_dvec3();
        up.truncate().length().atan2(up.z).to_degrees()
    };
    assert!((tilt(&w) - 15.0).abs() < 1e-4);
    float(&mut w, h, &hull, &water, None, 40.0);
    println!("tilt after 40 s: {:.2e}°", tilt(&w));
    assert!(tilt(&w) < 0.5, "tilt {}°", tilt(&w));
}

/// A hull held at its Archimedes draft and moving at `velocity`, m/s: its drag, N.
fn drag_at(velocity: Vec3) -> DVec3 {
    let water = Water::sea(0.0);
    let hull = BoxHull::new(SIZE_M);
    let draft = MASS_KG / (water.density_kg_m3 * SIZE_M[0] * SIZE_M[1]);
    let mut w = world();
    let h = hull_body(&mut w, 0.5 - draft, 0.0);
    w.bodies[h].set_linvel(velocity, true);
    hull.apply(&mut w.bodies[h], &water).drag_n
}

#[test]
fn drag_opposes_motion_grows_with_speed_and_matches_its_law() {
    let water = Water::sea(0.0);
    let hull = BoxHull::new(SIZE_M);
    let fraction = MASS_KG / water.density_kg_m3 / hull.volume();
    let mut previous = 0.0;
    for u in [0.1f32, 0.5, 1.0, 2.0] {
        for dir in [Vec3::X, Vec3::NEG_Y, Vec3::new(0.6, 0.8, 0.0)] {
            let d = drag_at(dir * u);
            assert!(d.dot(dir.as_dvec3()) < 0.0, "drag {d:?} at {dir:?}·{u}");
        }
        let d = drag_at(Vec3::X * u).x;
        let u = f64::from(u);
        // Frontal area = width × height, scaled by the submerged fraction (= draft/height).
        let area = SIZE_M[1] * SIZE_M[2];
        let law = -fraction
            * (hull.drag.linear_n_s_m[0] * u
                + 0.5 * water.density_kg_m3 * hull.drag.drag_coefficients[0] * area * u * u);
        assert!((d / law - 1.0).abs() < 1e-5, "u {u}: {d} vs {law}");
        assert!(d.abs() > previous);
        previous = d.abs();
    }
}

#[test]
fn propulsor_thrust_law() {
    let p = Propulsor {
        bollard_pull_n: 5000.0,
        max_speed_m_s: 2.5,
        point_m: [-1.6, 0.0, -0.3],
        axis: [1.0, 0.0, 0.0],
        afloat_share: 0.9,
    };
    assert_eq!(p.thrust_n(1.0, 0.0), 5000.0);
    assert!((p.thrust_n(1.0, 1.0) - 3000.0).abs() < 1e-9);
    assert!((p.thrust_n(0.5, 1.25) - 1250.0).abs() < 1e-9);
    assert_eq!(p.thrust_n(1.0, 3.0), 0.0);
    // Reverse mirrors forward; going astern at speed does not exceed the bollard pull.
    assert!((p.thrust_n(-1.0, -1.0) + 3000.0).abs() < 1e-9);
    assert_eq!(p.thrust_n(-1.0, 1.0), -5000.0);
    assert_eq!(p.thrust_n(2.0, 0.0), 5000.0);
}

/// Afloat at full throttle the hull reaches the speed where thrust T₀(1 − u/u_max) equals
/// the drag φ(c·u + ½ρC_dA·u²): the positive root of the quadratic.
#[test]
fn propelled_hull_reaches_the_speed_where_thrust_equals_drag() {
    let water = Water::sea(0.0);
    let hull = BoxHull::new(SIZE_M);
    let p = Propulsor {
        bollard_pull_n: 3000.0,
        max_speed_m_s: 2.5,
        // At the centre of buoyancy's height so the thrust does not trim the hull.
        point_m: [-1.6, 0.0, -0.5 * 0.691],
        axis: [1.0, 0.0, 0.0],
        afloat_share: 0.9,
    };
    let draft = MASS_KG / (water.density_kg_m3 * SIZE_M[0] * SIZE_M[1]);
    let mut w = world();
    let h = hull_body(&mut w, 0.5 - draft, 0.0);
    float(&mut w, h, &hull, &water, Some((&p, 1.0)), 60.0);
    let u = f64::from(w.bodies[h].linvel().x);
    let fraction = draft / SIZE_M[2];
    let qa = 0.5
        * water.density_kg_m3
        * hull.drag.drag_coefficients[0]
        * SIZE_M[1]
        * SIZE_M[2]
        * fraction;
    let qb = hull.drag.linear_n_s_m[0] * fraction + p.bollard_pull_n / p.max_speed_m_s;
    let expected = (-qb + (qb * qb + 4.0 * qa * p.bollard_pull_n).sqrt()) / (2.0 * qa);
    let err = u / expected - 1.0;
    println!(
        "steady speed {u:.4} m/s vs {expected:.4} m/s: relative error {:+.2e}",
        err
    );
    assert!(err.abs() < 0.01, "{u} vs {expected}");
}

#[test]
fn propulsor_is_idle_when_grounded() {
    let p = Propulsor {
        bollard_pull_n: 3000.0,
        max_speed_m_s: 2.5,
        point_m: [-1.6, 0.0, 0.0],
        axis: [1.0, 0.0, 0.0],
        afloat_share: 0.9,
    };
    let mut w = world();
    let h = hull_body(&mut w, 0.5 - 0.3, 0.0);
    let rb = &mut w.bodies[h];
    // Buoyancy carrying 80 % of the weight (the tracks carry the rest): no thrust.
    assert_eq!(p.apply(rb, 1.0, 0.8), 0.0);
    assert_eq!(rb.user_force(), Vec3::ZERO);
    assert_eq!(p.apply(rb, 1.0, 0.95), 3000.0);
    assert!((rb.user_force() - Vec3::new(3000.0, 0.0, 0.0)).length() < 1e-3);
}
