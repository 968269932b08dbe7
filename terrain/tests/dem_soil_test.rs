//! The virtual soil tests on the DEM sand (plate sinkage, shear box) at a coarse scale.

use terrain::dem::rigs::soil_test::SoilTest;

#[test]
#[ignore]
fn probe() {
    let s: f64 = std::env::var("SCALE").unwrap().parse().unwrap();
    let t = SoilTest::at_scale(s).unwrap();
    let r = t.run(&mut |st| eprintln!("{st}")).unwrap();
    eprintln!("{}", format!("{:?}", r.derived));
    eprintln!("{}", format!("{:?}", r.fits));
    eprintln!("{}", format!("{:?}", r.wall_by_test));
    eprintln!("particles {:?} wall {}", r.particles, r.wall_s);
    std::fs::write(format!("/tmp/soiltest/probe-{s}.txt"), format!("{:#?}", r.tests)).unwrap();
}

#[test]
#[ignore]
fn debug_box() {
    use terrain::dem::rigs::bin::fill;
    use terrain::dem::rigs::shear_box::{ShearBox, shear};
    use terrain::dem::DemParams;
    let sb = ShearBox::STANDARD;
    for r in [12e-3, 9e-3] {
        let bin = sb.bin(r, 11);
        let t = std::time::Instant::now();
        let bed = fill(&bin, DemParams::table1(bin.min_radius()).unwrap()).unwrap();
        for sig in [5e3, 50e3] {
            let c = shear(&bed, &sb, sig).unwrap();
            eprintln!("r {r} n {} sig {:.0} peak {:.0} ratio {:.3} at {:.1} mm dil {:.1} mm wall {:.1}", bed.world.particles.len(), c.normal_pa, c.peak_pa, c.peak_pa / c.normal_pa, c.peak_displacement_m*1e3, c.dilation_m.last().unwrap()*1e3, t.elapsed().as_secs_f64());
        }
    }
}
