//! The frame a DEM patch's lane is laid in under a track on a mission's ground: the lane runs
//! along the track's heading in the local terrain tangent plane, laid when the track enters
//! the patch and bent with it as it turns (a straightened lane).
//!
//! Lane coordinates: x along the track's path (the distance its ground-run centre has moved
//! along its heading since entry), y the sideways drift since entry, z the height of the
//! ground run above the terrain measured along its normal, less that height at entry; the
//! lane's axes at each step are the terrain tangent frame T under the ground-run centre: x̂
//! the track's forward axis projected on the tangent plane, ẑ the terrain normal. The module's
//! pose, velocities and the sand's load are turned by T into and out of the lane each step.
//!
//! Assumptions, each measured on the beach tow (README, *The patch under the beach tow*):
//! - the lane turns with the track (the track's yaw relative to the lane stays zero): the
//!   track's yaw rate and sideways velocity are imposed on the belt in the lane, so the belt
//!   sweeps the sand as it would, but the sand laid earlier stays on a straight lane instead
//!   of an arc. The lane's rotation adds fictitious accelerations of 2ω·v and ω²·r to the
//!   sand, which the DEM leaves out: at the tow's yaw rates on the berm (|ω| 0.006 rad/s mean,
//!   0.052 at most) and the sand's speeds under the belt (≤ 1 m/s) they are at most 0.1 m/s²,
//!   1 % of g, and 0.012 m/s² on the mean;
//! - the lane is level: the DEM's gravity stays along the lane's −z, the terrain slope's
//!   along-slope share g·sin θ on the sand is left out. The lane refuses slopes steeper than
//!   [`LEVEL_LANE_SLOPE_LIMIT_DEG`] (sin 5° = 0.087); the berm is level.

use glam::{DMat3, DQuat, DVec3};
use terrain::heightfield::Heightfield;

use super::{SoilError, TrackState};

/// Steepest terrain slope under a level lane, degrees.
pub const LEVEL_LANE_SLOPE_LIMIT_DEG: f64 = 5.0;

fn d3(a: [f64; 3]) -> DVec3 {
    DVec3::from_array(a)
}

/// The terrain tangent frame under a ground run and the ground run's height above the
/// terrain along its normal, m.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Tangent {
    /// Lane-to-world rotation: columns x̂ (forward on the tangent plane), ŷ, ẑ (normal).
    basis: DMat3,
    /// Height of the ground-run centre above the terrain along the normal, m.
    height_m: f64,
}

impl Tangent {
    fn under(state: &TrackState, bed: &Heightfield) -> Self {
        let c = d3(state.ground_run_centre());
        let (h, [gx, gy]) = bed.surface(c.x, c.y);
        let n = DVec3::new(-gx, -gy, 1.0).normalize();
        let f = d3(state.forward());
        let x = (f - n * f.dot(n)).normalize_or(DVec3::X);
        let basis = DMat3::from_cols(x, n.cross(x), n);
        Self {
            basis,
            height_m: (c - DVec3::new(c.x, c.y, h)).dot(n),
        }
    }

    /// The slope of the tangent plane, degrees.
    fn slope_deg(&self) -> f64 {
        self.basis.z_axis.z.clamp(-1.0, 1.0).acos().to_degrees()
    }
}

/// A lane laid under a track at its entry onto a patch, and where the track is in it.
#[derive(Debug, Clone, PartialEq)]
pub struct LaneFrame {
    /// The ground run's height above the terrain at entry, m (negative: sunk).
    entry_height_m: f64,
    /// The ground-run centre in lane coordinates, m.
    centre_lane: DVec3,
    /// The ground-run centre in the world at the last step, m.
    centre_world: DVec3,
    /// The tangent frame of the last step.
    tangent: Tangent,
}

impl LaneFrame {
    /// The lane under the track in `state` on `bed`: its ground-run centre at the lane origin.
    pub fn at_entry(state: &TrackState, bed: &Heightfield) -> Self {
        let tangent = Tangent::under(state, bed);
        Self {
            entry_height_m: tangent.height_m,
            centre_lane: DVec3::ZERO,
            centre_world: d3(state.ground_run_centre()),
            tangent,
        }
    }

    /// `state` in lane coordinates (the ground run moved along the lane by its displacement
    /// since the last call, turned into the new tangent frame; gravity along the lane's −z at
    /// the world's magnitude), or an error where the terrain is too steep for a level lane.
    pub fn to_lane(
        &mut self,
        state: &TrackState,
        bed: &Heightfield,
    ) -> Result<TrackState, SoilError> {
        let tangent = Tangent::under(state, bed);
        let slope = tangent.slope_deg();
        if slope > LEVEL_LANE_SLOPE_LIMIT_DEG {
            return Err(SoilError(format!(
                "the terrain under the track slopes {slope:.1}°, steeper than the \
                 {LEVEL_LANE_SLOPE_LIMIT_DEG}° a level DEM lane stands for"
            )));
        }
        let c = d3(state.ground_run_centre());
        let t_inv = tangent.basis.transpose();
        let moved = t_inv * (c - self.centre_world);
        self.centre_lane = DVec3::new(
            self.centre_lane.x + moved.x,
            self.centre_lane.y + moved.y,
            tangent.height_m - self.entry_height_m,
        );
        self.centre_world = c;
        self.tangent = tangent;
        let to_lane = |p: [f64; 3]| (self.centre_lane + t_inv * (d3(p) - c)).to_array();
        let rotation = DQuat::from_mat3(&(t_inv * DMat3::from_quat(q64(state.rotation_xyzw))));
        Ok(TrackState {
            position_m: to_lane(state.position_m),
            rotation_xyzw: rotation.normalize().to_array(),
            com_m: to_lane(state.com_m),
            velocity_m_s: (t_inv * d3(state.velocity_m_s)).to_array(),
            angular_velocity_rad_s: (t_inv * d3(state.angular_velocity_rad_s)).to_array(),
            gravity_m_s2: [0.0, 0.0, -d3(state.gravity_m_s2).length()],
            ..*state
        })
    }

