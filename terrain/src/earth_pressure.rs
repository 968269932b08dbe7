//! Rankine passive earth pressure and Terzaghi local-shear bearing-capacity factors.

use std::f64::consts::FRAC_PI_4;

/// Rankine passive earth pressure coefficient Kp = tan²(45° + φ/2) (paper eq 14).
pub fn rankine_passive(phi: f64) -> f64 {
    (FRAC_PI_4 + phi / 2.0).tan().powi(2)
}

/// Reach of a Rankine passive wedge of depth `depth_m` ahead of the wall it resists, m: its
/// failure plane rises from the wall's foot at 45° − φ/2 to the horizontal, so it meets the
/// surface depth/tan(45° − φ/2) ahead (Terzaghi, *Theoretical Soil Mechanics*, 1943, §§ 9–10).
pub fn rankine_passive_reach(depth_m: f64, phi: f64) -> f64 {
    depth_m / (FRAC_PI_4 - phi / 2.0).tan()
}

/// Terzaghi's local-shear friction angle φ′ with tan φ′ = (2/3)·tan φ, rad (paper eq 26 notes).
pub fn local_shear_angle(phi: f64) -> f64 {
    (2.0 / 3.0 * phi.tan()).atan()
}

/// Terzaghi bearing-capacity factors for a strip footing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BearingFactors {
    /// N_c.
    pub nc: f64,
    /// N_q.
    pub nq: f64,
    /// N_γ.
    pub ngamma: f64,
}

/// Terzaghi's factors at friction angle `phi` (rad); pass φ′ for local shear failure.
///
/// The one formula choice (DESIGN §3.1): Terzaghi's closed forms
/// N_q = e^{2(3π/4 − φ/2)tan φ} / (2 cos²(45° + φ/2)) and N_c = (N_q − 1) cot φ
/// (Terzaghi, *Theoretical Soil Mechanics*, 1943), and for N_γ, which Terzaghi tabulated but
/// gave no closed form for, Coduto's fit to Terzaghi's values
/// N_γ = 2(N_q + 1) tan φ / (1 + 0.4 sin 4φ) (Coduto, *Foundation Design*, 2nd ed., 2001).
pub fn terzaghi(phi: f64) -> BearingFactors {
    let t = phi.tan();
    let nq = (2.0 * (3.0 * std::f64::consts::PI / 4.0 - phi / 2.0) * t).exp()
        / (2.0 * (FRAC_PI_4 + phi / 2.0).cos().powi(2));
    let nc = (nq - 1.0) / t;
    let ngamma = 2.0 * (nq + 1.0) * t / (1.0 + 0.4 * (4.0 * phi).sin());
    BearingFactors { nc, nq, ngamma }
}

/// Bulldozing coefficients (K′_pc, K′_pγ) of paper eq 26 for soil friction angle `phi` (rad):
/// K′_pc = (N′_c − tan φ′)cos²φ′, K′_pγ = (2N′_γ/tan φ′ + 1)cos²φ′ with the local-shear φ′
/// (Wong eq 2.84 with Terzaghi's local-shear reduction).
pub fn bulldozing_coefficients(phi: f64) -> (f64, f64) {
    let phi_l = local_shear_angle(phi);
    let f = terzaghi(phi_l);
    let t = phi_l.tan();
    let c2 = phi_l.cos().powi(2);
    ((f.nc - t) * c2, (2.0 * f.ngamma / t + 1.0) * c2)
}
