//! The soil bin: a box of settled sand, its bulk density and a virtual angle-of-repose test.

use serde::Serialize;

use crate::dem::{DemParams, DemWorld, Interaction, RigidBody, Shape, V3};
use crate::error::{ParamError, check_range};

/// Deposition friction of the bins, dimensionless: packs the bed to Table 1's 1638 kg/m³
/// within a few per cent (quick bin: 1652 kg/m³). With Table 1's μs = 0.75 and μr = 0.27
/// during deposition the same fill stays at about 1000 kg/m³ (solid fraction 0.38).
pub const FILL_FRICTION: f64 = 0.4;

/// Solid fraction assumed when sizing the fill, dimensionless (Table 1: 1638/2670 = 0.61).
const FILL_SOLID_FRACTION: f64 = 0.62;
/// Extra sand generated above the target depth and struck off after settling, fraction.
const OVERFILL: f64 = 0.15;
/// Lattice spacing of the generated particles in largest diameters: loose enough that no
/// two touch at the start.
const LATTICE_PER_DIAMETER: f64 = 1.3;

/// A soil bin to fill, SI units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BinSpec {
    /// Inside length (x), m.
    pub length_m: f64,
    /// Inside width (y), m.
    pub width_m: f64,
    /// Depth of the struck-off bed (z), m.
    pub depth_m: f64,
    /// Mean particle radius, m (coarse-grained value).
    pub radius_m: f64,
    /// Half-width of the uniform radius distribution as a fraction of the mean, dimensionless.
    /// A little polydispersity stops monodisperse spheres from crystallising on the floor.
    pub radius_spread: f64,
    /// Settling time after the fall and again after the strike-off, s.
    pub settle_s: f64,
    /// Coulomb friction during deposition, dimensionless; Table 1's values are restored
    /// after the strike-off. Lower deposition friction packs denser (Salot, Gotteland &
    /// Villard, Granular Matter 11 (2009) 221), standing in for the compaction that brings real
    /// sand to its in-situ density; rolling friction is off during deposition.
    pub fill_friction: f64,
    /// Seed of the deterministic generator of positions and radii.
    pub seed: u64,
}

impl BinSpec {
    /// A `length_m` × `width_m` bed `depth_m` deep of particles of mean radius `radius_m`,
    /// ±10 % (m), settled 0.3 s, deposited at [`FILL_FRICTION`], from generator seed `seed`: the
    /// bed of the soil tests.
    pub fn settled(length_m: f64, width_m: f64, depth_m: f64, radius_m: f64, seed: u64) -> Self {
        Self {
            length_m,
            width_m,
            depth_m,
            radius_m,
            radius_spread: 0.1,
            settle_s: 0.3,
            fill_friction: FILL_FRICTION,
            seed,
        }
    }

    /// Checks every field; the error names it and its allowed range.
    pub fn validate(&self) -> Result<(), ParamError> {
        let o = "soil bin";
        check_range(o, "radius_m", self.radius_m, 1e-4, 0.1, "m")?;
        let min = 8.0 * self.radius_m;
        check_range(
            o,
            "length_m",
            self.length_m,
            min,
            20.0,
            "m (at least 4 diameters)",
        )?;
        check_range(
            o,
            "width_m",
            self.width_m,
            min,
            20.0,
            "m (at least 4 diameters)",
        )?;
        check_range(
            o,
            "depth_m",
            self.depth_m,
            min,
            5.0,
            "m (at least 4 diameters)",
        )?;
        check_range(o, "radius_spread", self.radius_spread, 0.0, 0.5, "")?;
        check_range(o, "settle_s", self.settle_s, 0.0, 100.0, "s")?;
        check_range(o, "fill_friction", self.fill_friction, 0.0, 10.0, "")?;
        Ok(())
    }

    /// Smallest particle radius, m.
    pub fn min_radius(&self) -> f64 {
        self.radius_m * (1.0 - self.radius_spread)
    }
}

/// SplitMix64 (Steele, Lea & Flood, OOPSLA 2014): a tiny, seedable, portable generator.
#[derive(Debug, Clone)]
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [−1, 1).
    fn signed(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (2.0 / (1u64 << 53) as f64) - 1.0
    }
}

