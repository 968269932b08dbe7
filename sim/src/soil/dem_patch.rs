//! A moving DEM sand patch (`terrain::dem::rigs::patch`) as a track's soil model: the
//! module's ground run is the patch's belt, the rest of the vehicle unchanged.
//!
//! Each vehicle step the patch gets the belt's imposed motion from the module's state and
//! returns the sand's mean load over the step, which rapier applies to the module; its
//! tractive part loads the belt motor. A patch that cannot step (a `ParamError`) is an error,
//! never a zero load.

use glam::{Mat3, Vec3};
use terrain::dem::rigs::belt::BeltSpec;
use terrain::dem::rigs::patch::{BeltState, DemPatch, LaneSize, PatchSpec};
use terrain::dem::{Rot3, V3};
use terrain::heightfield::Heightfield;
use terrain::{ParamError, TrackGeometry};
use vehicle_models::Track;

use super::{SoilError, SoilModel, TrackLoad, TrackState};
use crate::error::SimError;

/// Largest angle between the world's gravity and −z the patch runs under, rad (f32 rounding of
/// a vertical gravity is far below it): its sand falls along −z, so under a slope modelled by
/// tilted gravity (the grade-climb rig) it would be level sand under a tilted vehicle.
const GRAVITY_TILT_LIMIT_RAD: f64 = 1e-6;

fn v3(a: [f64; 3]) -> V3 {
    V3::new(a[0], a[1], a[2])
}

/// [`SoilModel`] on a [`DemPatch`]: the module's ground run as the patch's belt.
#[derive(Debug, Clone)]
pub struct DemPatchSoil {
    /// The patch.
    pub patch: DemPatch,
    /// The last load's DEM sub-step count (0 before the first step).
    pub substeps: usize,
    /// Particles held still over the last step (see `PatchSpec::free_m`).
    pub held: usize,
}

impl DemPatchSoil {
    /// The model's name in messages ([`SoilModel::name`]).
    const NAME: &'static str = "DEM patch";

    /// A patch of `scale` × 3 mm particles (Table 1 sand) under a track of `geometry` whose
    /// belt wraps idlers of `idler_radius_m`, m (the sidecar's sprocket radius), and whose
    /// ground-run centre starts at `centre_m`, m (world, heading +x), its sand packed from
    /// fill seed `seed`, in a lane of `lane`'s size.
    pub fn new(
        geometry: &TrackGeometry,
        idler_radius_m: f64,
        scale: f64,
        seed: u64,
        lane: LaneSize,
        centre_m: [f64; 3],
    ) -> Result<Self, ParamError> {
        let belt = belt_of(geometry);
        let spec = PatchSpec {
            idler_radius_m,
            seed,
            ..PatchSpec::for_belt(&belt, scale, lane)?
        };
        Ok(Self {
            patch: DemPatch::new(&spec, belt, v3(centre_m))?,
            substeps: 0,
            held: 0,
        })
    }
}

/// The belt of a track: its contact length and width, its grousers (the grouser base d as
/// their thickness), and a 50 mm plate.
fn belt_of(g: &TrackGeometry) -> BeltSpec {
    BeltSpec {
        length_m: g.length_m,
        width_m: g.width_m,
        grouser_height_m: g.grouser.height_m,
        grouser_spacing_m: g.grouser.spacing_m.min(g.length_m),
        grouser_thickness_m: g.grouser.base_m.clamp(1e-3, g.grouser.spacing_m),
        v_angle_rad: g.grouser.v_angle_rad.min(80f64.to_radians()),
        plate_thickness_m: 0.05,
    }
}

/// The module's rotation as the patch's rows (the module's axes are the matrix columns).
fn rotation_of(m: Mat3) -> Rot3 {
    let col = |c: Vec3| V3::new(f64::from(c.x), f64::from(c.y), f64::from(c.z));
    let (cx, cy, cz) = (col(m.x_axis), col(m.y_axis), col(m.z_axis));
    Rot3 {
        rows: [
            V3::new(cx.x, cy.x, cz.x),
            V3::new(cx.y, cy.y, cz.y),
            V3::new(cx.z, cy.z, cz.z),
        ],
    }
}

