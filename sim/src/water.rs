//! Still water on a rapier body: hull buoyancy from the exact submerged volume, hydrodynamic
//! drag, and a water propulsor for the floating phase.
//!
//! Frame: z up, gravity −z; the water is at rest with a flat surface at `Water::level_m`.
//! Everything is computed in f64 from the body's pose and handed to rapier as forces at points.
//! Added mass is omitted (it changes transients, not the floating equilibrium or steady speeds).

use glam::{DQuat, DVec3, Vec3};
use rapier3d::prelude::RigidBody;

/// Density of sea water at 15 °C and 35 ‰ salinity, kg/m³ (UNESCO 1981 equation of state gives ≈ 1026).
pub const SEA_WATER_DENSITY_KG_M3: f64 = 1025.0;

/// A body of still water with a flat surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Water {
    /// Surface elevation, m.
    pub level_m: f64,
    /// Density, kg/m³.
    pub density_kg_m3: f64,
    /// Gravitational acceleration, m/s² (the buoyancy is ρ·g·V, Archimedes).
    pub gravity_m_s2: f64,
}

impl Water {
    /// Sea water (1025 kg/m³, standard gravity) with its surface at `level_m`, m.
    pub fn sea(level_m: f64) -> Self {
        Self {
            level_m,
            density_kg_m3: SEA_WATER_DENSITY_KG_M3,
            gravity_m_s2: terrain::GRAVITY,
        }
    }

    /// Specific weight ρ·g, N/m³.
    pub fn specific_weight(&self) -> f64 {
        self.density_kg_m3 * self.gravity_m_s2
    }
}

/// The part of a body below the surface.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Submerged {
    /// Submerged volume, m³.
    pub volume_m3: f64,
    /// Centre of buoyancy (centroid of the submerged volume), world frame, m.
    pub centre_m: DVec3,
}

/// Drag constants of a hull; the force acts at the centre of buoyancy against the velocity
/// there, per hull axis: F = −(c_lin·u + ½·ρ·C_d·A·|u|·u)·φ with φ the submerged volume fraction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HullDrag {
    /// Pressure-drag coefficients along the hull's x, y, z axes, dimensionless.
    pub drag_coefficients: [f64; 3],
    /// Linear damping along the hull's x, y, z, N·s/m (a surrogate for wave-radiation damping).
    pub linear_n_s_m: [f64; 3],
    /// Linear damping of rotation, N·m·s/rad (a surrogate for roll/pitch/yaw radiation damping).
    pub angular_n_m_s_rad: f64,
}

impl Default for HullDrag {
    /// C_d = 1.05 on every axis: a cube face-on in turbulent flow (Hoerner, *Fluid-Dynamic
    /// Drag*, 1965, ch. 3, "cube": 1.05 face-on, 0.8 edge-on); a blunt tracked hull has no
    /// streamlining to lower it. Wave-making resistance is left out (Froude number u/√(gL)
    /// ≈ 0.1 at 1 m/s on 3.2 m, where it is small), so surge and sway have no linear term.
    /// Heave and rotation get linear surrogates for wave-radiation damping, chosen rather than
    /// measured, as a fifth of critical for the 4 t UATV hull (3.2 × 1.8 × 1.0 m, 0.69 m
    /// draft): heave 2·√(ρ g A_wp · m) ≈ 31 kN·s/m, roll 2·√(ρ g ∇ GM · I_xx) ≈ 7.4 kN·m·s/rad
    /// (GM ≈ 0.24 m). They settle oscillations in a few periods and move no equilibrium.
    fn default() -> Self {
        Self {
            drag_coefficients: [1.05; 3],
            linear_n_s_m: [0.0, 0.0, 6.0e3],
            angular_n_m_s_rad: 1.5e3,
        }
    }
}

/// Loads put on a body in one step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HullLoads {
    /// The submerged part.
    pub submerged: Submerged,
    /// Submerged volume over the hull volume, dimensionless (0 dry, 1 fully under).
    pub submerged_fraction: f64,
    /// Buoyancy force (vertical), N.
    pub buoyancy_n: f64,
    /// Drag force, world frame, N.
    pub drag_n: DVec3,
}

