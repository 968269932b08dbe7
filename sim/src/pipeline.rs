//! A towed pipeline: a chain of rigid cylindrical segments joined by spherical joints, with
//! buoyancy and drag in water, penalty ground contact with Coulomb friction, and a spring hitch
//! to the towing body whose force is the measured hitch tension.
//!
//! Each segment carries two stations at ±L/4 along its axis, each standing for half the
//! segment; every load is evaluated per station from its depth, height above the ground and
//! velocity, so a segment lying on a slope or half in the swash gets the right moments.
//! Segments have no colliders: ground contact is the station model, which keeps rapier's work
//! to the joints alone. On a beach, pass `&|x, y| beach.height(x, y)` as the ground and
//! `Water::sea(beach.water_level())` as the water: a station above the surface gets no water load.
//!
//! Joints: spherical impulse joints between segments of equal mass are well conditioned; the
//! heavy vehicle is coupled through the explicit hitch spring, so the solver never sees the
//! 100:1 mass ratio. Measured at 4 ms and 2 solver iterations, 20 × 100 kg segments towed at
//! 10 kN open the joints by under 1 mm, and a step (forces plus rapier) costs ~34 µs;
//! rapier's multibody (reduced-coordinate) spherical joints cost ~1.2 ms per step for the
//! same chain, so they are not used.

use glam::{DQuat, DVec3, Vec3};
use rapier3d::prelude::*;

use crate::water::{Water, pose64, v32};

/// Why a pipeline specification was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PipelineError {
    /// A field is outside its allowed range.
    #[error("pipeline {field} = {value} is outside the allowed range [{min}, {max}] {unit}")]
    OutOfRange {
        /// The field's name.
        field: &'static str,
        /// The value given.
        value: f64,
        /// Smallest allowed value.
        min: f64,
        /// Largest allowed value.
        max: f64,
        /// The field's unit.
        unit: &'static str,
    },
}

/// Allowed ranges of the specification's fields, as (min, max).
pub mod limits {
    /// Segment count.
    pub const SEGMENTS: (usize, usize) = (1, 500);
    /// Segment length, m.
    pub const SEGMENT_LENGTH_M: (f64, f64) = (0.1, 50.0);
    /// Outer diameter, m.
    pub const OUTER_DIAMETER_M: (f64, f64) = (0.01, 2.0);
    /// Mass per metre, kg/m.
    pub const MASS_PER_M_KG_M: (f64, f64) = (0.1, 2000.0);
    /// Coulomb friction coefficient on the ground, dimensionless.
    pub const FRICTION: (f64, f64) = (0.0, 2.0);
    /// Drag coefficients, dimensionless.
    pub const DRAG: (f64, f64) = (0.0, 5.0);
}

/// A pipeline: `segments` rigid segments of `segment_length_m` each.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PipelineSpec {
    /// Number of segments.
    pub segments: usize,
    /// Length of one segment, m.
    pub segment_length_m: f64,
    /// Outer diameter, m.
    pub outer_diameter_m: f64,
    /// Mass per metre as towed (pipe wall plus contents), kg/m.
    pub mass_per_m_kg_m: f64,
    /// Coulomb friction coefficient against the ground, dimensionless.
    pub friction: f64,
    /// Cross-flow drag coefficient on D·L, dimensionless.
    pub normal_drag: f64,
    /// Axial skin-friction coefficient on the wetted area π·D·L, dimensionless.
    pub axial_drag: f64,
}

impl Default for PipelineSpec {
    /// Twenty 5 m segments of a 0.25 m hose at 20 kg/m (100 kg each); μ = 0.5 on sand, a
    /// typical pipe–sand Coulomb coefficient (DNV-RP-F109, *On-bottom stability design of
    /// submarine pipelines*, 2010, takes 0.6 for sand; set it per mission); cross-flow C_d = 1.2, a smooth circular cylinder at
    /// subcritical Reynolds number (Hoerner, *Fluid-Dynamic Drag*, 1965, ch. 3); axial
    /// C_f = 0.004, turbulent flat-plate skin friction at Re ≈ 10⁶–10⁷ (ITTC-1957 line).
    fn default() -> Self {
        Self {
            segments: 20,
            segment_length_m: 5.0,
            outer_diameter_m: 0.25,
            mass_per_m_kg_m: 20.0,
            friction: 0.5,
            normal_drag: 1.2,
            axial_drag: 0.004,
        }
    }
}