/// A settled, struck-off soil bed in its bin.
#[derive(Debug, Clone)]
pub struct SoilBed {
    /// The world: the particles and the bin walls (body 0).
    pub world: DemWorld,
    /// The bin.
    pub spec: BinSpec,
    /// Height of the bed surface (mean top of the highest particles), m.
    pub surface_z: f64,
}

/// The bin walls: floor and four sides, sand-like elastic surfaces with the
/// particle–particle coefficients (the paper does not describe its bin walls).
fn walls(world: &DemWorld, spec: &BinSpec) -> Result<RigidBody, ParamError> {
    let law = world.surface_law(Some(&world.params().material), &world.params().interaction)?;
    let plane = |point: V3, normal: V3| Shape::Plane { point, normal };
    let (l, w) = (spec.length_m, spec.width_m);
    Ok(RigidBody::new(
        V3::ZERO,
        vec![
            plane(V3::ZERO, V3::new(0.0, 0.0, 1.0)),
            plane(V3::ZERO, V3::new(1.0, 0.0, 0.0)),
            plane(V3::new(l, 0.0, 0.0), V3::new(-1.0, 0.0, 0.0)),
            plane(V3::ZERO, V3::new(0.0, 1.0, 0.0)),
            plane(V3::new(0.0, w, 0.0), V3::new(0.0, -1.0, 0.0)),
        ],
        law,
    ))
}

/// Fills `spec`'s bin by settling under gravity: particles on a jittered loose lattice
/// (15 % more sand than the target depth holds) fall, for the free-fall time of the top
/// layer plus `settle_s`, with the deposition friction; those whose centre lies above the target depth are struck off, as a
/// bin is levelled with a blade, `params`' coefficients are restored and the bed settles
/// again for `settle_s`.
pub fn fill(spec: &BinSpec, params: DemParams) -> Result<SoilBed, ParamError> {
    spec.validate()?;
    let deposition = Interaction {
        static_friction: spec.fill_friction,
        rolling_friction: 0.0,
        ..params.interaction
    };
    let mut world = DemWorld::new(DemParams {
        interaction: deposition,
        ..params
    })?;
    let body = walls(&world, spec)?;
    world.add_body(body);
    let rmax = spec.radius_m * (1.0 + spec.radius_spread);
    let a = 2.0 * rmax * LATTICE_PER_DIAMETER;
    let nx = ((spec.length_m - 2.0 * rmax) / a).floor() as usize + 1;
    let ny = ((spec.width_m - 2.0 * rmax) / a).floor() as usize + 1;
    let mean_volume = 4.0 / 3.0
        * std::f64::consts::PI
        * spec.radius_m.powi(3)
        * (1.0 + spec.radius_spread.powi(2));
    let target =
        spec.length_m * spec.width_m * spec.depth_m * FILL_SOLID_FRACTION * (1.0 + OVERFILL);
    let count = (target / mean_volume).ceil() as usize;
    let mut rng = SplitMix64(spec.seed);
    let jitter = 0.5 * (a - 2.0 * rmax);
    for k in 0..count {
        let (ix, iy, iz) = (k % nx, (k / nx) % ny, k / (nx * ny));
        let pos = V3::new(
            rmax + ix as f64 * a + jitter * rng.signed(),
            rmax + iy as f64 * a + jitter * rng.signed(),
            rmax + iz as f64 * a + jitter * rng.signed(),
        );
        let r = spec.radius_m * (1.0 + spec.radius_spread * rng.signed());
        world.add_particle(pos, V3::ZERO, r)?;
    }
    // The top layer must have fallen to the bed before the strike-off: free fall from the
    // generated column's top to the target depth, then `settle_s`.
    let top = world.particles.pos.iter().fold(0.0f64, |a, q| a.max(q.z));
    let fall_s = (2.0 * (top - spec.depth_m).max(0.0) / crate::GRAVITY).sqrt();
    let dt = world.dt();
    let steps = |t: f64| (t / dt).ceil() as usize;
    world.run(steps(fall_s + spec.settle_s));
    let keep: Vec<bool> = world
        .particles
        .pos
        .iter()
        .map(|p| p.z <= spec.depth_m)
        .collect();
    world.retain_particles(&keep);
    world.set_interaction(params.interaction)?;
    world.bodies[0] = walls(&world, spec)?;
    world.run(steps(spec.settle_s));
    let surface_z = surface_height(&world);
    Ok(SoilBed {
        world,
        spec: *spec,
        surface_z,
    })
}

