//! Throughput of the full contact model, particle-steps per second, and the DEM patch's
//! wall clock per simulated second.

use std::time::Instant;

use serde::Serialize;

use super::belt::BeltSpec;
use super::bin::{BinSpec, FILL_FRICTION, SoilBed, fill};
use super::patch::{DemPatch, LaneSize, PatchSpec};
use super::patch_rig::{DeadLoadRig, RigRun};
use crate::dem::{DemParams, DemWorld, Shape, V3};
use crate::error::ParamError;

/// One throughput measurement.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Throughput {
    /// Particles in the bed.
    pub particles: usize,
    /// Steps timed.
    pub steps: usize,
    /// Wall-clock time of the timed steps (the fastest repeat), s.
    pub seconds: f64,
    /// particles × steps / seconds.
    pub particle_steps_per_s: f64,
}

/// A settled bin (square, half as deep as wide) of about `particles` Table 1 spheres (coarse-grained 2×, 6 mm
/// radius, 10 % spread; Hertz–Mindlin with constant-torque rolling friction and walls).
pub fn bed_for(particles: usize) -> Result<SoilBed, ParamError> {
    let r = 6e-3;
    // Sand per bin volume at the fill fraction 0.62: side = cube root of N·V/0.62, depth half of it.
    let v = particles as f64 * 4.0 / 3.0 * std::f64::consts::PI * r * r * r / 0.62;
    let side = (2.0 * v).cbrt();
    let spec = BinSpec {
        length_m: side,
        width_m: side,
        depth_m: 0.5 * side,
        radius_m: r,
        radius_spread: 0.1,
        settle_s: 0.25,
        fill_friction: FILL_FRICTION,
        seed: 1,
    };
    fill(&spec, DemParams::table1(spec.min_radius())?)
}

/// `base` repeated `nx` × `ny` times side by side (x, y) in one bin `nx`·L × `ny`·W, the
/// walls moved out to the new sides: a large settled bed without settling it. Each copy's
/// faces were packed against a wall, so no two particles overlap across a joint (each centre
/// is at least its radius from the joint plane); the joints are slightly looser planes.
pub fn tiled(base: &SoilBed, nx: usize, ny: usize) -> Result<SoilBed, ParamError> {
    let mut world = DemWorld::new(*base.world.params())?;
    let (l, w) = (base.spec.length_m, base.spec.width_m);
    let p = &base.world.particles;
    for ix in 0..nx {
        for iy in 0..ny {
            let off = V3::new(ix as f64 * l, iy as f64 * w, 0.0);
            for i in 0..p.len() {
                world.add_particle(p.pos[i] + off, p.vel[i], p.radius[i])?;
            }
        }
    }
    let mut walls = base.world.bodies[0].clone();
    for s in &mut walls.shapes {
        if let Shape::Plane { point, normal } = s {
            if normal.x < 0.0 {
                point.x = nx as f64 * l;
            }
            if normal.y < 0.0 {
                point.y = ny as f64 * w;
            }
        }
    }
    world.add_body(walls);
    let spec = BinSpec {
        length_m: nx as f64 * l,
        width_m: ny as f64 * w,
        ..base.spec
    };
    Ok(SoilBed {
        world,
        spec,
        surface_z: base.surface_z,
    })
}

/// Times `steps` steps of a settled bed of about `particles` particles on the current
/// rayon pool, `repeats` times in a row, and keeps the fastest (the bed is filled first,
/// untimed; on a shared machine any other runnable thread stalls the parallel passes, so the
/// fastest run is the one least disturbed).
pub fn measure(particles: usize, steps: usize, repeats: usize) -> Result<Throughput, ParamError> {
    let mut bed = bed_for(particles)?;
    let n = bed.world.particles.len();
    let seconds = (0..repeats.max(1))
        .map(|_| {
            let t0 = Instant::now();
            bed.world.run(steps);
            t0.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min);
    Ok(Throughput {
        particles: n,
        steps,
        seconds,
        particle_steps_per_s: (n * steps) as f64 / seconds,
    })
}

/// The post vehicle's track as the patch's belt (`assets/vehicles/post.tracks.toml`: 870 ×
/// 340 mm, 3.864 mm grousers at 113.611 mm, 16.52° V; the calibrated 50 mm grouser base as
/// their thickness; the 50 mm plate of `sim::soil::dem_patch::belt_of`).
pub fn post_track_belt() -> BeltSpec {
    BeltSpec {
        length_m: 0.87,
        width_m: 0.34,
        grouser_height_m: 3.864e-3,
        grouser_spacing_m: 0.113611,
        grouser_thickness_m: 0.05,
        v_angle_rad: 16.52f64.to_radians(),
        plate_thickness_m: 0.05,
    }
}

/// Static load of one post-vehicle track, N: a quarter of its 4079 kg URDF mass × g.
pub const POST_TRACK_LOAD_N: f64 = 10_000.0;

/// The patch of `scale` × 3 mm particles in a lane of `lane`'s size under [`post_track_belt`],
/// its ground run centred at the origin.
pub fn post_track_patch(scale: f64, lane: LaneSize) -> Result<DemPatch, ParamError> {
    let belt = post_track_belt();
    DemPatch::new(&PatchSpec::for_belt(&belt, scale, lane)?, belt, V3::ZERO)
}

/// The dead-load rig of the patch bench: [`POST_TRACK_LOAD_N`], belts at 1 m/s, slip 0.1,
/// 0.1 s at rest then `travel_s` s, the mean over the last 0.1 s (or all the travel).
pub fn post_track_rig(travel_s: f64) -> DeadLoadRig {
    DeadLoadRig {
        load_n: POST_TRACK_LOAD_N,
        belt_speed_m_s: 1.0,
        slip: 0.1,
        settle_s: 0.1,
        travel_s,
        window_s: travel_s.min(0.1),
        dt_s: 0.004,
    }
}

/// The DEM patch's cost: [`post_track_rig`] on [`post_track_patch`] in a lane of `lane`'s
/// size; the run's [`RigRun::wall_s_per_sim_s`] in the default lane is the bench's
/// `dem_patch_wall_s_per_sim_s` (fill excluded; `RigRun::step_times` says where it went).
pub fn patch_cost(scale: f64, travel_s: f64, lane: LaneSize) -> Result<RigRun, ParamError> {
    post_track_rig(travel_s).run(&mut post_track_patch(scale, lane)?, V3::ZERO)
}