fn check(
    field: &'static str,
    value: f64,
    (min, max): (f64, f64),
    unit: &'static str,
) -> Result<(), PipelineError> {
    if value.is_finite() && (min..=max).contains(&value) {
        Ok(())
    } else {
        Err(PipelineError::OutOfRange {
            field,
            value,
            min,
            max,
            unit,
        })
    }
}

impl PipelineSpec {
    /// Checks every field against [`limits`].
    pub fn validate(&self) -> Result<(), PipelineError> {
        let (lo, hi) = limits::SEGMENTS;
        let count = self.segments as f64;
        check("segments", count, (lo as f64, hi as f64), "segments")?;
        let d = "(dimensionless)";
        [
            (
                "segment_length_m",
                self.segment_length_m,
                limits::SEGMENT_LENGTH_M,
                "m",
            ),
            (
                "outer_diameter_m",
                self.outer_diameter_m,
                limits::OUTER_DIAMETER_M,
                "m",
            ),
            (
                "mass_per_m_kg_m",
                self.mass_per_m_kg_m,
                limits::MASS_PER_M_KG_M,
                "kg/m",
            ),
            ("friction", self.friction, limits::FRICTION, d),
            ("normal_drag", self.normal_drag, limits::DRAG, d),
            ("axial_drag", self.axial_drag, limits::DRAG, d),
        ]
        .into_iter()
        .try_for_each(|(field, value, range, unit)| check(field, value, range, unit))
    }

    /// Mass of one segment, kg.
    pub fn segment_mass_kg(&self) -> f64 {
        self.mass_per_m_kg_m * self.segment_length_m
    }

    /// Total length, m.
    pub fn length_m(&self) -> f64 {
        self.segments as f64 * self.segment_length_m
    }

    /// Total mass, kg.
    pub fn mass_kg(&self) -> f64 {
        self.segments as f64 * self.segment_mass_kg()
    }
}

/// Area of a circle of radius `r`, m, below a horizontal line at height `h`, m, above its
/// lowest point (h clamped to [0, 2r]), m²: the circular segment r²·acos((r−h)/r) − (r−h)·√(2rh − h²)
/// (e.g. Weisstein, "Circular Segment", MathWorld).
pub fn circular_segment_area(r: f64, h: f64) -> f64 {
    let h = h.clamp(0.0, 2.0 * r);
    let d = r - h;
    r * r * (d / r).clamp(-1.0, 1.0).acos() - d * (h * (2.0 * r - h)).max(0.0).sqrt()
}

/// Numerical constants of the ground contact and hitch.
///
/// Both are explicit spring–dampers, so their natural frequency must stay well below 1/dt:
/// at 4 ms, 5 Hz gives ω·dt = 0.13 and 8 Hz 0.2, inside the semi-implicit Euler limit of 2
/// with room for the damping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PipelineNumerics {
    /// Natural frequency of a station's mass on its ground spring, Hz (static sink g/ω²).
    pub contact_frequency_hz: f64,
    /// Damping ratio of the ground spring, dimensionless.
    pub contact_damping_ratio: f64,
    /// Speed below which Coulomb friction is regularised, m/s: F = −μN·v/√(v² + v₀²).
    pub friction_speed_m_s: f64,
    /// Natural frequency of the first segment's mass on the hitch spring, Hz.
    pub hitch_frequency_hz: f64,
    /// Damping ratio of the hitch spring, dimensionless.
    pub hitch_damping_ratio: f64,
    /// Damping ratio of a floating station's heave, dimensionless: a linear surrogate for
    /// wave-radiation damping (chosen, not measured; it does not move the floating equilibrium).
    pub heave_damping_ratio: f64,
}

impl Default for PipelineNumerics {
    /// 5 Hz ground (1 cm static sink), 8 Hz hitch (≈ 4 cm stretch per 10 kN on 100 kg segments),
    /// critical ground damping (no bounce), half-critical hitch damping, v₀ = 1 cm/s
    /// (friction within 0.02 % of μN at 0.5 m/s), a fifth of critical heave damping afloat.
    fn default() -> Self {
        Self {
            contact_frequency_hz: 5.0,
            contact_damping_ratio: 1.0,
            friction_speed_m_s: 0.01,
            hitch_frequency_hz: 8.0,
            hitch_damping_ratio: 0.5,
            heave_damping_ratio: 0.2,
        }
    }
}

/// What the pipeline did in the last call to [`Pipeline::apply_forces`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PipelineLoads {
    /// Hitch force on the pipeline's front end, world frame, N.
    pub hitch_force_n: DVec3,
    /// Hitch tension: the hitch force along the line from the front end to the hitch, N
    /// (negative if the towing body pushes).
    pub hitch_tension_n: f64,
    /// Total ground normal force, N.
    pub ground_normal_n: f64,
    /// Total buoyancy, N.
    pub buoyancy_n: f64,
}

