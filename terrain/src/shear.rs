//! Shear stress–displacement relations: Janosi–Hanamoto (paper eqs 3, 6–7; Wong eq 2.56) and
//! Wong's hump-shaped curve of dense sand with a post-peak drop (*Theory of Ground Vehicles*,
//! §2.4.3, after Wong 1983).

use serde::{Deserialize, Serialize};

use crate::soil::Soil;

/// Mohr–Coulomb shear strength c + σ·tan φ at normal stress `normal_pa`, Pa.
pub fn strength(soil: &Soil, normal_pa: f64) -> f64 {
    soil.cohesion() + normal_pa * soil.friction_angle().tan()
}

/// The fraction of the shear strength mobilised at a shear displacement j, dimensionless.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum Mobilisation {
    /// Janosi–Hanamoto 1 − e^(−j/K), K in m (eq 3): rises to the strength and stays there.
    Exponential {
        /// Shear deformation modulus K, m.
        k_m: f64,
    },
    /// Wong's hump for dense sand, K_r·{1 + [1/(K_r(1 − 1/e)) − 1]·e^(1 − j/K_w)}·(1 − e^(−j/K_w)):
    /// exactly 1 (the peak τ_max = c + σ tan φ) at j = K_w, falling to the residual K_r·τ_max.
    /// Its true maximum lies a little before K_w and above 1 (by 0.1 % at K_r = 0.62, 2.6 % at
    /// K_r = 0.3), as the formula has it.
    Hump(HumpShear),
}

/// The two parameters of Wong's hump-shaped shear curve (SI units, as in soil files).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HumpShear {
    /// K_r: residual over peak shear stress, dimensionless in (0, 1].
    pub residual_ratio: f64,
    /// K_w: shear displacement at the peak shear stress, m.
    pub peak_displacement_m: f64,
}

impl Mobilisation {
    /// The mobilised fraction at displacement `j_m` (negative j is taken as 0).
    pub fn at(&self, j_m: f64) -> f64 {
        let j = j_m.max(0.0);
        match *self {
            Mobilisation::Exponential { k_m } => -(-j / k_m).exp_m1(),
            Mobilisation::Hump(h) => {
                let u = j / h.peak_displacement_m;
                let kr = h.residual_ratio;
                let a = hump_amplitude(kr);
                // e^(1 − u)·(1 − e^(−u)) = e·(e^(−u) − e^(−2u)).
                kr * (-(-u).exp_m1() + a * std::f64::consts::E * ((-u).exp() - (-2.0 * u).exp()))
            }
        }
    }

    /// ∫₀ˣ of the mobilised fraction over displacement, m (x ≥ 0, m), in closed form.
    pub fn integral(&self, x_m: f64) -> f64 {
        let x = x_m.max(0.0);
        match *self {
            Mobilisation::Exponential { k_m } => x + k_m * (-x / k_m).exp_m1(),
            Mobilisation::Hump(h) => {
                let kw = h.peak_displacement_m;
                let u = x / kw;
                let kr = h.residual_ratio;
                let a = hump_amplitude(kr);
                // ∫₀ᵁ(1 − e^(−u))du = U + expm1(−U); ∫₀ᵁ(e^(−u) − e^(−2u))du = −expm1(−U) + ½expm1(−2U).
                let rise = u + (-u).exp_m1();
                let hump = -(-u).exp_m1() + 0.5 * (-2.0 * u).exp_m1();
                kw * kr * (rise + a * std::f64::consts::E * hump)
            }
        }
    }

    /// Mean of the mobilised fraction over a displacement varying linearly from `a_m` to `b_m`
    /// (both ≥ 0, m): (I(b) − I(a))/(b − a), its midpoint value where the two nearly coincide.
    pub fn mean_between(&self, a_m: f64, b_m: f64) -> f64 {
        if (b_m - a_m).abs() < 1e-6 * self.scale_m() {
            return self.at(0.5 * (a_m + b_m));
        }
        (self.integral(b_m) - self.integral(a_m)) / (b_m - a_m)
    }

