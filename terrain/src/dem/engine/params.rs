//! The DEM parameters: materials, interactions, time step, coarse graining and `DemParams`.
//!
//! Materials and interactions are the paper's Table 1; the time step is a fraction of the
//! Rayleigh step; `DemParams` is what a world is made of.

use serde::Serialize;

use crate::error::{ParamError, check_range};

/// Elastic and inertial properties of a particle material (Table 1, "particle intrinsic").
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Material {
    /// Solid (particle) density ρ, kg/m³.
    pub density_kg_m3: f64,
    /// Shear modulus G, Pa.
    pub shear_modulus_pa: f64,
    /// Poisson's ratio ν, dimensionless.
    pub poisson: f64,
}

impl Material {
    /// The paper's calibrated sand (Table 1): ρ = 2670 kg/m³, G = 1.15·10⁷ Pa, ν = 0.3.
    ///
    /// G is EDEM's calibrated value, two to three orders below quartz: DEM practice softens
    /// particles to lengthen the Rayleigh step; the bulk friction it was calibrated for
    /// does not depend on it while overlaps stay small.
    pub const TABLE1_SAND: Material = Material {
        density_kg_m3: 2670.0,
        shear_modulus_pa: 1.15e7,
        poisson: 0.3,
    };

    /// Checks each field; the error names it and its allowed range.
    pub fn validate(&self, owner: &str) -> Result<(), ParamError> {
        check_range(
            owner,
            "density_kg_m3",
            self.density_kg_m3,
            1.0,
            1e5,
            "kg/m³",
        )?;
        check_range(
            owner,
            "shear_modulus_pa",
            self.shear_modulus_pa,
            1e3,
            1e12,
            "Pa",
        )?;
        check_range(owner, "poisson", self.poisson, 0.0, 0.49, "")?;
        Ok(())
    }

    /// Young's modulus E = 2G(1 + ν), Pa (isotropic elasticity).
    pub fn youngs_modulus(&self) -> f64 {
        2.0 * self.shear_modulus_pa * (1.0 + self.poisson)
    }
}

/// Coefficients of one kind of contact (Table 1, "particle–particle" or "particle–rubber").
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Interaction {
    /// Coefficient of restitution e, dimensionless in (0, 1].
    pub restitution: f64,
    /// Coefficient of static (Coulomb) friction μs, dimensionless.
    pub static_friction: f64,
    /// Coefficient of rolling friction μr, dimensionless (a lever arm in particle radii).
    pub rolling_friction: f64,
}

impl Interaction {
    /// Sand on sand (Table 1): e = 0.43, μs = 0.75, μr = 0.27.
    pub const TABLE1_PARTICLE_PARTICLE: Interaction = Interaction {
        restitution: 0.43,
        static_friction: 0.75,
        rolling_friction: 0.27,
    };

    /// Sand on the rubber track shoe (Table 1): e = 0.47, μs = 0.52, μr = 0.24.
    pub const TABLE1_PARTICLE_RUBBER: Interaction = Interaction {
        restitution: 0.47,
        static_friction: 0.52,
        rolling_friction: 0.24,
    };

    /// Checks each field; the error names it and its allowed range.
    pub fn validate(&self, owner: &str) -> Result<(), ParamError> {
        check_range(owner, "restitution", self.restitution, 1e-3, 1.0, "")?;
        check_range(
            owner,
            "static_friction",
            self.static_friction,
            0.0,
            10.0,
            "",
        )?;
        check_range(
            owner,
            "rolling_friction",
            self.rolling_friction,
            0.0,
            1.0,
            "",
        )?;
        Ok(())
    }
}

