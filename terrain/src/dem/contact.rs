//! Hertz–Mindlin (no slip) contact with tangential history, Coulomb limit, restitution
//! damping and rolling friction — the law EDEM and LIGGGHTS call `hertz/mindlin`.
//!
//! Sources: normal force, Hertz (1882), Johnson, *Contact Mechanics* (1985) §4.2;
//! tangential stiffness, Mindlin (1949) with the no-slip simplification of Tsuji et al.
//! (Powder Technol. 71, 1992, 239); damping and the coefficient set as in the EDEM Theory
//! Reference Guide and LIGGGHTS `normal_model_hertz` / `tangential_model_history`:
//!
//! - Fn = 4/3·E*·√R*·δ^{3/2},  Sn = 2E*√(R*δ) (tangent stiffness dFn/dδ)
//! - Fn,d = −2√(5/6)·|β|·√(Sn·m*)·vn,  β = ln e/√(ln²e + π²)
//! - St = 8G*√(R*δ),  Ft = −St·ξ − 2√(5/6)·|β|·√(St·m*)·vt,  |St·ξ| ≤ μs·Fn
//!
//! with 1/E* = (1−ν₁²)/E₁ + (1−ν₂²)/E₂, 1/G* = (2−ν₁)/G₁ + (2−ν₂)/G₂, 1/R* = 1/R₁ + 1/R₂,
//! 1/m* = 1/m₁ + 1/m₂ (a rigid wall or a prescribed-motion body has 1/E = 1/G = 1/R = 1/m = 0).
//!
//! The total normal force is not clipped at zero: the short tensile tail at the end of a
//! collision is what makes this damping return exactly the set restitution for a Hertz
//! spring (integrating m*δ̈ = −Fn − Fn,d gives e to 10⁻⁸; clipping it raises e = 0.43 to 0.50).
//! Friction and rolling caps use max(Fn, 0), so a separating contact carries no friction.

use serde::Serialize;

use super::params::{Interaction, Material, RollingModel, damping_ratio};
use super::vec3::V3;
use crate::error::ParamError;

/// √(5/6), the factor Tsuji et al. fitted so that the Hertz dashpot meets e.
const SQRT_5_6: f64 = 0.912_870_929_175_276_9;

/// The coefficients of one contact pairing (particle–particle, particle–wall, …).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ContactLaw {
    /// Effective Young's modulus E*, Pa.
    pub e_star: f64,
    /// Effective shear modulus G*, Pa.
    pub g_star: f64,
    /// Dashpot factor 2√(5/6)·|β|, dimensionless.
    pub damping: f64,
    /// Static friction μs, dimensionless.
    pub mu_s: f64,
    /// Rolling friction μr, dimensionless.
    pub mu_r: f64,
    /// Rolling-resistance law.
    pub rolling: RollingModel,
    /// √(St/Sn) = √(4G*/E*), dimensionless: the tangential dashpot's √(St·m*) from the
    /// normal one's √(Sn·m*) (both stiffnesses ∝ √(R*δ)).
    pub sqrt_st_over_sn: f64,
}

/// Contact history carried from step to step, SI units.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct History {
    /// Tangential spring elongation ξ, m.
    pub tangential: V3,
    /// Elastic rolling torque of the spring–dashpot model, N·m (unused by the constant-torque model).
    pub rolling: V3,
}

/// Geometry and inertia of one contact at this instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry {
    /// Unit normal pointing from body j to particle i.
    pub normal: V3,
    /// Overlap δ = Rᵢ + Rⱼ − distance, m (> 0 in contact).
    pub overlap: f64,
    /// Effective radius R*, m.
    pub r_star: f64,
    /// Effective mass m*, kg.
    pub m_star: f64,
    /// Distance from particle i's centre to the contact point, m.
    pub arm_i: f64,
    /// The same for j, m (0 for walls and bodies, which get no constant rolling torque).
    pub arm_j: f64,
    /// Rolling inertia Iᵣ = [1/(Iᵢ + mᵢRᵢ²) + 1/(Iⱼ + mⱼRⱼ²)]⁻¹, kg·m² (Ai et al. 2011 eq. 19).
    pub rolling_inertia: f64,
}

/// Relative motion at the contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics {
    /// Velocity of i's contact point relative to j's, m/s.
    pub v_rel: V3,
    /// Angular velocity of i, rad/s.
    pub omega_i: V3,
    /// Angular velocity of j, rad/s.
    pub omega_j: V3,
}

/// What the contact does to its two partners.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Forces {
    /// Force on i (j receives its negative), N.
    pub force_i: V3,
    /// Rolling-resistance torque on i, N·m.
    pub rolling_i: V3,
    /// Rolling-resistance torque on j, N·m.
    pub rolling_j: V3,
}

/// The unit vector of `w` (zero for the zero vector).
#[inline]
pub(crate) fn unit(w: V3) -> V3 {
    let m2 = w.norm2();
    if m2 > 0.0 {
        w * (1.0 / m2.sqrt())
    } else {
        V3::ZERO
    }
}

/// `v` with its component along unit `n` removed.
fn tangential_part(v: V3, n: V3) -> V3 {
    v - n * v.dot(n)
}

