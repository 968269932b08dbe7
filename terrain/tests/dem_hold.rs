//! Held particles (`DemWorld::hold`): a held grain stays put and bears a free one as a rigid
//! grain would; holding nothing changes nothing; a freed grain starts from rest.

use terrain::dem::{DemParams, DemWorld, V3};

const R: f64 = 3e-3;
const G: f64 = 9.80665;

/// Two Table 1 spheres in free space under gravity, the upper resting on the lower.
fn stack() -> DemWorld {
    let mut w = DemWorld::new(DemParams::table1(R).unwrap()).unwrap();
    w.add_particle(V3::ZERO, V3::ZERO, R).unwrap();
    w.add_particle(V3::new(0.0, 0.0, 2.0 * R), V3::ZERO, R)
        .unwrap();
    w
}

/// Held in mid-air, the lower sphere does not move, and the upper one settles on it at the
/// Hertz overlap of two equal spheres, δ = (3mg/(4E*√R*))^{2/3} with E* = E/(2(1−ν²)) and
/// R* = R/2 (Johnson, *Contact Mechanics*, eq 4.23): the held grain carries the free one's
/// weight as a fixed grain would.
#[test]
fn a_held_grain_stays_put_and_bears_a_free_one_at_the_hertz_overlap() {
    let mut w = stack();
    assert_eq!(w.hold(|p| p.z < R), 1);
    w.run((0.2 / w.dt()) as usize);
    assert_eq!(w.particles.pos[0], V3::ZERO);
    assert_eq!(w.particles.vel[0], V3::ZERO);
    let m = w.particles.mass[1];
    let e_star = 2.0 * 1.15e7 * 1.3 / (2.0 * (1.0 - 0.09));
    let expected = (3.0 * m * G / (4.0 * e_star * (R / 2.0).sqrt())).powf(2.0 / 3.0);
    let overlap = 2.0 * R - w.particles.pos[1].z;
    eprintln!("overlap on the held grain {overlap:.6e} m, Hertz {expected:.6e} m");
    assert!(
        (overlap - expected).abs() < 1e-3 * expected,
        "δ = {overlap}, Hertz {expected}"
    );
    assert!(w.particles.vel[1].norm() < 1e-6);
}

/// Holding no particle gives the same bits as never calling `hold`, and a grain freed from
/// a hold starts from rest and falls with its load at g.
#[test]
fn holding_nothing_changes_nothing_and_a_freed_grain_falls_from_rest() {
    let (mut a, mut b) = (stack(), stack());
    a.particles.vel[1] = V3::new(0.01, 0.0, -0.05);
    b.particles.vel[1] = a.particles.vel[1];
    for _ in 0..2000 {
        a.step();
        assert_eq!(b.hold(|_| false), 0);
        b.step();
    }
    assert_eq!(a.particles, b.particles);

    let mut w = stack();
    w.hold(|p| p.z < R);
    w.run((0.1 / w.dt()) as usize);
    w.hold(|_| false);
    assert_eq!(w.particles.vel[0], V3::ZERO);
    let n = (0.05 / w.dt()) as usize;
    let t = n as f64 * w.dt();
    let z0 = w.particles.pos.iter().map(|p| p.z).sum::<f64>() / 2.0;
    w.run(n);
    let z1 = w.particles.pos.iter().map(|p| p.z).sum::<f64>() / 2.0;
    // The pair's centre of mass falls ½gt² (the contact forces cancel), less what the half
    // kick the freed grain loses costs: ½Δt of its weight and the weight it bears, Δt·g of
    // its speed and ½Δt·g of the centre's, so ½Δt·g·t of the fall (a relative Δt/t, 4e-4).
    let fall = z0 - z1;
    let expected = 0.5 * G * t * t - 0.5 * w.dt() * G * t;
    eprintln!("freed pair fell {fall:.6e} m in {t} s, expected {expected:.6e} m");
    assert!(
        (fall - expected).abs() < 1e-4 * expected,
        "fell {fall}, expected {expected}"
    );
}
