//! The recorder accessor and the tiled bench bed.

use terrain::dem::rigs::bench::tiled;
use terrain::dem::rigs::bin::{BinSpec, fill};
use terrain::dem::{DemParams, DemWorld, V3};

#[test]
fn snapshot_gives_positions_radii_and_speeds() {
    let mut w = DemWorld::new(DemParams::table1(3e-3).unwrap()).unwrap();
    w.add_particle(V3::new(0.1, 0.2, 0.3), V3::new(3.0, 0.0, 4.0), 3e-3)
        .unwrap();
    w.add_particle(V3::new(1.0, 0.0, 0.0), V3::ZERO, 4e-3)
        .unwrap();
    let s = w.snapshot();
    assert_eq!(s.positions_m, vec![[0.1f32, 0.2, 0.3], [1.0, 0.0, 0.0]]);
    assert_eq!(s.radii_m, vec![3e-3f32, 4e-3]);
    assert_eq!(s.speeds_m_s, vec![5.0f32, 0.0]);
}

/// Copies of a settled bed placed side by side overlap across the joints by no more than
/// two wall contacts' Hertz overlaps (each face particle pressed δ into its wall), within
/// twice the bed's own largest contact overlap: the tiled bed starts near rest.
#[test]
fn tiled_bed_has_no_overlaps_at_the_joints() {
    let spec = BinSpec {
        length_m: 0.12,
        width_m: 0.1,
        depth_m: 0.05,
        radius_m: 6e-3,
        radius_spread: 0.1,
        settle_s: 0.05,
        fill_friction: 0.4,
        seed: 4,
    };
    let bed = fill(&spec, DemParams::table1(spec.min_radius()).unwrap()).unwrap();
    let big = tiled(&bed, 2, 2).unwrap();
    let (p, q) = (&bed.world.particles, &big.world.particles);
    assert_eq!(q.len(), 4 * p.len());
    let max_overlap = |pos: &[V3], r: &[f64], across: bool| {
        let mut m = 0.0f64;
        for i in 0..pos.len() {
            for j in i + 1..pos.len() {
                let joint = (pos[i].x < spec.length_m) != (pos[j].x < spec.length_m)
                    || (pos[i].y < spec.width_m) != (pos[j].y < spec.width_m);
                if joint == across {
                    m = m.max(r[i] + r[j] - (pos[i] - pos[j]).norm());
                }
            }
        }
        m
    };
    let inside = max_overlap(&p.pos, &p.radius, false);
    let joints = max_overlap(&q.pos, &q.radius, true);
    eprintln!("largest overlap: in the bed {inside:.2e} m, across joints {joints:.2e} m");
    assert!(inside > 0.0);
    assert!(
        joints < 2.0 * inside,
        "joint overlap {joints} m, bed {inside} m"
    );
}