/// Re-projects a history vector into the tangent plane of the current normal, keeping its
/// length (LIGGGHTS rotates shear history the same way), so a rolling pair keeps its spring.
fn rotate_into_plane(h: V3, n: V3) -> V3 {
    let old = h.norm2();
    if old == 0.0 {
        return h;
    }
    let p = tangential_part(h, n);
    let new = p.norm2();
    if new == 0.0 {
        V3::ZERO
    } else {
        p * (old / new).sqrt()
    }
}

impl ContactLaw {
    /// The law between particle material `a` and `b` (`None`: a rigid surface).
    pub fn new(
        a: &Material,
        b: Option<&Material>,
        interaction: &Interaction,
        rolling: RollingModel,
        owner: &str,
    ) -> Result<Self, ParamError> {
        a.validate(owner)?;
        interaction.validate(owner)?;
        rolling.validate(owner)?;
        let inv_e = |m: &Material| (1.0 - m.poisson * m.poisson) / m.youngs_modulus();
        let inv_g = |m: &Material| (2.0 - m.poisson) / m.shear_modulus_pa;
        let (be, bg) = match b {
            Some(m) => {
                m.validate(owner)?;
                (inv_e(m), inv_g(m))
            }
            None => (0.0, 0.0),
        };
        let (e_star, g_star) = (1.0 / (inv_e(a) + be), 1.0 / (inv_g(a) + bg));
        Ok(Self {
            e_star,
            g_star,
            sqrt_st_over_sn: (4.0 * g_star / e_star).sqrt(),
            damping: 2.0 * SQRT_5_6 * damping_ratio(interaction.restitution).abs(),
            mu_s: interaction.static_friction,
            mu_r: interaction.rolling_friction,
            rolling,
        })
    }

    /// Forces of a contact with `g.overlap > 0`, advancing its `history` over `dt` s.
    pub fn evaluate(&self, g: &Geometry, k: &Kinematics, history: &mut History, dt: f64) -> Forces {
        self.evaluate_with_units(g, k, unit(k.omega_i), unit(k.omega_j), history, dt)
    }

    /// [`Self::evaluate`] with the unit vectors of ωᵢ and ωⱼ given (zero for ω = 0), so a
    /// world computes them once per particle and step instead of once per contact.
    /// Always inlined, so the world's pair and surface loops keep the contact in registers.
    #[inline(always)]
    pub fn evaluate_with_units(
        &self,
        g: &Geometry,
        k: &Kinematics,
        unit_i: V3,
        unit_j: V3,
        history: &mut History,
        dt: f64,
    ) -> Forces {
        let n = g.normal;
        let root = (g.r_star * g.overlap).sqrt();
        let sn = 2.0 * self.e_star * root;
        let vn = k.v_rel.dot(n);
        // √(Sn·m*) once; √(St·m*) = √(St/Sn)·√(Sn·m*) with St/Sn = 4G*/E* (same √(R*δ)).
        let sqrt_sn_m = (sn * g.m_star).sqrt();
        let fn_total = 4.0 / 3.0 * self.e_star * root * g.overlap - self.damping * sqrt_sn_m * vn;
        let fn_pos = fn_total.max(0.0);

        let vt = k.v_rel - n * vn;
        let st = 8.0 * self.g_star * root;
        let xi = rotate_into_plane(history.tangential, n) + vt * dt;
        let spring = xi * st;
        let cap = self.mu_s * fn_pos;
        let s2 = spring.norm2();
        let ft = if s2 > cap * cap {
            // Sliding: the spring is shortened to the Coulomb limit and the dashpot is off
            // (LIGGGHTS tangential_model_history), so the force is exactly μs·Fn.
            let s = s2.sqrt();
            history.tangential = xi * (cap / s);
            spring * (-cap / s)
        } else {
            history.tangential = xi;
            let sqrt_st_m = self.sqrt_st_over_sn * sqrt_sn_m;
            -(spring + vt * (self.damping * sqrt_st_m))
        };
        let (rolling_i, rolling_j) = match self.rolling {
            RollingModel::ConstantTorque => {
                let t = self.mu_r * fn_pos;
                (unit_i * (-t * g.arm_i), unit_j * (-t * g.arm_j))
            }
            RollingModel::ElasticPlastic { .. } => {
                self.elastic_plastic_rolling(g, k, history, sn, fn_pos, dt)
            }
        };
        Forces {
            force_i: n * fn_total + ft,
            rolling_i,
            rolling_j,
        }
    }

    fn elastic_plastic_rolling(
        &self,
        g: &Geometry,
        k: &Kinematics,
        history: &mut History,
        sn: f64,
        fn_pos: f64,
        dt: f64,
    ) -> (V3, V3) {
        match self.rolling {
            RollingModel::ConstantTorque => (V3::ZERO, V3::ZERO),
            RollingModel::ElasticPlastic { damping_ratio } => {
                let n = g.normal;
                // Rolling only: the twist component along the normal is not resisted.
                let w_rel = tangential_part(k.omega_i - k.omega_j, n);
                let kr = 2.25 * sn * self.mu_r * self.mu_r * g.r_star * g.r_star;
                let cap = self.mu_r * g.r_star * fn_pos;
                let mut m = rotate_into_plane(history.rolling, n) - w_rel * (kr * dt);
                let total = if m.norm() > cap {
                    m = m * (cap / m.norm());
                    m
                } else {
                    m - w_rel * (2.0 * damping_ratio * (g.rolling_inertia * kr).sqrt())
                };
                history.rolling = m;
                (total, -total)
            }
        }
    }
}
