//! Soil thrust of a single track shoe with one V-shaped grouser (paper eqs 8–18).

use serde::Serialize;

use crate::geometry::TrackGeometry;
use crate::soil::Soil;
use crate::{bekker, earth_pressure, shear};

/// The five thrust components of one shoe (paper Fig. 4), N.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ShoeThrust {
    /// Shoe base pressure p = w/(b·l), Pa.
    pub pressure_pa: f64,
    /// Shoe sinkage z from eq 1, m.
    pub sinkage_m: f64,
    /// T1: shear on the shoe base (eq 8), N.
    pub t1: f64,
    /// T2: shear on the grouser base (eq 9), N.
    pub t2: f64,
    /// T3 + T4: shear on the shoe and grouser sides (eq 13), N.
    pub t3_t4: f64,
    /// T5: Rankine passive thrust on the grouser faces (eq 17), N.
    pub t5: f64,
    /// T = T1 + T2 + T3 + T4 + T5 (eq 18), N.
    pub thrust_n: f64,
    /// Vertical load the eq 1 and eq 2 pressures would carry, b[(l − d)p + d·p₂], N. The paper's
    /// model does not impose vertical equilibrium; when this far exceeds the applied load the
    /// grouser-base pressure p₂ (and so T2) is larger than the load can produce.
    pub equilibrium_load_n: f64,
}

/// Shear on the grouser side faces from Boussinesq strip-load stresses,
/// T3 + T4 = w·h/(π·b)·arctan(h/b) (eq 13), N. Also the track's F3 (eq 23) with w = W.
pub fn flank_shear(load_n: f64, width_m: f64, height_m: f64) -> f64 {
    load_n * height_m / (std::f64::consts::PI * width_m) * (height_m / width_m).atan()
}

/// Horizontal Rankine passive thrust on one grouser under base pressure `pressure_pa`:
/// ½bγh²Kp + b·h·p·Kp + c·h·b·tan α (eq 17), N. With p = W/(bL) it is eq 22's bracket.
///
/// The cohesion term c·h·b·tan α is the paper's (eq 16) and vanishes for a straight grouser.
pub fn passive_thrust(soil: &Soil, geometry: &TrackGeometry, pressure_pa: f64) -> f64 {
    let b = geometry.width_m;
    let g = &geometry.grouser;
    let h = g.height_m;
    let kp = earth_pressure::rankine_passive(soil.friction_angle());
    0.5 * b * soil.unit_weight() * h * h * kp
        + b * h * pressure_pa * kp
        + soil.cohesion() * h * b * g.v_angle_rad.tan()
}

/// Soil thrust of one shoe (`shoe.length_m` is the shoe pitch) under vertical load `load_n` at slip `slip`.
///
/// Assumptions where the paper is silent: the pressure is uniform, p = w/(b·l), as eq 13 takes
/// it (w = p·l·b); eq 8 prints its upper limit as "1": we integrate the shoe base over l − d so
/// the grouser-base strip of eq 9 is not counted twice; the grouser base carries the eq 2
/// pressure at depth z + h; j = i·x in both integrals (eq 7).
pub fn shoe_thrust(soil: &Soil, shoe: &TrackGeometry, load_n: f64, slip: f64) -> ShoeThrust {
    let b = shoe.width_m;
    let l = shoe.length_m;
    let g = &shoe.grouser;
    let d = g.base_m.min(l);
    let p = load_n / (b * l);
    let z = bekker::sinkage(soil, b, p);
    let p2 = bekker::grouser_tip_pressure(soil, b, z, g.height_m);
    let plate = l - d;
    let t1 = b * plate * shear::strength(soil, p) * shear::mean_mobilisation(soil, plate, slip);
    let t2 = b * d * shear::strength(soil, p2) * shear::mean_mobilisation(soil, d, slip);
    let t3_t4 = flank_shear(load_n, b, g.height_m);
    let t5 = passive_thrust(soil, shoe, p);
    ShoeThrust {
        pressure_pa: p,
        sinkage_m: z,
        t1,
        t2,
        t3_t4,
        t5,
        thrust_n: t1 + t2 + t3_t4 + t5,
        equilibrium_load_n: b * (plate * p + d * p2),
    }
}
