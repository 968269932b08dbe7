use terrain::dem::bin::{BinSpec, bulk_density, fill, gross_bulk_density};
use terrain::dem::DemParams;
use std::time::Instant;

#[test]
fn scratch() {
    for (settle, mu) in [(0.25, 0.1), (0.25, 0.2), (0.25, 0.3), (0.25,0.75)] {
    let spec = BinSpec { length_m: 0.3, width_m: 0.2, depth_m: 0.08, radius_m: 6e-3, radius_spread: 0.1, settle_s: settle, fill_friction: mu, seed: 7 };
    let t = Instant::now();
    let mut p = DemParams::table1(spec.min_radius()).unwrap();
    let bed = fill(&spec, p).unwrap();
    let el = t.elapsed().as_secs_f64();
    let n = bed.world.particles.len();
    let steps = bed.world.steps();
    eprintln!("n={n} steps={steps} dt={} time={el:.1}s rate={:.3e} ps/s", bed.world.dt(), n as f64 * steps as f64 / el);
    eprintln!("surface {} bulk {} gross {} KE {}", bed.surface_z, bulk_density(&bed), gross_bulk_density(&bed), bed.world.particles.kinetic_energy());
    let mut h = [0.0; 12];
    for i in 0..n { let z = bed.world.particles.pos[i].z; let k = ((z / 0.01) as usize).min(11); h[k] += bed.world.particles.mass[i]; }
    eprintln!("{:?}", h.iter().map(|m| (m / (0.3*0.2*0.01) ) as i64).collect::<Vec<_>>());
    }
}