/// Which rolling-resistance law acts at contacts (Ai, Chen, Rotter & Ooi, "Assessment of
/// rolling resistance models in discrete element simulations", Powder Technol. 206 (2011) 269).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum RollingModel {
    /// EDEM's "standard rolling friction" (Ai et al. model A, constant directional torque):
    /// τᵢ = −μr·Fn·Rᵢ·ω̂ᵢ with Rᵢ the distance from particle i's centre to the contact point
    /// (its radius, not R*: for two equal spheres R* = R/2, half the torque) and ω̂ᵢ the unit
    /// vector of particle i's own angular velocity (EDEM Theory Reference Guide).
    ConstantTorque,
    /// Ai et al. model C, elastic–plastic spring–dashpot: an incremental rolling spring
    /// kr = 2.25·kn·μr²·R*² capped at μr·R*·Fn, plus a viscous torque −Cr·ω_rel with
    /// Cr = 2·ηr·√(Ir·kr) while the spring is below its cap (their f = 0 option).
    ElasticPlastic {
        /// Rolling viscous damping ratio ηr, dimensionless (Ai et al. use 0.3).
        damping_ratio: f64,
    },
}

impl RollingModel {
    /// Ai et al.'s model C with their damping ratio ηr = 0.3.
    pub const ELASTIC_PLASTIC_AI: RollingModel =
        RollingModel::ElasticPlastic { damping_ratio: 0.3 };

    /// Checks the damping ratio; the error names it and its allowed range.
    pub fn validate(&self, owner: &str) -> Result<(), ParamError> {
        if let RollingModel::ElasticPlastic { damping_ratio } = self {
            check_range(owner, "rolling damping_ratio", *damping_ratio, 0.0, 2.0, "")?;
        }
        Ok(())
    }
}

/// Rayleigh-wave time step Δt_R = πR√(ρ/G)/(0.1631ν + 0.8766), s, for the smallest particle
/// radius R (EDEM Theory Reference Guide; Li, Xu & Thornton, Powder Technol. 160 (2005) 219):
/// the time a Rayleigh wave needs to cross one particle, the upper bound of a stable explicit step.
pub fn rayleigh_time_step(radius_m: f64, material: &Material) -> f64 {
    std::f64::consts::PI * radius_m * (material.density_kg_m3 / material.shear_modulus_pa).sqrt()
        / (0.1631 * material.poisson + 0.8766)
}

/// Fraction of the Rayleigh step used by default, dimensionless. EDEM advises 20–40 %, and at
/// 0.25 a Hertz collision of two 3 mm grains at 1 m/s spans about 10 steps (longer when
/// slower, since the contact time ∝ v^−1/5), the set restitution met within 1.6 %. Under
/// load the contacts stiffen (Sn ∝ δ^½) and the rotational modes of spheres set the stable
/// step (O'Sullivan & Bray, Eng. Comput. 21 (2004) 278): with free spins (the elastic-plastic
/// rolling model, or μr = 0) the shear box's peak τ/σ at 50 kPa was 0.67 and 0.51 at 0.25,
/// and 1.03 / 0.96 / 1.07 and 0.73 / 0.67 / 0.73 at 0.125, 0.0625 and 0.03125 (scale 5), so
/// the default is 0.125 (`tests/dem_soil_test.rs` checks it against half of it).
pub const RAYLEIGH_SAFETY: f64 = 0.125;

/// Damping ratio β = ln e/√(ln²e + π²) from the restitution coefficient e (EDEM and
/// LIGGGHTS Hertz–Mindlin; Tsuji, Tanaka & Ishida, Powder Technol. 71 (1992) 239). Negative for e < 1.
pub fn damping_ratio(restitution: f64) -> f64 {
    let l = restitution.ln();
    l / (l * l + std::f64::consts::PI * std::f64::consts::PI).sqrt()
}