/// A box-shaped hull centred on its body's origin (body axes along the box edges).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxHull {
    /// Half the box's length, width and height, m.
    pub half_extents_m: [f64; 3],
    /// Drag constants.
    pub drag: HullDrag,
}

/// Corner `i` of the unit box: bit 0, 1, 2 set means +x, +y, +z.
fn corner(i: usize) -> DVec3 {
    let s = |bit: usize| if i & bit != 0 { 1.0 } else { -1.0 };
    DVec3::new(s(1), s(2), s(4))
}

/// The box's faces as corner indices, counter-clockwise seen from outside (outward normals).
const FACES: [[usize; 4]; 6] = [
    [1, 3, 7, 5],
    [0, 4, 6, 2],
    [2, 6, 7, 3],
    [0, 1, 5, 4],
    [4, 5, 7, 6],
    [0, 2, 3, 1],
];

/// World pose of a rapier body in f64: (translation, rotation).
pub(crate) fn pose64(rb: &RigidBody) -> (DVec3, DQuat) {
    let p = rb.position();
    (p.translation.as_dvec3(), p.rotation.as_dquat())
}

/// f64 → rapier's f32 vector.
pub(crate) fn v32(v: DVec3) -> Vec3 {
    v.as_vec3()
}

impl BoxHull {
    /// A box of length, width and height `size_m`, m, with the default drag.
    pub fn new(size_m: [f64; 3]) -> Self {
        Self {
            half_extents_m: size_m.map(|s| 0.5 * s),
            drag: HullDrag::default(),
        }
    }

    /// Volume of the box, m³.
    pub fn volume(&self) -> f64 {
        let [a, b, c] = self.half_extents_m;
        8.0 * a * b * c
    }

    /// Exact submerged volume and centre of buoyancy of the box at pose (`translation`,
    /// `rotation`) below a surface at `level_m`.
    ///
    /// Each face is clipped to the half-space z ≤ level (Sutherland & Hodgman, "Reentrant
    /// polygon clipping", CACM 17(1), 1974). The clipped solid is closed by a cap in the
    /// surface plane; by the divergence theorem its volume and first moment are sums of signed
    /// tetrahedra from any reference point over the boundary triangles (Mirtich, "Fast and
    /// accurate computation of polyhedral mass properties", J. Graphics Tools 1(2), 1996).
    /// Taking the reference point in the surface plane makes every cap tetrahedron flat, so
    /// the cap never has to be built.
    pub fn submerged(&self, translation: DVec3, rotation: DQuat, level_m: f64) -> Submerged {
        let h = DVec3::from(self.half_extents_m);
        let corners: [DVec3; 8] = std::array::from_fn(|i| translation + rotation * (corner(i) * h));
        let origin = DVec3::new(translation.x, translation.y, level_m);
        let (mut volume, mut moment) = (0.0, DVec3::ZERO);
        for face in FACES {
            let polygon = clip_below(face.map(|i| corners[i]), level_m);
            for k in 1..polygon.len().saturating_sub(1) {
                let (a, b, c) = (
                    polygon[0] - origin,
                    polygon[k] - origin,
                    polygon[k + 1] - origin,
                );
                let v = a.dot(b.cross(c)) / 6.0;
                volume += v;
                moment += v * (a + b + c) / 4.0;
            }
        }
        if volume <= 0.0 {
            return Submerged::default();
        }
        Submerged {
            volume_m3: volume,
            centre_m: origin + moment / volume,
        }
    }