    /// A free vector (force, torque) from lane to world axes.
    pub fn vector_to_world(&self, v: [f64; 3]) -> [f64; 3] {
        (self.tangent.basis * d3(v)).to_array()
    }

    /// A lane point in the world, drawn straight along the track's present heading from
    /// its ground run (the lane's bend behind a turning track is not drawn), m.
    pub fn point_to_world(&self, p: [f64; 3]) -> [f64; 3] {
        (self.centre_world + self.tangent.basis * (d3(p) - self.centre_lane)).to_array()
    }

    /// The ground-run centre in lane coordinates, m.
    pub fn centre_lane(&self) -> [f64; 3] {
        self.centre_lane.to_array()
    }

    /// The ground run's height above the terrain at entry, m (negative: sunk).
    pub fn entry_height_m(&self) -> f64 {
        self.entry_height_m
    }

    /// The terrain slope under the track at the last step, degrees.
    pub fn slope_deg(&self) -> f64 {
        self.tangent.slope_deg()
    }

    /// The terrain normal under the track at the last step.
    pub fn normal(&self) -> [f64; 3] {
        self.tangent.basis.z_axis.to_array()
    }
}

/// A rotation from (x, y, z, w) f64 components.
fn q64([x, y, z, w]: [f64; 4]) -> DQuat {
    DQuat::from_xyzw(x, y, z, w)
}

#[cfg(test)]
mod tests {
    use super::*;
    use terrain::{Soil, TrackGeometry};

    fn state(position: [f64; 3], yaw: f64, velocity: [f64; 3]) -> TrackState {
        let q = DQuat::from_rotation_z(yaw);
        TrackState {
            position_m: position,
            rotation_xyzw: q.to_array(),
            com_m: position,
            velocity_m_s: velocity,
            angular_velocity_rad_s: [0.0, 0.0, 0.1],
            belt_speed_m_s: 1.0,
            belt_depth_m: 0.5,
            geometry: TrackGeometry::from_mm_deg(340.0, 870.0, 3.9, 50.0, 30.0, 5.0).unwrap(),
            gravity_m_s2: [0.0, 0.0, -9.81],
        }
    }

    fn sloped(slope: f64) -> Heightfield {
        let soil = Soil::resolve("dry-sand").unwrap();
        Heightfield::new([-5.0, -5.0], [0.1, 0.1], 100, 100, 0.0, soil)
            .with_surface(move |x, _| slope * x)
    }

    #[test]
    fn a_turned_track_on_level_ground_runs_along_the_lane() {
        let bed = sloped(0.0);
        let yaw: f64 = 0.6;
        let (c, s) = (yaw.cos(), yaw.sin());
        let s0 = state([0.0, 0.0, 0.45], yaw, [c, s, 0.0]);
        let mut lane = LaneFrame::at_entry(&s0, &bed);
        assert!((lane.entry_height_m() + 0.05).abs() < 1e-9);
        // 0.3 m along the heading, sunk 10 mm further.
        let s1 = state([0.3 * c, 0.3 * s, 0.44], yaw, [c, s, -0.01]);
        let l = lane.to_lane(&s1, &bed).unwrap();
        let centre = l.ground_run_centre();
        for (got, want) in centre.iter().zip([0.3, 0.0, -0.01]) {
            assert!((got - want).abs() < 1e-6, "{centre:?}");
        }
        let f = l.forward();
        assert!((f[0] - 1.0).abs() < 1e-6 && f[1].abs() < 1e-6, "{f:?}");
        assert!((l.velocity_m_s[0] - 1.0).abs() < 1e-6 && l.velocity_m_s[1].abs() < 1e-6);
        // The yaw rate stays the belt's, about the lane's vertical.
        assert!((l.angular_velocity_rad_s[2] - 0.1).abs() < 1e-9);
        // A lane force along x is a world force along the heading.
        let w = lane.vector_to_world([100.0, 0.0, 0.0]);
        assert!((w[0] - 100.0 * c).abs() < 1e-6 && (w[1] - 100.0 * s).abs() < 1e-6);
        let p = lane.point_to_world(centre);
        assert!(
            (p[0] - 0.3 * c).abs() < 1e-6 && (p[2] + 0.06).abs() < 1e-6,
            "{p:?}"
        );
    }

    #[test]
    fn the_lane_follows_a_slope_and_refuses_a_steep_one() {
        // A 3° slope: the height above the terrain along its normal is what the lane keeps.
        let k = 3f64.to_radians().tan();
        let bed = sloped(k);
        let s0 = state([0.0, 0.0, 0.45], 0.0, [1.0, 0.0, k]);
        let mut lane = LaneFrame::at_entry(&s0, &bed);
        let s1 = state([1.0, 0.0, 0.45 + k], 0.0, [1.0, 0.0, k]);
        let l = lane.to_lane(&s1, &bed).unwrap();
        let c = l.ground_run_centre();
        assert!(c[2].abs() < 1e-6, "height kept: {c:?}");
        assert!((c[0] - 1.0 / 3f64.to_radians().cos()).abs() < 1e-6, "{c:?}");
        assert!((lane.slope_deg() - 3.0).abs() < 0.05);
        let steep = sloped(6f64.to_radians().tan());
        let err = LaneFrame::at_entry(&s0, &steep)
            .to_lane(&s0, &steep)
            .unwrap_err();
        assert!(err.0.contains("slopes 6.0°"), "{err}");
    }
}