/// Mean top (z + R) of the highest tenth of the particles, m: the level a blade would feel.
fn surface_height(world: &DemWorld) -> f64 {
    let p = &world.particles;
    let mut tops: Vec<f64> = (0..p.len()).map(|i| p.pos[i].z + p.radius[i]).collect();
    tops.sort_unstable_by(|a, b| b.total_cmp(a));
    let n = (tops.len() / 10).max(1);
    tops[..n].iter().sum::<f64>() / n as f64
}

/// Volume of a sphere of radius `r` below a plane `h` above its lowest point, m³ (a
/// spherical cap, πh²(3r − h)/3).
fn cap_volume(r: f64, h: f64) -> f64 {
    let h = h.clamp(0.0, 2.0 * r);
    std::f64::consts::PI * h * h * (3.0 * r - h) / 3.0
}

/// Equal-volume surface of the sand whose centres lie over the rectangle `x` × `y` (m, keep it
/// a few grains from walls), m: the height its solid would fill the rectangle to at the solid
/// fraction of its own interior (from two mean diameters above its floor to four below its
/// highest top). This is the continuum's surface, Gibbs's dividing surface for the grains:
/// the rough top layer stands partly above it, the highest grains 1.1–1.2 R in the patch at
/// scales 8–3, an offset that shrinks with the grains, while the mean top of the highest
/// tenth lies a tenth of the bed's depth down whatever the grains.
pub fn equal_volume_surface(world: &DemWorld, x: [f64; 2], y: [f64; 2]) -> f64 {
    let p = &world.particles;
    let over: Vec<usize> = (0..p.len())
        .filter(|&i| (x[0]..x[1]).contains(&p.pos[i].x) && (y[0]..y[1]).contains(&p.pos[i].y))
        .collect();
    let solid_between = |a: f64, b: f64| -> f64 {
        over.iter()
            .map(|&i| {
                let (r, bottom) = (p.radius[i], p.pos[i].z - p.radius[i]);
                cap_volume(r, b - bottom) - cap_volume(r, a - bottom)
            })
            .sum()
    };
    let floor = over
        .iter()
        .map(|&i| p.pos[i].z - p.radius[i])
        .fold(f64::INFINITY, f64::min);
    let top = over
        .iter()
        .map(|&i| p.pos[i].z + p.radius[i])
        .fold(f64::NEG_INFINITY, f64::max);
    let d = 2.0 * over.iter().map(|&i| p.radius[i]).sum::<f64>() / over.len().max(1) as f64;
    let area = (x[1] - x[0]) * (y[1] - y[0]);
    let (lo, hi) = (floor + 2.0 * d, (top - 4.0 * d).max(floor + 3.0 * d));
    let fraction = solid_between(lo, hi) / (area * (hi - lo));
    lo + solid_between(lo, f64::INFINITY) / (area * fraction)
}

/// Highest particle top (z + R) of the bed, m: where a body lowered onto it first touches.
pub fn highest_top(world: &DemWorld) -> f64 {
    let p = &world.particles;
    (0..p.len()).fold(f64::NEG_INFINITY, |a, i| a.max(p.pos[i].z + p.radius[i]))
}

/// Bulk density of the bed interior, kg/m³: particle mass with centres inside the box that
/// keeps two mean diameters from the side walls and floor and two below the surface, over the box
/// volume. Counting by centre is unbiased away from walls, where the packing is homogeneous;
/// the wall layers are excluded because their loosening scales with d/L, which coarse
/// graining enlarges, while the paper's bin is effectively wall-free at d/L ≈ 0.006.
pub fn bulk_density(bed: &SoilBed) -> f64 {
    let m = 4.0 * bed.spec.radius_m;
    let lo = V3::new(m, m, m);
    let hi = V3::new(
        bed.spec.length_m - m,
        bed.spec.width_m - m,
        bed.surface_z - m,
    );
    let p = &bed.world.particles;
    let inside =
        |q: V3| q.x >= lo.x && q.x < hi.x && q.y >= lo.y && q.y < hi.y && q.z >= lo.z && q.z < hi.z;
    let mass: f64 = (0..p.len())
        .filter(|&i| inside(p.pos[i]))
        .map(|i| p.mass[i])
        .sum();
    let e = hi - lo;
    mass / (e.x * e.y * e.z)
}