impl SoilModel for DemPatchSoil {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    /// The patch's sand has its own ground: `bed` is left alone. Gravity tilted from −z (a
    /// slope under tilted gravity) is an error: the sand would not be on that slope.
    fn step(
        &mut self,
        state: &TrackState,
        _bed: &mut Heightfield,
        dt_s: f64,
    ) -> Result<TrackLoad, SoilError> {
        let [gx, gy, gz] = state.gravity_m_s2;
        let tilt = gx.hypot(gy).atan2(-gz);
        if tilt > GRAVITY_TILT_LIMIT_RAD {
            return Err(SoilError(format!(
                "its sand falls along −z, but gravity is tilted {:.2}° from it (a slope \
                 modelled by tilted gravity, as on the grade-climb rig): a patch is level sand \
                 under vertical gravity",
                tilt.to_degrees()
            )));
        }
        let centre = v3(state.ground_run_centre());
        let com = v3(state.com_m);
        let w = v3(state.angular_velocity_rad_s);
        let belt = BeltState {
            centre,
            rotation: rotation_of(Mat3::from_quat(state.rotation())),
            velocity: v3(state.velocity_m_s) + w.cross(centre - com),
            angular_velocity: w,
            belt_speed_m_s: state.belt_speed_m_s,
        };
        let load = self.patch.step(&belt, dt_s)?;
        self.substeps = load.substeps;
        self.held = load.held;
        let f = v3(load.force_n);
        let torque = v3(load.torque_nm) + (centre - com).cross(f);
        Ok(TrackLoad {
            force_n: load.force_n,
            torque_nm: torque.to_array(),
            tractive_n: load.tractive_n,
            belt_force_n: load.tractive_n,
            normal_n: load.normal_n,
            sinkage_m: load.sinkage_m,
        })
    }

    fn particles(&self) -> Option<terrain::dem::ParticleSnapshot> {
        Some(self.patch.world().snapshot())
    }
}

/// A DEM patch under one track (mission files' `[drawbar_pull.dem_patch]`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DemPatchOptions {
    /// The patched track: `"fl"` (default), `"fr"`, `"rl"` or `"rr"` (or its vehicle-order
    /// index 0–3).
    #[serde(default = "default_track")]
    pub track: Track,
    /// Particle radius over Table 1's 3 mm (coarse graining), ≥ 1.
    #[serde(default = "default_scale")]
    pub scale: f64,
    /// Seed of the patch's fill (its packing), any non-negative integer: runs that differ only
    /// in it measure the packing's scatter.
    #[serde(default = "default_seed", deserialize_with = "deserialize_seed")]
    pub seed: u64,
    /// Sand depth of the lane, m (8 particle diameters ..= 3 m; default 0.4 m, or 8
    /// diameters if more).
    #[serde(default)]
    pub depth_m: Option<f64>,
    /// Gap between each belt edge and its lane wall, m (2 particle diameters ..= 3 m;
    /// default 0.2 m, or 6 diameters if more).
    #[serde(default)]
    pub wall_gap_m: Option<f64>,
    /// Sand kept free ahead of the belt's front and behind its rear (its idlers' far points),
    /// m (2 particle diameters ..= 100 m; default 0.2 m, or 4 diameters if more); the sand
    /// beyond is held still.
    #[serde(default)]
    pub free_m: Option<f64>,
}

impl DemPatchOptions {
    /// The patch these options put under their track, whose belt has `geometry` and wraps
    /// idlers of `idler_radius_m`, m, and whose ground-run centre starts at `centre_m`, m (`Setup::ground_run_start` on a rig,
    /// `Sim::track_state` elsewhere); a patch that cannot be set up is an error naming the
    /// track and the model.
    pub fn model(
        &self,
        geometry: &TrackGeometry,
        idler_radius_m: f64,
        centre_m: [f64; 3],
    ) -> Result<DemPatchSoil, SimError> {
        DemPatchSoil::new(
            geometry,
            idler_radius_m,
            self.scale,
            self.seed,
            self.lane(),
            centre_m,
        )
        .map_err(|e| SimError::Soil {
            time_s: 0.0,
            track: self.track,
            model: DemPatchSoil::NAME,
            reason: e.to_string(),
        })
    }

    /// The lane size these options set.
    pub fn lane(&self) -> LaneSize {
        LaneSize {
            depth_m: self.depth_m,
            wall_gap_m: self.wall_gap_m,
            free_m: self.free_m,
        }
    }
}

fn default_track() -> Track {
    Track::Fl
}

fn default_scale() -> f64 {
    5.0
}

/// A patch's fill seed when its mission file gives none.
pub fn default_seed() -> u64 {
    terrain::dem::rigs::patch::DEFAULT_PATCH_SEED
}

/// Reads a patch's fill seed: a TOML integer (at most `i64::MAX`) that is not negative; any
/// other value is an error saying what is allowed.
pub fn deserialize_seed<'de, D: serde::Deserializer<'de>>(d: D) -> Result<u64, D::Error> {
    struct Seed;
    impl serde::de::Visitor<'_> for Seed {
        type Value = u64;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            write!(f, "a seed: an integer 0 ..= {}", i64::MAX)
        }
        fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<u64, E> {
            Ok(v)
        }
        fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<u64, E> {
            u64::try_from(v).map_err(|_| E::invalid_value(serde::de::Unexpected::Signed(v), &self))
        }
    }
    d.deserialize_u64(Seed)
}
