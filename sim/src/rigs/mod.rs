//! The test rigs the missions are made of, one a file, each running on any soil model (the
//! rig takes each track's model, [`TrackSoils`], as Chrono::Vehicle's test rigs take a terrain):
//! one steady drawbar-pull point ([`drawbar`]), one steady climb of a ramp ([`climb`]), and
//! the drawbar point with one track on a DEM patch compared with its analytic side partner
//! ([`patched_drawbar`]). [`Setup`] is what every rig starts from.

pub mod climb;
pub mod drawbar;
pub mod patched_drawbar;
mod window;

pub use climb::{ClimbPoint, climb_point};
pub use drawbar::{DrawbarPoint, drawbar_point};
pub use patched_drawbar::{PatchedDrawbarPoint, drawbar_point_with};
pub use window::{LoadSteadiness, STEADY_CV_LIMIT, TrackMeans};

use terrain::heightfield::Heightfield;
use terrain::{ParamError, Soil, TrackGeometry};
use vehicle_models::{TRACKS, Track, Vehicle};

use crate::config::SimConfig;
use crate::error::SimError;
use crate::soil::{TrackSoils, station};
use crate::world::Sim;

/// Soil-bed cell size along x, m: smaller than a station, so no cell is shared by two
/// stations of a track; across (y) the ruts need less detail.
const CELL_X_M: f64 = 0.02;
/// Soil-bed cell size along y, m (a third of the narrowest track).
const CELL_Y_M: f64 = 0.1;
/// Gravity ramp and hold of the initial settling, s.
const SETTLE_RAMP_S: f64 = 0.5;
const SETTLE_HOLD_S: f64 = 0.25;
/// Height of the rigs' flat bed surface, m.
const SURFACE_Z_M: f64 = 0.0;
/// Bed half-width, m.
const BED_HALF_WIDTH_M: f64 = 3.0;

/// A vehicle, its track geometry, the soil and the numerics: everything a run needs.
#[derive(Debug, Clone)]
pub struct Setup {
    /// The vehicle.
    pub vehicle: Vehicle,
    /// Track geometry of every track (sidecar plus the calibration's grouser base).
    pub geometry: TrackGeometry,
    /// The soil of the whole bed.
    pub soil: Soil,
    /// Numerical settings.
    pub config: SimConfig,
}

impl Setup {
    /// A setup whose grouser base falls back to `grouser_base_m`, m, when the sidecar has none.
    pub fn new(
        vehicle: Vehicle,
        soil: Soil,
        grouser_base_m: f64,
        config: SimConfig,
    ) -> Result<Self, ParamError> {
        let geometry = vehicle.sidecar.geometry(grouser_base_m)?;
        Ok(Self {
            vehicle,
            geometry,
            soil,
            config,
        })
    }

    /// Per-track weight W = vehicle weight / 4, N.
    pub fn track_weight_n(&self) -> f64 {
        self.vehicle.mass_kg() * terrain::GRAVITY / TRACKS as f64
    }

    /// A fresh flat bed long enough for `length_m` of travel, m.
    pub fn bed(&self, length_m: f64) -> Heightfield {
        let nx = ((length_m + 10.0) / CELL_X_M).ceil() as usize;
        let ny = (2.0 * BED_HALF_WIDTH_M / CELL_Y_M) as usize;
        Heightfield::new(
            [-5.0, -BED_HALF_WIDTH_M],
            [CELL_X_M, CELL_Y_M],
            nx,
            ny,
            SURFACE_Z_M,
            self.soil.clone(),
        )
    }

    /// The largest distance of the rigs' bodies from the world origin, m
    /// ([`station::bodies_height_m`] on the rigs' flat bed), which sets the contact's f32 floor.
    pub fn bodies_height_m(&self) -> f64 {
        station::bodies_height_m(SURFACE_Z_M.abs(), &self.vehicle)
    }

    /// Where the rigs' vehicle ([`Setup::sim_on`]: hull origin over the origin, on the flat
    /// bed's surface z = 0) starts with `track`'s ground-run centre, m: under its pivot, on
    /// the surface (where a soil model with its own soil, a DEM patch, is laid).
    pub fn ground_run_start(&self, track: Track) -> [f64; 3] {
        let pivot = self.vehicle.tracks[track].pivot_m;
        [pivot[0], pivot[1], 0.0]
    }

    /// The vehicle settled at rest at the origin on a fresh bed for `length_m` of travel,
    /// slope `slope_rad` (see [`Sim::settle`]), every track on the analytic station bed.
    pub fn sim(&self, length_m: f64, slope_rad: f64) -> Result<Sim, SimError> {
        self.sim_on(TrackSoils::analytic(), length_m, slope_rad)
    }

    /// [`Setup::sim`] with each track on its model in `soils`.
    pub fn sim_on(
        &self,
        soils: TrackSoils,
        length_m: f64,
        slope_rad: f64,
    ) -> Result<Sim, SimError> {
        let mut sim = Sim::new(
            &self.vehicle,
            self.geometry,
            self.bed(length_m),
            slope_rad,
            [0.0, 0.0],
            self.config,
        )
        .with_soils(soils);
        sim.settle(SETTLE_RAMP_S, SETTLE_HOLD_S)?;
        Ok(sim)
    }
}
