//! Particle state, structure-of-arrays, SI units.

use super::vec3::V3;

/// All spheres of a world, one material; index i is the same particle in every array.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Particles {
    /// Centre positions, m.
    pub pos: Vec<V3>,
    /// Velocities, m/s.
    pub vel: Vec<V3>,
    /// Angular velocities, rad/s.
    pub omega: Vec<V3>,
    /// Radii, m.
    pub radius: Vec<f64>,
    /// Masses, kg.
    pub mass: Vec<f64>,
    /// Moments of inertia 2/5·m·R², kg·m².
    pub inertia: Vec<f64>,
    /// Force of the last evaluation, N.
    pub force: Vec<V3>,
    /// Torque of the last evaluation (without the constant-torque rolling resistance), N·m.
    pub torque: Vec<V3>,
    /// Constant-torque rolling resistance of the last evaluation: the largest torque against
    /// the spin that the contacts can exert, Σ μr·Fn·R, N·m (see `verlet::spin_kick`).
    pub rolling_cap: Vec<f64>,
    /// Held still: not moved by the integrator, and its pairs with other held particles not
    /// evaluated (see `DemWorld::hold`).
    pub held: Vec<bool>,
}

impl Particles {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// Appends a solid sphere of `radius` m and solid density `density` kg/m³ at rest.
    pub fn push(&mut self, pos: V3, vel: V3, radius: f64, density: f64) {
        let mass = density * 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3);
        self.pos.push(pos);
        self.vel.push(vel);
        self.omega.push(V3::ZERO);
        self.radius.push(radius);
        self.mass.push(mass);
        self.inertia.push(0.4 * mass * radius * radius);
        self.force.push(V3::ZERO);
        self.torque.push(V3::ZERO);
        self.rolling_cap.push(0.0);
        self.held.push(false);
    }

    /// Keeps the particles whose `keep[i]` is true, in order.
    pub fn retain(&mut self, keep: &[bool]) {
        fn filter<T: Copy>(v: &mut Vec<T>, keep: &[bool]) {
            let mut k = keep.iter();
            v.retain(|_| *k.next().unwrap_or(&false));
        }
        filter(&mut self.pos, keep);
        filter(&mut self.vel, keep);
        filter(&mut self.omega, keep);
        filter(&mut self.radius, keep);
        filter(&mut self.mass, keep);
        filter(&mut self.inertia, keep);
        filter(&mut self.force, keep);
        filter(&mut self.torque, keep);
        filter(&mut self.rolling_cap, keep);
        filter(&mut self.held, keep);
    }

    /// Largest radius, m (0 when empty).
    pub fn max_radius(&self) -> f64 {
        self.radius.iter().fold(0.0, |a, &b| a.max(b))
    }
}
