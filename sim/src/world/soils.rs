//! The tracks' soil models: setting them, and the state each is given every step.

use rapier3d::prelude::PhysicsWorld;
use vehicle_models::Track;

use super::{Sim, TrackBody};
use crate::SimConfig;
use crate::scene::v64;
use crate::soil::station::StationSoil;
use crate::soil::{SoilModel, TrackSoils, TrackState};
use terrain::TrackGeometry;

impl TrackBody {
    /// The module's state in `world` for its soil model.
    pub(super) fn state(&self, world: &PhysicsWorld) -> TrackState {
        TrackState::of(
            &world.bodies[self.handle],
            self.motor.belt_speed(),
            &self.geometry,
            self.belt_depth,
            v64(world.gravity),
        )
    }
}

/// The analytic station model of a track of `geometry` carrying `track_weight_n`, N, under
/// `config` (what every track starts on).
pub(super) fn station_soil(
    geometry: TrackGeometry,
    config: &SimConfig,
    track_weight_n: f64,
) -> StationSoil {
    StationSoil::new(
        geometry,
        config.stations,
        config.contact,
        track_weight_n / terrain::GRAVITY,
    )
}

impl Sim {
    /// A fresh analytic station model for `track`, as the world lays it (for a model that
    /// wraps the analytic soil, such as `crate::soil::patch_stretch::PatchStretch`).
    pub fn station_soil(&self, track: Track) -> StationSoil {
        station_soil(
            self.tracks[track].geometry,
            &self.config,
            self.track_weight_n,
        )
    }

    /// Puts `track` on the soil model `model`: each step it gets the module's state and the
    /// shared bed, and its load goes to the module and the belt motor.
    pub fn with_soil_model(mut self, track: Track, model: Box<dyn SoilModel + Send>) -> Self {
        self.tracks[track].soil = model;
        self
    }

    /// Puts each track set in `soils` on its model ([`Sim::with_soil_model`]); the others
    /// keep theirs.
    pub fn with_soils(self, soils: TrackSoils) -> Self {
        Track::ALL.into_iter().zip(soils.into_models()).fold(
            self,
            |sim, (track, model)| match model {
                Some(m) => sim.with_soil_model(track, m),
                None => sim,
            },
        )
    }

    /// The state `track`'s soil model would be given now (where to lay a soil of its own, such
    /// as a DEM patch under its ground run: [`TrackState::ground_run_centre`]).
    pub fn track_state(&self, track: Track) -> TrackState {
        self.tracks[track].state(&self.world)
    }
}