/// Wall-inclusive bulk density, kg/m³: all sand over bin area × surface height, what a
/// scale and a ruler give for the real bin.
pub fn gross_bulk_density(bed: &SoilBed) -> f64 {
    let mass: f64 = bed.world.particles.mass.iter().sum();
    mass / (bed.spec.length_m * bed.spec.width_m * bed.surface_z)
}

/// Index of the bin's +x wall among the walls' shapes (the gate of the repose test).
const GATE: usize = 2;

/// Result of the virtual angle-of-repose test.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Repose {
    /// Angle of repose from the fitted surface slope, degrees.
    pub angle_deg: f64,
    /// The surface profile: (distance from the back wall, height), m.
    pub profile: Vec<(f64, f64)>,
    /// Particles in the pile.
    pub particles: usize,
}

/// Virtual angle-of-repose test by column collapse: `column` is filled and settled as a
/// bin, then its +x wall (the gate) is opened and the sand runs out over the rough floor
/// for `collapse_s`. The angle is that of a straight line fitted (least squares) to the
/// surface heights, strip by strip one diameter wide, between 20 % and 80 % of the pile
/// height: the slope free of the crest and the toe. The side walls stay: with a narrow
/// column their friction steepens the slope, as in a physical box test. The angle is NaN
/// when fewer than two strips lie on the slope (a column too small for its particles).
pub fn angle_of_repose(
    column: &BinSpec,
    params: DemParams,
    collapse_s: f64,
) -> Result<Repose, ParamError> {
    check_range("repose test", "collapse_s", collapse_s, 0.0, 100.0, "s")?;
    let mut bed = fill(column, params)?;
    let world = &mut bed.world;
    if let Shape::Plane { point, .. } = &mut world.bodies[0].shapes[GATE] {
        // Opened by moving it far out of reach; contacts with it end at the next step.
        point.x = 1e3;
    }
    world.run((collapse_s / world.dt()).ceil() as usize);
    let p = &world.particles;
    let strip = 2.0 * column.radius_m;
    let x_end = p.pos.iter().fold(0.0f64, |a, q| a.max(q.x));
    let strips = (x_end / strip).ceil() as usize;
    let mut tops = vec![Vec::new(); strips.max(1)];
    for i in 0..p.len() {
        let k = ((p.pos[i].x / strip) as usize).min(tops.len() - 1);
        tops[k].push(p.pos[i].z + p.radius[i]);
    }
    // Height of a strip: mean of its three highest tops, robust to one stray grain.
    let profile: Vec<(f64, f64)> = tops
        .into_iter()
        .enumerate()
        .filter(|(_, t)| !t.is_empty())
        .map(|(k, mut t)| {
            t.sort_unstable_by(|a, b| b.total_cmp(a));
            let n = t.len().min(3);
            (
                (k as f64 + 0.5) * strip,
                t[..n].iter().sum::<f64>() / n as f64,
            )
        })
        .collect();
    let h = profile.iter().fold(0.0f64, |a, q| a.max(q.1));
    let slope: Vec<(f64, f64)> = profile
        .iter()
        .copied()
        .filter(|&(_, z)| z > 0.2 * h && z < 0.8 * h)
        .collect();
    let n = slope.len() as f64;
    let (sx, sz) = slope.iter().fold((0.0, 0.0), |a, q| (a.0 + q.0, a.1 + q.1));
    let (mx, mz) = (sx / n, sz / n);
    let (sxz, sxx) = slope.iter().fold((0.0, 0.0), |a, q| {
        (a.0 + (q.0 - mx) * (q.1 - mz), a.1 + (q.0 - mx).powi(2))
    });
    Ok(Repose {
        angle_deg: (-sxz / sxx).atan().to_degrees(),
        profile,
        particles: p.len(),
    })
}
