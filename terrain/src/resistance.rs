//! Motion resistances of a track (paper eqs 26–28).

use crate::geometry::TrackGeometry;
use crate::soil::Soil;
use crate::{earth_pressure, track};

/// Rolling resistance coefficient f (paper, text under eq 28).
pub const ROLLING_COEFFICIENT: f64 = 0.15;

/// Bulldozing resistance at the leading edge, b(0.67·c·z·K′pc + 0.5·z²·γ·K′pγ) (eq 26), N.
///
/// The paper's symbols K′rc/K′rr in eq 26 are the K′pc/K′pγ defined beneath it; 0.67c is
/// Terzaghi's local-shear cohesion (2/3)c.
pub fn bulldozing(soil: &Soil, width_m: f64, sinkage_m: f64) -> f64 {
    let (kpc, kpg) = earth_pressure::bulldozing_coefficients(soil.friction_angle());
    let z = sinkage_m;
    width_m * (0.67 * soil.cohesion() * z * kpc + 0.5 * z * z * soil.unit_weight() * kpg)
}

/// Compaction resistance with grouser tips sinking z + h (eq 27), N:
/// (kc + kφ·b)/(n+1)·[z^(n+1)(1 − d/(l cos α)) + (d/(l cos α))(z + h)^(n+1)].
///
/// α here is the grouser V-angle (the oblique rib's footprint along the track is d/cos α);
/// in eq 28 the same letter is the slope.
pub fn compaction(soil: &Soil, geometry: &TrackGeometry, sinkage_m: f64) -> f64 {
    let n = soil.n();
    let fraction = geometry.grouser_tip_fraction();
    let z = sinkage_m.max(0.0);
    let h = geometry.grouser.height_m;
    (soil.kc() + soil.kphi() * geometry.width_m) / (n + 1.0)
        * (z.powf(n + 1.0) * (1.0 - fraction) + fraction * (z + h).powf(n + 1.0))
}

/// Rolling resistance W·f·cos θ on slope `slope_rad` (eq 28), N.
pub fn rolling(weight_n: f64, slope_rad: f64) -> f64 {
    weight_n * ROLLING_COEFFICIENT * slope_rad.cos()
}

/// Grade resistance W·sin θ (eq 28), N.
pub fn grade(weight_n: f64, slope_rad: f64) -> f64 {
    weight_n * slope_rad.sin()
}

/// Sinkage of the track under normal load `normal_load_n` from eqs 1 and 19, m.
pub fn track_sinkage(soil: &Soil, geometry: &TrackGeometry, normal_load_n: f64) -> f64 {
    crate::bekker::sinkage(
        soil,
        geometry.width_m,
        track::ground_pressure(geometry, normal_load_n),
    )
}
