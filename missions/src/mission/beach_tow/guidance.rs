//! The beach tow's controllers: line-of-sight path following and skid-steer mixing.
//!
//! Guidance is line-of-sight path following (Fossen, *Handbook of Marine Craft Hydrodynamics
//! and Motion Control*, 2011, §10.3.2): on the leg from waypoint k to k + 1 with course χ_k
//! and cross-track error e (left of the leg +), the desired heading is χ_k − atan(e/Δ) for a
//! look-ahead distance Δ; the leg switches when the hull passes the perpendicular through its
//! end. Skid steering turns the heading error into a belt-speed difference (right minus left)
//! K·(ψ_d − ψ), limited to the cruise belt speed so no belt reverses; the motors' speed
//! controllers hold the belt speeds.

use sim::TrackCommand;
use vehicle_models::{Side, TRACKS, Track};

/// Wraps an angle to [−π, π), rad.
fn wrap(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    a - t * ((a + std::f64::consts::PI) / t).floor()
}

/// What the path follower asks for at one hull position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Guidance {
    /// Desired heading, rad.
    pub heading_rad: f64,
    /// Cross-track error, m (left of the leg +).
    pub cross_track_m: f64,
    /// The hull has passed the last waypoint.
    pub passed: bool,
}

/// Line-of-sight path following over a list of legs.
#[derive(Debug, Clone)]
pub struct PathFollower {
    points: Vec<[f64; 2]>,
    leg: usize,
    lookahead_m: f64,
}

impl PathFollower {
    /// The path from `start` through `waypoints`, m, with look-ahead `lookahead_m`, m.
    pub fn new(start: [f64; 2], waypoints: &[[f64; 2]], lookahead_m: f64) -> Self {
        let mut points = vec![start];
        points.extend_from_slice(waypoints);
        Self {
            points,
            leg: 0,
            lookahead_m,
        }
    }

    /// The guidance at hull position `p`, m; moves on to the next leg when `p` has passed the
    /// current one's end.
    pub fn update(&mut self, p: [f64; 2]) -> Guidance {
        loop {
            let (a, b) = (self.points[self.leg], self.points[self.leg + 1]);
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let length = dx.hypot(dy);
            let (tx, ty) = (dx / length, dy / length);
            let along = (p[0] - a[0]) * tx + (p[1] - a[1]) * ty;
            let cross = -(p[0] - a[0]) * ty + (p[1] - a[1]) * tx;
            if along >= length {
                if self.leg + 2 < self.points.len() {
                    self.leg += 1;
                    continue;
                }
                return Guidance {
                    heading_rad: ty.atan2(tx),
                    cross_track_m: cross,
                    passed: true,
                };
            }
            return Guidance {
                heading_rad: ty.atan2(tx) - (cross / self.lookahead_m).atan(),
                cross_track_m: cross,
                passed: false,
            };
        }
    }
}

/// Skid-steer mixing: a cruise belt speed and a heading gain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SkidSteer {
    /// Belt speed on a straight course, m/s.
    pub belt_speed_m_s: f64,
    /// Belt-speed difference, right minus left, per radian of heading error, (m/s)/rad.
    pub heading_gain_m_s_rad: f64,
}

impl SkidSteer {
    /// Belt-speed commands turning the hull from `yaw_rad` toward `heading_rad`: to turn left
    /// (+) the right tracks run faster than the left.
    pub fn commands(&self, heading_rad: f64, yaw_rad: f64) -> [TrackCommand; TRACKS] {
        let u = self.belt_speed_m_s;
        let turn = (self.heading_gain_m_s_rad * wrap(heading_rad - yaw_rad)).clamp(-u, u);
        Track::ALL.map(|t| match t.side() {
            Side::Left => TrackCommand::Speed(u - 0.5 * turn),
            Side::Right => TrackCommand::Speed(u + 0.5 * turn),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_keeps_angles_in_the_half_open_circle() {
        let pi = std::f64::consts::PI;
        assert!((wrap(3.0 * pi) + pi).abs() < 1e-12);
        assert!((wrap(pi) + pi).abs() < 1e-12);
        assert!((wrap(-0.5 * pi) + 0.5 * pi).abs() < 1e-12);
        assert!((wrap(2.5 * pi) - 0.5 * pi).abs() < 1e-12);
    }

    #[test]
    fn a_hull_left_of_the_leg_is_steered_right_and_switches_legs_past_the_end() {
        let mut p = PathFollower::new([0.0, 0.0], &[[10.0, 0.0], [10.0, 10.0]], 2.0);
        let g = p.update([5.0, 2.0]);
        assert!((g.cross_track_m - 2.0).abs() < 1e-12);
        assert!((g.heading_rad + (1.0_f64).atan()).abs() < 1e-12);
        assert!(!g.passed);
        // Past the first leg's end: on the second leg (heading +y), 1 m right of it.
        let g = p.update([11.0, 5.0]);
        assert!((g.cross_track_m + 1.0).abs() < 1e-12);
        assert!(!g.passed);
        assert!(p.update([10.0, 10.5]).passed);
    }

    #[test]
    fn skid_steer_turns_left_with_faster_right_belts_and_never_reverses() {
        let steer = SkidSteer {
            belt_speed_m_s: 1.0,
            heading_gain_m_s_rad: 10.0,
        };
        let c = steer.commands(1.0, 0.0);
        for t in Track::ALL {
            let TrackCommand::Speed(v) = c[t] else {
                panic!("speed command expected")
            };
            let want = if t.side() == Side::Right { 1.5 } else { 0.5 };
            assert!((v - want).abs() < 1e-12, "{t:?}: {v}");
        }
    }
}