    /// Adds buoyancy and drag for one step to `rb` (the caller resets the body's forces each
    /// step) and returns what was applied. Buoyancy ρ·g·V acts upward at the centre of buoyancy.
    pub fn apply(&self, rb: &mut RigidBody, water: &Water) -> HullLoads {
        let (t, q) = pose64(rb);
        let submerged = self.submerged(t, q, water.level_m);
        if submerged.volume_m3 <= 0.0 {
            return HullLoads::default();
        }
        let fraction = (submerged.volume_m3 / self.volume()).min(1.0);
        let buoyancy = water.specific_weight() * submerged.volume_m3;
        let at = submerged.centre_m;
        let u = q.inverse() * rb.velocity_at_point(v32(at)).as_dvec3();
        let [a, b, c] = self.half_extents_m;
        // Projected areas normal to the body's x, y and z axes.
        let area = [4.0 * b * c, 4.0 * a * c, 4.0 * a * b];
        let mut local = DVec3::ZERO;
        for k in 0..3 {
            let quadratic = 0.5 * water.density_kg_m3 * self.drag.drag_coefficients[k] * area[k];
            local[k] =
                -(self.drag.linear_n_s_m[k] * u[k] + quadratic * u[k].abs() * u[k]) * fraction;
        }
        let drag = q * local;
        let torque = -self.drag.angular_n_m_s_rad * fraction * rb.angvel().as_dvec3();
        rb.add_force_at_point(v32(DVec3::Z * buoyancy + drag), v32(at), true);
        rb.add_torque(v32(torque), true);
        HullLoads {
            submerged,
            submerged_fraction: fraction,
            buoyancy_n: buoyancy,
            drag_n: drag,
        }
    }
}

/// The part of the convex polygon `points` at or below z = `level` (Sutherland–Hodgman against
/// one plane: keep inside vertices, add the crossing point of every edge that crosses).
fn clip_below(points: [DVec3; 4], level: f64) -> Vec<DVec3> {
    let mut out = Vec::with_capacity(5);
    for k in 0..4 {
        let (p, q) = (points[k], points[(k + 1) % 4]);
        let (dp, dq) = (p.z - level, q.z - level);
        if dp <= 0.0 {
            out.push(p);
        }
        if (dp < 0.0 && dq > 0.0) || (dp > 0.0 && dq < 0.0) {
            out.push(p + (q - p) * (dp / (dp - dq)));
        }
    }
    out
}

/// A water propulsor (propeller or waterjet) fixed to the hull.
///
/// Thrust falls linearly from the bollard pull T₀ at rest to zero at the speed u_max,
/// T = c·T₀·(1 − c·u/u_max) clamped to [0, T₀] in magnitude for a command c ∈ [−1, 1] and the
/// hull's speed u along the thrust axis: the straight thrust–speed line of a fixed-pitch
/// propeller at constant power setting (Carlton, *Marine Propellers and Propulsion*, 2nd ed.
/// 2007, ch. 6: K_T falls nearly linearly with advance ratio). Thrust deduction and wake are
/// ignored. It works only while the hull is afloat: buoyancy carries at least
/// `afloat_share` of the weight; once the hull grounds the tracks take over.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Propulsor {
    /// Bollard pull T₀ (thrust at zero speed), N.
    pub bollard_pull_n: f64,
    /// Speed at which the thrust falls to zero, m/s.
    pub max_speed_m_s: f64,
    /// Point of action in the body frame, m.
    pub point_m: [f64; 3],
    /// Thrust direction in the body frame (unit vector).
    pub axis: [f64; 3],
    /// Share of the weight buoyancy must carry for the propulsor to work, dimensionless.
    pub afloat_share: f64,
}

impl Propulsor {
    /// Thrust for command `command` (clamped to [−1, 1]) at speed `speed_m_s`, m/s, along the
    /// thrust axis, N.
    pub fn thrust_n(&self, command: f64, speed_m_s: f64) -> f64 {
        let c = command.clamp(-1.0, 1.0);
        let limit = (1.0 - c.signum() * speed_m_s / self.max_speed_m_s).clamp(0.0, 1.0);
        c * self.bollard_pull_n * limit
    }

    /// Adds the thrust for `command` to `rb` when `buoyancy_share` (buoyancy over the whole
    /// vehicle's weight, dimensionless: the hull body alone is not the vehicle) is at least
    /// `afloat_share`, and returns the thrust applied, N.
    pub fn apply(&self, rb: &mut RigidBody, command: f64, buoyancy_share: f64) -> f64 {
        if buoyancy_share < self.afloat_share {
            return 0.0;
        }
        let (t, q) = pose64(rb);
        let at = t + q * DVec3::from(self.point_m);
        let axis = q * DVec3::from(self.axis).normalize();
        let speed = rb.velocity_at_point(v32(at)).as_dvec3().dot(axis);
        let thrust = self.thrust_n(command, speed);
        rb.add_force_at_point(v32(axis * thrust), v32(at), true);
        thrust
    }
}