    /// The curve's displacement scale (K or K_w), m.
    fn scale_m(&self) -> f64 {
        match *self {
            Mobilisation::Exponential { k_m } => k_m,
            Mobilisation::Hump(h) => h.peak_displacement_m,
        }
    }
}

/// 1/(K_r(1 − 1/e)) − 1, the hump's amplitude, which puts the value 1 at j = K_w.
fn hump_amplitude(kr: f64) -> f64 {
    1.0 / (kr * (1.0 - (-1.0f64).exp())) - 1.0
}

/// Mobilised fraction of the shear strength at shear displacement `j_m` on `soil`.
pub fn mobilisation(soil: &Soil, j_m: f64) -> f64 {
    soil.mobilisation().at(j_m)
}

/// Shear stress τ = (c + σ tan φ)·m(j) at normal stress `normal_pa` and displacement `j_m`, Pa (eq 3).
pub fn stress(soil: &Soil, normal_pa: f64, j_m: f64) -> f64 {
    strength(soil, normal_pa) * mobilisation(soil, j_m)
}

/// Mean mobilisation over a contact of length `length_m` at slip `slip`, where j = i·x (eq 7):
/// (1/L)∫₀ᴸ m(ix)dx. For Janosi–Hanamoto it is 1 − K/(iL)·(1 − e^(−iL/K)), the bracket of eq 21.
///
/// Zero at zero slip. Negative slip (skid) is treated as zero.
pub fn mean_mobilisation(soil: &Soil, length_m: f64, slip: f64) -> f64 {
    let j_end = slip.max(0.0) * length_m;
    if j_end <= 0.0 {
        return 0.0;
    }
    match soil.mobilisation() {
        // Eq 21's bracket in the paper's variable x = iL/K: 1 + expm1(−x)/x keeps full precision
        // for small x, where 1 − (1 − e^−x)/x cancels (and the calibrated presets were fitted with it).
        Mobilisation::Exponential { k_m } => {
            let x = j_end / k_m;
            1.0 + (-x).exp_m1() / x
        }
        hump => hump.mean_between(0.0, j_end),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const HUMP: Mobilisation = Mobilisation::Hump(HumpShear {
        residual_ratio: 0.62,
        peak_displacement_m: 0.025,
    });

    #[test]
    fn the_hump_is_one_at_kw_and_tends_to_the_residual() {
        assert!((HUMP.at(0.025) - 1.0).abs() < 1e-12);
        assert!((HUMP.at(2.0) - 0.62).abs() < 1e-9);
        assert_eq!(HUMP.at(0.0), 0.0);
        assert!(HUMP.at(0.01) < 1.0 && HUMP.at(0.1) < 1.0 && HUMP.at(0.1) > 0.62);
    }

    #[test]
    fn closed_form_integrals_match_the_trapezoid_rule() {
        for curve in [HUMP, Mobilisation::Exponential { k_m: 0.015 }] {
            for x in [1e-4, 0.01, 0.025, 0.08, 0.4] {
                let n = 20_000;
                // The trapezoid rule's own error, ~L·h²·max|m″|/12, is about 1e-8 here.
                let h = x / n as f64;
                let trap: f64 = (0..n)
                    .map(|i| 0.5 * h * (curve.at(i as f64 * h) + curve.at((i + 1) as f64 * h)))
                    .sum();
                let exact = curve.integral(x);
                assert!(
                    (trap - exact).abs() < 1e-7 * x,
                    "{curve:?} x {x}: {trap} vs {exact}"
                );
            }
        }
    }

    #[test]
    fn the_mean_over_a_short_interval_is_the_value_there() {
        let m = HUMP.mean_between(0.03, 0.03 + 1e-12);
        assert!((m - HUMP.at(0.03)).abs() < 1e-9);
    }
}
