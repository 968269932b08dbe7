use terrain::dem::bin::{BinSpec, bulk_density, fill, gross_bulk_density};
use terrain::dem::shoe_drag::{drag, ShoeSpec, Timeline};
use terrain::dem::{DemParams, Interaction};
use std::time::Instant;

#[test]
fn scratch() {
    for (ff, seed) in [(0.4, 7), (0.4, 8), (0.5, 7)] {
    let spec = BinSpec { length_m: 0.3, width_m: 0.34, depth_m: 0.1, radius_m: 6e-3, radius_spread: 0.1, settle_s: 0.2, fill_friction: ff, seed };
    let t = Instant::now();
    let bed = fill(&spec, DemParams::table1(spec.min_radius()).unwrap()).unwrap();
    let n = bed.world.particles.len();
    eprintln!("ff={ff} seed={seed} n={n} fill {:.1}s bulk {} gross {} surf {}", t.elapsed().as_secs_f64(), bulk_density(&bed), gross_bulk_density(&bed), bed.surface_z);
    if seed == 8 { continue; }
    let tl = Timeline { settle_s: 0.15, accel_s: 0.05, speed_m_s: 0.2, end_s: 0.6, steady_from_s: 0.4, sample_s: 0.01 };
    for (h, load) in [(15.0, 1000.0), (15.0, 500.0)] {
        let shoe = ShoeSpec { width_m: 0.28, spacing_m: 0.1, grouser_height_m: h * 1e-3, v_angle_rad: 0.0, grouser_thickness_m: 0.01, plate_thickness_m: 0.01, load_n: load };
        let t = Instant::now();
        let r = drag(&bed, &shoe, &Interaction::TABLE1_PARTICLE_RUBBER, &tl).unwrap();
        eprintln!("h={h} load={load} {:.1}s steady {:.1} ± {:.1} vert {:.1}", t.elapsed().as_secs_f64(), r.steady_thrust_n, r.steady_thrust_std_n, r.steady_vertical_n);
        for i in (0..r.time_s.len()).step_by(3) { eprint!("({:.2} {:.0} {:.0} {:.1}) ", r.time_s[i], r.thrust_n[i], r.vertical_n[i], r.sinkage_m[i]*1e3); }
        eprintln!();
    }
    }
}
