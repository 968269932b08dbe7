//! Throughput of the full contact model, particle-steps per second.

use std::time::Instant;

use serde::Serialize;

use super::bin::{BinSpec, FILL_FRICTION, fill};
use super::world::DemParams;
use crate::error::ParamError;

/// One throughput measurement.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Throughput {
    /// Particles in the bed.
    pub particles: usize,
    /// Steps timed.
    pub steps: usize,
    /// Wall-clock time of the timed steps, s.
    pub seconds: f64,
    /// particles × steps / seconds.
    pub particle_steps_per_s: f64,
}

/// A settled bin (square, half as deep as wide) of about `particles` Table 1 spheres (coarse-grained 2×, 6 mm
/// radius, 10 % spread; Hertz–Mindlin with constant-torque rolling friction and walls).
pub fn bed_for(particles: usize) -> Result<super::bin::SoilBed, ParamError> {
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

/// Times `steps` steps of a settled bed of about `particles` particles on the current
/// rayon pool (the bed is filled first, untimed).
pub fn measure(particles: usize, steps: usize) -> Result<Throughput, ParamError> {
    let mut bed = bed_for(particles)?;
    let n = bed.world.particles.len();
    let t0 = Instant::now();
    bed.world.run(steps);
    let seconds = t0.elapsed().as_secs_f64();
    Ok(Throughput {
        particles: n,
        steps,
        seconds,
        particle_steps_per_s: (n * steps) as f64 / seconds,
    })
}
