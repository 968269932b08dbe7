//! Janosi–Hanamoto shear stress–displacement relation (paper eqs 3, 6–7; Wong eq 2.56).

use crate::soil::Soil;

/// Mohr–Coulomb shear strength c + σ·tan φ at normal stress `normal_pa`, Pa.
pub fn strength(soil: &Soil, normal_pa: f64) -> f64 {
    soil.cohesion() + normal_pa * soil.friction_angle().tan()
}

/// Mobilised fraction 1 − e^(−j/K) of the shear strength at shear displacement `j_m`.
pub fn mobilisation(soil: &Soil, j_m: f64) -> f64 {
    -(-j_m.max(0.0) / soil.shear_modulus_k()).exp_m1()
}

/// Shear stress τ = (c + σ tan φ)(1 − e^(−j/K)) at normal stress `normal_pa` and displacement `j_m`, Pa (eq 3).
pub fn stress(soil: &Soil, normal_pa: f64, j_m: f64) -> f64 {
    strength(soil, normal_pa) * mobilisation(soil, j_m)
}

/// Mean mobilisation over a contact of length `length_m` at slip `slip`, where j = i·x (eq 7):
/// (1/L)∫₀ᴸ(1 − e^(−ix/K))dx = 1 − K/(iL)·(1 − e^(−iL/K)), the bracket of eq 21.
///
/// Zero at zero slip; tends to 1 as i·L/K grows. Negative slip (skid) is treated as zero.
pub fn mean_mobilisation(soil: &Soil, length_m: f64, slip: f64) -> f64 {
    let x = slip.max(0.0) * length_m / soil.shear_modulus_k();
    if x < 1e-12 {
        return 0.0;
    }
    // 1 + expm1(-x)/x keeps full precision for small x, where 1 − (1 − e^−x)/x cancels.
    1.0 + (-x).exp_m1() / x
}
