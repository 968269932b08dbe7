//! Bekker pressure–sinkage relation (paper eqs 1–2, Wong eq 2.1).

use crate::soil::Soil;

/// Bekker's combined stiffness kc/b + kφ for a plate of width `width_m`, N/m^(n+2).
///
/// The paper's eq 1 prints kc/h; the variable list under it defines b (track width) and the
/// relation is Bekker's kc/b (Wong eq 2.1), so kc/b is used here.
pub fn stiffness(soil: &Soil, width_m: f64) -> f64 {
    soil.kc() / width_m + soil.kphi()
}

/// Normal pressure p = (kc/b + kφ)·zⁿ at sinkage `sinkage_m` under a plate of width `width_m`, Pa (eq 1).
pub fn pressure(soil: &Soil, width_m: f64, sinkage_m: f64) -> f64 {
    stiffness(soil, width_m) * sinkage_m.max(0.0).powf(soil.n())
}

/// Sinkage z = (p/(kc/b + kφ))^(1/n) that carries pressure `pressure_pa`, m (eq 1 inverted).
pub fn sinkage(soil: &Soil, width_m: f64, pressure_pa: f64) -> f64 {
    (pressure_pa.max(0.0) / stiffness(soil, width_m)).powf(1.0 / soil.n())
}

/// Pressure under the grouser tips, which sink z + h: p₂ = (kc/b + kφ)(z + h)ⁿ, Pa (eq 2, kc/b as in eq 1).
pub fn grouser_tip_pressure(
    soil: &Soil,
    width_m: f64,
    sinkage_m: f64,
    grouser_height_m: f64,
) -> f64 {
    pressure(soil, width_m, sinkage_m + grouser_height_m)
}
