//! One interface for the soil under a track, in the spirit of Chrono::Vehicle's terrain
//! interface (Serban et al. 2019, "Chrono::Vehicle: template-based ground vehicle modelling and
//! simulation", Int. J. Vehicle Performance 5(1)): the world hands each track's state to its
//! [`SoilModel`], which owns its soil state and returns the load or an error.
//!
//! Two models: the analytic station bed ([`station::StationSoil`], Bekker–Janosi on the shared
//! deformable bed, the default) and a moving DEM sand patch ([`dem_patch::DemPatchSoil`]);
//! [`patch_stretch::PatchStretch`] puts a track on a patch over a stretch of its route, laid
//! in a lane along its heading ([`lane::LaneFrame`]).
//! [`shared::SharedSoil`] lets the owner read a model between steps. A rig or mission picks each
//! track's model with [`TrackSoils`] (`crate::Sim::with_soils`).

pub mod dem_patch;
pub mod lane;
pub mod patch_stretch;
pub mod shared;
pub mod station;

use glam::{Mat3, Vec3};
use rapier3d::prelude::RigidBody;
use terrain::heightfield::Heightfield;
use terrain::{ParamError, TrackGeometry};
use vehicle_models::{TRACKS, Track};

use crate::scene::{StationForce, v64};

/// One track module's state at the start of a vehicle step, world frame, SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackState {
    /// Module origin, m.
    pub position_m: [f64; 3],
    /// Module orientation, unit quaternion (x, y, z, w).
    pub rotation_xyzw: [f64; 4],
    /// Module centre of mass, m.
    pub com_m: [f64; 3],
    /// Velocity of the centre of mass, m/s.
    pub velocity_m_s: [f64; 3],
    /// Angular velocity, rad/s.
    pub angular_velocity_rad_s: [f64; 3],
    /// Belt speed u (the ground run moves backward along the module at u), m/s.
    pub belt_speed_m_s: f64,
    /// Depth of the belt's ground run below the module origin, m.
    pub belt_depth_m: f64,
    /// Belt geometry (width, contact length, grousers).
    pub geometry: TrackGeometry,
    /// The world's gravity this step, m/s² (tilted on a slope modelled by tilted gravity,
    /// ramped while the vehicle settles).
    pub gravity_m_s2: [f64; 3],
}

impl TrackState {
    /// The state of module `rb` with its belt of `geometry` running at `belt_speed_m_s`, m/s,
    /// its ground run `belt_depth_m` m below the module origin, under `gravity_m_s2`, m/s².
    pub(crate) fn of(
        rb: &RigidBody,
        belt_speed_m_s: f64,
        geometry: &TrackGeometry,
        belt_depth_m: f32,
        gravity_m_s2: [f64; 3],
    ) -> Self {
        let p = rb.position();
        let q = p.rotation;
        Self {
            position_m: v64(p.translation),
            rotation_xyzw: [q.x, q.y, q.z, q.w].map(f64::from),
            com_m: v64(rb.center_of_mass()),
            velocity_m_s: v64(rb.linvel()),
            angular_velocity_rad_s: v64(rb.angvel()),
            belt_speed_m_s,
            belt_depth_m: f64::from(belt_depth_m),
            geometry: *geometry,
            gravity_m_s2,
        }
    }

    /// The module's forward axis, world frame.
    pub fn forward(&self) -> [f64; 3] {
        let m = self.matrix();
        [m.x_axis.x, m.x_axis.y, m.x_axis.z].map(f64::from)
    }

    /// The module's orientation as the f32 quaternion rapier holds (exact: the state's f64
    /// values were widened from it).
    pub(crate) fn rotation(&self) -> glam::Quat {
        let [x, y, z, w] = self.rotation_xyzw.map(|v| v as f32);
        glam::Quat::from_xyzw(x, y, z, w)
    }

    fn matrix(&self) -> Mat3 {
        Mat3::from_quat(self.rotation())
    }

    /// The middle of the ground run on the belt surface, m.
    pub fn ground_run_centre(&self) -> [f64; 3] {
        let m = self.matrix();
        let down = m * Vec3::new(0.0, 0.0, -(self.belt_depth_m as f32));
        [0, 1, 2].map(|k| self.position_m[k] + f64::from(down[k]))
    }
}

/// The soil's load on one track for one vehicle step, world frame, SI units.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrackLoad {
    /// Force on the module, N.
    pub force_n: [f64; 3],
    /// Torque about the module's centre of mass, N·m.
    pub torque_nm: [f64; 3],
    /// Net force along the module's forward axis, N: reported as the track's tractive force.
    pub tractive_n: f64,
    /// Force the belt carries along the track, N: the belt motor's load (on the analytic bed
    /// the shear thrust alone, its motion resistances acting on the module, not the belt).
    pub belt_force_n: f64,
    /// Normal load the soil carries, N.
    pub normal_n: f64,
    /// Sinkage of the belt below the undisturbed surface, m.
    pub sinkage_m: f64,
}

/// Why a soil model could not give a track's load, in the model's words.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct SoilError(pub String);

impl From<ParamError> for SoilError {
    fn from(e: ParamError) -> Self {
        Self(e.to_string())
    }
}

/// A soil model under one track: it owns its soil state and gives the soil's load each step.
pub trait SoilModel {
    /// What the model is, for messages ("analytic station bed", "DEM patch").
    fn name(&self) -> &'static str;

    /// Advances the soil over `dt_s` s with the track moving as `state` says and returns its
    /// mean load over the step, or why it cannot. `bed` is the world's deformable ground,
    /// shared by all tracks (the ruts one leaves another runs in); a model with soil of its
    /// own leaves it alone.
    fn step(
        &mut self,
        state: &TrackState,
        bed: &mut Heightfield,
        dt_s: f64,
    ) -> Result<TrackLoad, SoilError>;

    /// The contact stations' forces of the last step, for recorders (none by default).
    fn stations(&self) -> &[StationForce] {
        &[]
    }

    /// Unit normal of the soil surface under the track in the last step (+z by default): the
    /// axis along which the world checks the track for bouncing off the soil.
    fn surface_normal(&self) -> [f64; 3] {
        [0.0, 0.0, 1.0]
    }

    /// Particle positions (m), radii (m) and speeds (m/s) for recorders, if the model has any.
    fn particles(&self) -> Option<terrain::dem::ParticleSnapshot> {
        None
    }

    /// Corners (x, y) of the ground the model's particles stand for, world, m, if it has
    /// any: recorders cut it out of the terrain mesh so the particles show.
    fn footprint(&self) -> Option<[[f64; 2]; 4]> {
        None
    }
}

/// The soil model of each track for one run (index with a [`Track`]): the analytic station
/// bed for every track not set.
#[derive(Default)]
pub struct TrackSoils([Option<Box<dyn SoilModel + Send>>; TRACKS]);

impl TrackSoils {
    /// Every track on the analytic station bed.
    pub fn analytic() -> Self {
        Self::default()
    }

    /// Puts `track` on `model`.
    pub fn with(mut self, track: Track, model: Box<dyn SoilModel + Send>) -> Self {
        self.0[track] = Some(model);
        self
    }

    /// The models set, by track (`None`: the analytic station bed).
    pub(crate) fn into_models(self) -> [Option<Box<dyn SoilModel + Send>>; TRACKS] {
        self.0
    }
}