/// A pipeline built in a rapier world and hitched to a body.
#[derive(Debug, Clone)]
pub struct Pipeline {
    spec: PipelineSpec,
    segments: Vec<RigidBodyHandle>,
    /// The towing body and the hitch point in its frame, m.
    hitch: Option<(RigidBodyHandle, DVec3)>,
    /// Per-station ground stiffness, N/m, and damping, N·s/m.
    contact: (f64, f64),
    /// Hitch stiffness, N/m, and damping, N·s/m.
    hitch_spring: (f64, f64),
    friction_speed_m_s: f64,
    heave_damping_ratio: f64,
    loads: PipelineLoads,
}

/// Thin-walled tube inertia of a segment of mass `m`, radius `r`, length `l` about its axis (x)
/// and across it: m·r² and m·(r²/2 + l²/12) (a thin cylindrical shell, standard tables).
fn segment_mass_properties(m: f64, r: f64, l: f64) -> MassProperties {
    let axial = m * r * r;
    let across = m * (0.5 * r * r + l * l / 12.0);
    MassProperties::new(
        Vec3::ZERO,
        m as f32,
        Vec3::new(axial as f32, across as f32, across as f32),
    )
}

impl Pipeline {
    /// Builds the chain, unhitched and at rest, straight from its front end at `front_m`
    /// (world, m) along the world direction `trailing` (from the front back along the pipe);
    /// spherical impulse joints join the segments.
    pub fn build(
        spec: PipelineSpec,
        numerics: PipelineNumerics,
        bodies: &mut RigidBodySet,
        joints: &mut ImpulseJointSet,
        front_m: DVec3,
        trailing: DVec3,
    ) -> Result<Self, PipelineError> {
        spec.validate()?;
        let dir = trailing.normalize_or(DVec3::NEG_X);
        // Local +x of every segment points toward the hitch, so its front end is at +L/2.
        let rotation = DQuat::from_rotation_arc(DVec3::X, -dir).as_quat();
        let (l, r, m) = (
            spec.segment_length_m,
            0.5 * spec.outer_diameter_m,
            spec.segment_mass_kg(),
        );
        let half = Vec3::new(0.5 * l as f32, 0.0, 0.0);
        let mut segments: Vec<RigidBodyHandle> = Vec::with_capacity(spec.segments);
        for k in 0..spec.segments {
            let centre = front_m + dir * ((k as f64 + 0.5) * l);
            let body = RigidBodyBuilder::dynamic()
                .pose(Pose::from_parts(v32(centre), rotation))
                .additional_mass_properties(segment_mass_properties(m, r, l))
                .can_sleep(false);
            let handle = bodies.insert(body);
            if let Some(&previous) = segments.last() {
                let joint = SphericalJointBuilder::new()
                    .local_anchor1(-half)
                    .local_anchor2(half);
                joints.insert(previous, handle, joint, true);
            }
            segments.push(handle);
        }
        let station_mass = 0.5 * m;
        let wc = std::f64::consts::TAU * numerics.contact_frequency_hz;
        let wh = std::f64::consts::TAU * numerics.hitch_frequency_hz;
        Ok(Self {
            spec,
            segments,
            hitch: None,
            contact: (
                station_mass * wc * wc,
                2.0 * numerics.contact_damping_ratio * station_mass * wc,
            ),
            hitch_spring: (m * wh * wh, 2.0 * numerics.hitch_damping_ratio * m * wh),
            friction_speed_m_s: numerics.friction_speed_m_s,
            heave_damping_ratio: numerics.heave_damping_ratio,
            loads: PipelineLoads::default(),
        })
    }

