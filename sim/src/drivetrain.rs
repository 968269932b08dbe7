//! One motor per track: speed controller with torque and power limits, brake, efficiency.
//!
//! The sprocket speed ω is a state with a reflected drivetrain inertia J:
//! J·dω/dt = T − T_load, T_load = r·F_belt (the soil's longitudinal force on the belt).
//! The controller feeds the last load torque forward and adds J·(ω_cmd − ω)/τ, so unsaturated
//! the speed error decays with time constant τ whatever the load; at the torque (|T| ≤ T_max)
//! or power (|T·ω| ≤ P_max) limit the belt slows under load.

use vehicle_models::sidecar::Drivetrain;

/// Reflected inertia of motor, gearbox, sprocket and belt at the sprocket, kg·m² (assumed).
pub const REFLECTED_INERTIA_KG_M2: f64 = 20.0;
/// Speed-controller time constant τ, s.
pub const CONTROLLER_TIME_S: f64 = 0.05;

/// What a track is told to do.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TrackCommand {
    /// Hold the belt at this speed, m/s (+ forward).
    Speed(f64),
    /// Brake: the belt does not move.
    Hold,
}

/// One track's motor and its state.
#[derive(Debug, Clone)]
pub struct Motor {
    limits: Drivetrain,
    omega: f64,
    torque: f64,
}

impl Motor {
    /// A motor at rest.
    pub fn new(limits: Drivetrain) -> Self {
        Self {
            limits,
            omega: 0.0,
            torque: 0.0,
        }
    }

    /// Belt speed ω·r, m/s.
    pub fn belt_speed(&self) -> f64 {
        self.omega * self.limits.sprocket_radius_m
    }

    /// Sets the belt running at `speed_m_s`, m/s (a start in motion).
    pub fn set_belt_speed(&mut self, speed_m_s: f64) {
        self.omega = speed_m_s / self.limits.sprocket_radius_m;
    }

    /// Motor torque at the sprocket in the last step, N·m.
    pub fn torque(&self) -> f64 {
        self.torque
    }

    /// Electrical power drawn in the last step, W (mechanical power / efficiency when driving,
    /// × efficiency when regenerating).
    pub fn electrical_power(&self) -> f64 {
        let p = self.torque * self.omega;
        if p >= 0.0 {
            p / self.limits.efficiency
        } else {
            p * self.limits.efficiency
        }
    }

    /// Advances one step of `dt`, s, under `command` with the soil's forward force on the
    /// belt `belt_force_n`, N.
    pub fn step(&mut self, command: TrackCommand, belt_force_n: f64, dt: f64) {
        let r = self.limits.sprocket_radius_m;
        let load = belt_force_n * r;
        let target = match command {
            TrackCommand::Hold => {
                self.omega = 0.0;
                self.torque = load;
                return;
            }
            TrackCommand::Speed(v) => v / r,
        };
        let j = REFLECTED_INERTIA_KG_M2;
        let mut t = load + j * (target - self.omega) / CONTROLLER_TIME_S.max(dt);
        let t_max = self
            .limits
            .max_torque_nm
            .min(self.limits.max_power_w / self.omega.abs().max(1e-9));
        t = t.clamp(-t_max, t_max);
        self.torque = t;
        self.omega += dt * (t - load) / j;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits() -> Drivetrain {
        Drivetrain {
            sprocket_radius_m: 0.2,
            max_torque_nm: 1000.0,
            max_power_w: 2000.0,
            efficiency: 0.8,
        }
    }

    #[test]
    fn reaches_the_commanded_speed_under_load() {
        let mut m = Motor::new(limits());
        for _ in 0..400 {
            m.step(TrackCommand::Speed(0.5), 2000.0, 0.005);
        }
        assert!((m.belt_speed() - 0.5).abs() < 1e-6);
        assert!((m.torque() - 400.0).abs() < 1e-6);
        assert!((m.electrical_power() - 400.0 * 2.5 / 0.8).abs() < 1e-6);
    }

    #[test]
    fn power_limit_caps_speed() {
        let mut m = Motor::new(limits());
        // 4 kN on the belt: 800 N·m; 2 kW then allows ω = 2.5 rad/s, 0.5 m/s.
        for _ in 0..4000 {
            m.step(TrackCommand::Speed(2.0), 4000.0, 0.005);
        }
        assert!((m.belt_speed() - 0.5).abs() < 0.01, "{}", m.belt_speed());
    }
}
