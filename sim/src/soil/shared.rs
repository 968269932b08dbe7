//! A soil model shared between the simulation and its owner, who reads it between steps (a
//! rig reading a patch's particle count after the run, a recorder drawing its particles).

use std::sync::{Arc, Mutex};

use terrain::heightfield::Heightfield;

use super::{SoilError, SoilModel, TrackLoad, TrackState};

/// A soil model shared between the simulation and its owner; cloning shares the same model.
/// Its contact stations are not drawn (they live behind the lock).
#[derive(Debug)]
pub struct SharedSoil<S>(Arc<Mutex<S>>);

// By hand: a share of any model is a clone, whether or not the model itself can be cloned.
impl<S> Clone for SharedSoil<S> {
    fn clone(&self) -> Self {
        Self(Arc::clone(&self.0))
    }
}

impl<S> SharedSoil<S> {
    /// Shares `soil`.
    pub fn new(soil: S) -> Self {
        Self(Arc::new(Mutex::new(soil)))
    }

    /// Calls `f` with the model (a poisoned lock is recovered: the model has no invariant a
    /// panic elsewhere could break).
    pub fn with<R>(&self, f: impl FnOnce(&mut S) -> R) -> R {
        let mut g = self
            .0
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        f(&mut g)
    }
}

impl<S: SoilModel> SoilModel for SharedSoil<S> {
    fn name(&self) -> &'static str {
        self.with(|s| s.name())
    }

    fn step(
        &mut self,
        state: &TrackState,
        bed: &mut Heightfield,
        dt_s: f64,
    ) -> Result<TrackLoad, SoilError> {
        self.with(|s| s.step(state, bed, dt_s))
    }

    fn surface_normal(&self) -> [f64; 3] {
        self.with(|s| s.surface_normal())
    }

    fn particles(&self) -> Option<terrain::dem::ParticleSnapshot> {
        self.with(|s| s.particles())
    }

    fn footprint(&self) -> Option<[[f64; 2]; 4]> {
        self.with(|s| s.footprint())
    }
}