    /// Builds the chain, unhitched and at rest, laid back from its front end at `front_m`
    /// (world, m) along the horizontal direction `trailing` with every segment's back end on
    /// the resting height `rest(x, y)` of the pipe's axis, m (on a beach: ground + radius on
    /// land, the water level afloat), so a pipe trailing down a beach into the sea starts
    /// lying on it instead of hanging straight in the air. Each back end solves
    /// z = rest(x, y) on a circle of the segment's length about its front end (fixed-point
    /// iteration on the segment's inclination, slopes under 45°); the chain is straight
    /// where `rest` is level.
    pub fn build_laid(
        spec: PipelineSpec,
        numerics: PipelineNumerics,
        bodies: &mut RigidBodySet,
        joints: &mut ImpulseJointSet,
        front_m: DVec3,
        trailing: DVec3,
        rest: &dyn Fn(f64, f64) -> f64,
    ) -> Result<Self, PipelineError> {
        spec.validate()?;
        let h = DVec3::new(trailing.x, trailing.y, 0.0).normalize_or(DVec3::NEG_X);
        let l = spec.segment_length_m;
        let mut ends = vec![front_m];
        for _ in 0..spec.segments {
            let f = *ends.last().expect("starts with the front");
            let mut sin = 0.0_f64;
            for _ in 0..8 {
                let back = f + h * (l * (1.0 - sin * sin).sqrt());
                sin = ((rest(back.x, back.y) - f.z) / l).clamp(-0.7, 0.7);
            }
            ends.push(f + h * (l * (1.0 - sin * sin).sqrt()) + DVec3::Z * (l * sin));
        }
        let mut pipe = Self::build(spec, numerics, bodies, joints, front_m, h)?;
        for (k, &handle) in pipe.segments.iter().enumerate() {
            let (a, b) = (ends[k], ends[k + 1]);
            let rotation = DQuat::from_rotation_arc(DVec3::X, (a - b).normalize()).as_quat();
            bodies[handle].set_position(Pose::from_parts(v32(0.5 * (a + b)), rotation), true);
        }
        pipe.loads = PipelineLoads::default();
        Ok(pipe)
    }

    /// Hitches the front end to `body` at `point_m` (m, in the body's frame). The spring has
    /// zero rest length, so build the chain with its front end at that point.
    pub fn hitch(&mut self, body: RigidBodyHandle, point_m: [f64; 3]) {
        self.hitch = Some((body, DVec3::from(point_m)));
    }

    /// The front end of the first segment, world frame, m.
    pub fn front_end(&self, bodies: &RigidBodySet) -> DVec3 {
        let (t, q) = pose64(&bodies[self.segments[0]]);
        t + q * DVec3::new(0.5 * self.spec.segment_length_m, 0.0, 0.0)
    }

    /// The specification.
    pub fn spec(&self) -> &PipelineSpec {
        &self.spec
    }

    /// The segments' bodies, from the hitch back.
    pub fn segments(&self) -> &[RigidBodyHandle] {
        &self.segments
    }

    /// The last step's loads.
    pub fn loads(&self) -> &PipelineLoads {
        &self.loads
    }

    /// Sets this step's forces: clears and sets every segment's forces (the pipeline owns its
    /// segments), and adds the hitch reaction to the towing body (whose owner resets it).
    /// `water` may be `None` where there is none; `ground(x, y)` is the ground height, m.
    pub fn apply_forces(
        &mut self,
        bodies: &mut RigidBodySet,
        water: Option<&Water>,
        ground: &dyn Fn(f64, f64) -> f64,
    ) -> &PipelineLoads {
        let (l, r) = (self.spec.segment_length_m, 0.5 * self.spec.outer_diameter_m);
        let half_l = 0.5 * l;
        let mut loads = PipelineLoads::default();
        for &h in &self.segments {
            let rb = &mut bodies[h];
            rb.reset_forces(true);
            rb.reset_torques(true);
            let (t, q) = pose64(rb);
            let axis = q * DVec3::X;
            for s in [-0.25 * l, 0.25 * l] {
                let p = t + axis * s;
                let v = rb.velocity_at_point(v32(p)).as_dvec3();
                let mut f = DVec3::ZERO;
                if let Some(w) = water {
                    f += self.water_force(w, p, v, axis, half_l, r, &mut loads);
                }
                f += self.ground_force(ground, p, v, r, &mut loads);
                rb.add_force_at_point(v32(f), v32(p), true);
            }
        }
        if let Some((body, point)) = self.hitch {
            self.hitch_force(bodies, body, point, &mut loads);
        }
        self.loads = loads;
        &self.loads
    }

