//! The geometry of one instant, built for recorders only when one asks for it.
//!
//! [`crate::Observer::scene_due`] returns `None` by default, so a run without a recorder never
//! builds a scene: recording off costs one virtual call per step.

use glam::Vec3;
use terrain::heightfield::Heightfield;
use vehicle_models::TRACKS;

/// A world-frame vector in the f64 arrays that scenes and samples carry.
pub(crate) fn v64(v: Vec3) -> [f64; 3] {
    [f64::from(v.x), f64::from(v.y), f64::from(v.z)]
}

/// The f32 vector rapier takes for an f64 array (exact for arrays widened by [`v64`]).
pub(crate) fn v32(a: [f64; 3]) -> Vec3 {
    Vec3::new(a[0] as f32, a[1] as f32, a[2] as f32)
}

/// A rigid body's pose in the world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyPose {
    /// Position of the body frame's origin, m.
    pub translation_m: [f64; 3],
    /// Orientation as a unit quaternion (x, y, z, w).
    pub rotation_xyzw: [f64; 4],
}

/// One belt contact station's soil force.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StationForce {
    /// Where the force acts (the station on the belt's ground run), m.
    pub point_m: [f64; 3],
    /// The soil's force on the track there (normal + shear), N; zero when out of contact.
    pub force_n: [f64; 3],
}

/// One track module's state for drawing.
#[derive(Debug, Clone)]
pub struct TrackScene<'a> {
    /// Module body pose (origin at its pivot).
    pub pose: BodyPose,
    /// The belt's contact stations, rear to front (none on a soil model without stations).
    pub stations: &'a [StationForce],
}

/// The towed load: a pipeline's segments or the drawbar rig's carriage.
#[derive(Debug, Clone, PartialEq)]
pub enum Load {
    /// No load.
    None,
    /// A pipeline: segment poses (axis along each body's x) with their radius and length, m.
    Pipeline {
        /// Segment poses, front to back.
        segments: Vec<BodyPose>,
        /// Outer radius, m.
        radius_m: f64,
        /// Segment length, m.
        segment_length_m: f64,
    },
    /// The dynamometer carriage's hitch point, m.
    Rig {
        /// Hitch position, m.
        hitch_m: [f64; 3],
    },
}

/// Everything a recorder draws at one instant.
#[derive(Debug, Clone)]
pub struct Scene<'a> {
    /// Simulated time, s.
    pub time_s: f64,
    /// Hull pose (origin at the hull body frame).
    pub hull: BodyPose,
    /// The four track modules, in vehicle order (index with a `Track`).
    pub tracks: [TrackScene<'a>; TRACKS],
    /// The towed load.
    pub load: Load,
    /// The soil bed with its ruts.
    pub bed: &'a Heightfield,
    /// Still-water level, m (`None` without water).
    pub water_level_m: Option<f64>,
    /// Particles of the DEM soil under tracks that run on one (`crate::soil::SoilModel::particles`).
    pub particles: Vec<terrain::dem::ParticleSnapshot>,
    /// Ground the particles stand for, cut out of drawn terrain: each a quadrilateral's
    /// corners (x, y), m (`crate::soil::SoilModel::footprint`).
    pub cutouts: Vec<[[f64; 2]; 4]>,
}