/// Coarse-graining by geometric similarity: particles `scale` times larger than the paper's
/// 3 mm, every material and contact coefficient unchanged.
///
/// Scaling law (Bierwisch, Kraft, Riedel & Moseler, J. Mech. Phys. Solids 57 (2009) 10;
/// Radl, Radeke, Khinast & Sundaresan, 2011): with Hertz contacts a contact force is
/// F ∝ E*·R²·(δ/R)^{3/2} on a cross-section ∝ R², so the stress–strain relation of the
/// packing, its solid fraction (hence bulk density), its friction and its rolling-friction
/// torques (∝ μr·F·R) are independent of R at equal δ/R; gravity stresses ρ·g·z do not
/// involve R. What changes: N ∝ 1/s³, the Rayleigh step ∝ s, so cost ∝ s⁻⁴; and features
/// smaller than a few particle diameters (grouser height, shear-band thickness ≈ 10 d)
/// are resolved more coarsely, which is the price.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CoarseGraining {
    /// Radius of the real (reference) particle, m (Table 1: 3 mm).
    pub reference_radius_m: f64,
    /// Scale factor s ≥ 1, dimensionless.
    pub scale: f64,
}

impl CoarseGraining {
    /// The paper's 3 mm particle, scale `scale`.
    pub fn table1(scale: f64) -> Result<Self, ParamError> {
        check_range("coarse graining", "scale", scale, 1.0, 20.0, "")?;
        Ok(Self {
            reference_radius_m: 3e-3,
            scale,
        })
    }

    /// The simulated particle radius s·R, m.
    pub fn radius(&self) -> f64 {
        self.scale * self.reference_radius_m
    }
}

/// Verlet skin as a fraction of the particle radius: 0.3 R lets a particle move 0.15 R
/// (tens of steps at soil speeds) between list rebuilds while adding few non-touching pairs.
pub const SKIN_PER_RADIUS: f64 = 0.3;

/// What a world is made of, SI units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DemParams {
    /// Particle material.
    pub material: Material,
    /// Particle–particle coefficients.
    pub interaction: Interaction,
    /// Rolling-resistance law for every contact.
    pub rolling: RollingModel,
    /// Gravity, m/s² (vector).
    pub gravity: [f64; 3],
    /// Time step, s.
    pub time_step_s: f64,
    /// Verlet skin, m.
    pub skin_m: f64,
}

impl DemParams {
    /// Table 1 sand with Ai et al.'s elastic-plastic rolling resistance (model C), standard
    /// gravity along −z and the step `RAYLEIGH_SAFETY`·Δt_R for the smallest radius
    /// `min_radius_m`.
    ///
    /// Table 1 gives μr = 0.27 but not the rolling model. EDEM's standard form (model A,
    /// [`RollingModel::ConstantTorque`]) resists each grain's own spin at every contact:
    /// solved to convergence it makes Table 1's sand a material whose 10-grain column stands
    /// and whose shear box gives φ ≈ 57–60° (scales 8–4). The paper calibrated Table 1 from
    /// angle-of-repose tests first; model C, which resists the relative rolling of the two
    /// grains at a contact, gives a repose angle of 27–33° and φ 41–48° at scales 8–3, a
    /// dense sand; the Ansys Rocky DEM technical manual (§2.3) recommends it for most
    /// simulations and model A only where a high angle of repose is wanted.
    pub fn table1(min_radius_m: f64) -> Result<Self, ParamError> {
        Self::table1_of(Material::TABLE1_SAND, min_radius_m)
    }

    /// [`Self::table1`] with grains of `material` instead of Table 1's (a sensitivity study:
    /// the step follows the material's Rayleigh time).
    pub fn table1_of(material: Material, min_radius_m: f64) -> Result<Self, ParamError> {
        check_range(
            "DEM parameters",
            "min_radius_m",
            min_radius_m,
            1e-5,
            1.0,
            "m",
        )?;
        material.validate("DEM parameters")?;
        Ok(Self {
            material,
            interaction: Interaction::TABLE1_PARTICLE_PARTICLE,
            rolling: RollingModel::ELASTIC_PLASTIC_AI,
            gravity: [0.0, 0.0, -crate::GRAVITY],
            time_step_s: RAYLEIGH_SAFETY * rayleigh_time_step(min_radius_m, &material),
            skin_m: SKIN_PER_RADIUS * min_radius_m,
        })
    }
}
