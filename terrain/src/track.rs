//! Soil thrust of a whole track (paper eqs 19–25).

use crate::geometry::TrackGeometry;
use crate::grouser;
use crate::shear;
use crate::soil::Soil;

/// Each grouser after the first adds this fraction of the first one's thrust (paper eq 22, its ref. 27).
pub const EXTRA_GROUSER_FRACTION: f64 = 0.0493;

/// Mean ground contact pressure p = W/(b·L), Pa (eq 19; the paper prints W/(hL), a misprint:
/// its own variable list and Table 6's 56 689 Pa = 10 kN/(0.28 m·0.63 m) use the width b).
pub fn ground_pressure(geometry: &TrackGeometry, normal_load_n: f64) -> f64 {
    normal_load_n / geometry.contact_area()
}

/// F1: shear under the track base, (bLc + W tan φ)[1 − K/(iL)(1 − e^(−iL/K))] (eq 21), N.
/// The grouser-base shear is lumped in here, as the paper does for thin grousers.
pub fn base_shear(soil: &Soil, geometry: &TrackGeometry, normal_load_n: f64, slip: f64) -> f64 {
    let area = geometry.contact_area();
    area * shear::strength(soil, normal_load_n / area)
        * shear::mean_mobilisation(soil, geometry.length_m, slip)
}

/// F2: grouser shear-plane thrust,
/// (½bγh²Kp + W·h·Kp/L + c·h·b·tan α)(1 + (L/l)·4.93 %) (eq 22), N.
pub fn grouser_thrust(soil: &Soil, geometry: &TrackGeometry, normal_load_n: f64) -> f64 {
    let p = ground_pressure(geometry, normal_load_n);
    let extra = geometry.length_m / geometry.grouser.spacing_m * EXTRA_GROUSER_FRACTION;
    grouser::passive_thrust(soil, geometry, p) * (1.0 + extra)
}

/// F3: shear on the track and grouser flanks, W·h/(π·b)·arctan(h/b) (eq 23), N.
pub fn flank_shear(geometry: &TrackGeometry, normal_load_n: f64) -> f64 {
    grouser::flank_shear(normal_load_n, geometry.width_m, geometry.grouser.height_m)
}

/// H = F1 + F2 + F3 (eqs 24–25), N, with the three parts.
pub fn thrust(soil: &Soil, geometry: &TrackGeometry, normal_load_n: f64, slip: f64) -> [f64; 4] {
    let f1 = base_shear(soil, geometry, normal_load_n, slip);
    let f2 = grouser_thrust(soil, geometry, normal_load_n);
    let f3 = flank_shear(geometry, normal_load_n);
    [f1, f2, f3, f1 + f2 + f3]
}