    /// Buoyancy and drag on a station of length `len` at axis point `p` moving at `v`.
    ///
    /// Buoyancy is ρ·g·A(h)·len with A the circular-segment area below the surface, acting
    /// at the axis point (the centre of buoyancy's offset from the axis gives no moment about
    /// a round section). Drag splits the velocity into cross-flow and axial parts (the
    /// independence principle, Hoerner 1965, ch. 3): ½ρ·C_n·D·len·|u_n|·u_n and
    /// ½ρ·C_f·πD·len·|u_a|·u_a, each scaled by the wetted fraction A/(πr²). Heave is damped
    /// by c = 2ζ·√(k·m) on the vertical velocity, with the waterplane stiffness k = ρ·g·b·len
    /// (b the waterline chord 2√(h(2r − h))) and the station's mass m: quadratic drag alone
    /// leaves small heave oscillations ringing for minutes.
    #[allow(clippy::too_many_arguments)]
    fn water_force(
        &self,
        water: &Water,
        p: DVec3,
        v: DVec3,
        axis: DVec3,
        len: f64,
        r: f64,
        loads: &mut PipelineLoads,
    ) -> DVec3 {
        let h = water.level_m - (p.z - r);
        let area = circular_segment_area(r, h);
        if area <= 0.0 {
            return DVec3::ZERO;
        }
        let wet = area / (std::f64::consts::PI * r * r);
        let buoyancy = water.specific_weight() * area * len;
        loads.buoyancy_n += buoyancy;
        let ua = v.dot(axis);
        let un = v - axis * ua;
        let rho_half = 0.5 * water.density_kg_m3 * wet;
        let d = 2.0 * r;
        let normal = rho_half * self.spec.normal_drag * d * len * un.length();
        let axial = rho_half * self.spec.axial_drag * std::f64::consts::PI * d * len * ua.abs();
        let chord = 2.0 * (h * (2.0 * r - h)).max(0.0).sqrt();
        let stiffness = water.specific_weight() * chord * len;
        let heave =
            2.0 * self.heave_damping_ratio * (stiffness * self.spec.mass_per_m_kg_m * len).sqrt();
        DVec3::Z * (buoyancy - heave * v.z) - un * normal - axis * (ua * axial)
    }

    /// Penalty ground contact and Coulomb friction on a station at axis point `p` moving at `v`.
    ///
    /// The section's penetration into `ground` along the ground normal (from the height
    /// gradient by central differences over ±r/2), loads a spring–damper; the
    /// normal force N therefore settles at the station's apparent weight. Friction is μ·N
    /// against the tangential velocity, regularised as v/√(v² + v₀²) so it is smooth at rest.
    fn ground_force(
        &self,
        ground: &dyn Fn(f64, f64) -> f64,
        p: DVec3,
        v: DVec3,
        r: f64,
        loads: &mut PipelineLoads,
    ) -> DVec3 {
        let z = ground(p.x, p.y);
        // No contact possible above 2r (the section touches at r/cos θ, and slopes are under 60°).
        if p.z - z > 2.0 * r {
            return DVec3::ZERO;
        }
        let e = 0.5 * r;
        let gx = (ground(p.x + e, p.y) - ground(p.x - e, p.y)) / (2.0 * e);
        let gy = (ground(p.x, p.y + e) - ground(p.x, p.y - e)) / (2.0 * e);
        let n = DVec3::new(-gx, -gy, 1.0).normalize();
        // Axis-to-ground distance along the normal is (p.z − z)·n_z for a locally plane ground.
        let depth = r - (p.z - z) * n.z;
        if depth <= 0.0 {
            return DVec3::ZERO;
        }
        let (k, c) = self.contact;
        let vn = v.dot(n);
        let normal = (k * depth - c * vn).max(0.0);
        loads.ground_normal_n += normal;
        let vt = v - n * vn;
        let v0 = self.friction_speed_m_s;
        let friction = -vt * (self.spec.friction * normal / (vt.length_squared() + v0 * v0).sqrt());
        n * normal + friction
    }

    /// The hitch spring–damper between the towing body's hitch point and the front end of
    /// the first segment (rest length zero): F = k·Δx + c·Δv on the pipe, −F on the body.
    fn hitch_force(
        &self,
        bodies: &mut RigidBodySet,
        body: RigidBodyHandle,
        point: DVec3,
        loads: &mut PipelineLoads,
    ) {
        let (k, c) = self.hitch_spring;
        let (t, q) = pose64(&bodies[body]);
        let hitch = t + q * point;
        let v_hitch = bodies[body].velocity_at_point(v32(hitch)).as_dvec3();
        let end = self.front_end(bodies);
        let front = &mut bodies[self.segments[0]];
        let fq = pose64(front).1;
        let v_end = front.velocity_at_point(v32(end)).as_dvec3();
        let stretch = hitch - end;
        let force = k * stretch + c * (v_hitch - v_end);
        front.add_force_at_point(v32(force), v32(end), true);
        bodies[body].add_force_at_point(v32(-force), v32(hitch), true);
        loads.hitch_force_n = force;
        // Along the line to the hitch, or along the pipe's axis while the spring is unstretched.
        let line = stretch.try_normalize().unwrap_or(fq * DVec3::X);
        loads.hitch_tension_n = force.dot(line);
    }
}
