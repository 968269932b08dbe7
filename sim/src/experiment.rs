//! The two experiments the missions are made of: one steady drawbar-pull point on the rig and
//! one steady climb of a ramp.

use terrain::heightfield::Heightfield;
use terrain::{ParamError, Soil, TrackGeometry};
use vehicle_models::{TRACKS, Vehicle};

use crate::config::SimConfig;
use crate::drivetrain::TrackCommand;
use crate::error::SimError;
use crate::observer::{Observer, Sample};
use crate::world::Sim;

/// Soil-bed cell size along x, m: smaller than a station, so no cell is shared by two
/// stations of a track; across (y) the ruts need less detail.
const CELL_X_M: f64 = 0.02;
/// Soil-bed cell size along y, m (a third of the narrowest track).
const CELL_Y_M: f64 = 0.1;
/// Gravity ramp and hold of the initial settling, s.
const SETTLE_RAMP_S: f64 = 0.5;
const SETTLE_HOLD_S: f64 = 0.25;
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
            0.0,
            self.soil.clone(),
        )
    }

    /// The vehicle settled at rest at the origin on a fresh bed for `length_m` of travel,
    /// slope `slope_rad` (see [`Sim::settle`]).
    pub fn sim(&self, length_m: f64, slope_rad: f64) -> Result<Sim, SimError> {
        let mut sim = Sim::new(
            &self.vehicle,
            self.geometry,
            self.bed(length_m),
            slope_rad,
            [0.0, 0.0],
            self.config,
        );
        sim.settle(SETTLE_RAMP_S, SETTLE_HOLD_S)?;
        Ok(sim)
    }
}

/// Steadiness of the four tracks' normal loads over a measurement window (Welford's running
/// mean and variance, so a nearly constant load keeps its digits).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LoadSteadiness {
    n: usize,
    mean: [f64; TRACKS],
    m2: [f64; TRACKS],
}

impl LoadSteadiness {
    /// Adds one sample's normal loads.
    pub fn add(&mut self, s: &Sample) {
        self.n += 1;
        let n = self.n as f64;
        for (k, t) in s.tracks.iter().enumerate() {
            let d = t.normal_n - self.mean[k];
            self.mean[k] += d / n;
            self.m2[k] += d * (t.normal_n - self.mean[k]);
        }
    }

    /// The largest over the tracks of the normal load's standard deviation over its mean
    /// (dimensionless; infinite when a track carried nothing on average, 0 before any sample).
    pub fn cv(&self) -> f64 {
        if self.n == 0 {
            return 0.0;
        }
        (0..TRACKS)
            .map(|k| {
                let sd = (self.m2[k] / self.n as f64).sqrt();
                if self.mean[k] > 0.0 {
                    sd / self.mean[k]
                } else {
                    f64::INFINITY
                }
            })
            .fold(0.0, f64::max)
    }
}

/// Largest normal-load variation ([`LoadSteadiness::cv`]) of a window taken as steady: a stable
/// run's loads vary by well under 1 % once settled, a ringing one by tens of per cent.
pub const STEADY_CV_LIMIT: f64 = 0.05;

/// Forwards samples and averages them over a window starting at `from_s`.
struct Window<'a> {
    inner: &'a mut dyn Observer,
    from_s: f64,
    n: usize,
    force_x: f64,
    speed_x: f64,
    belt_speed: f64,
    sinkage: f64,
    normal: f64,
    steadiness: LoadSteadiness,
}

impl Observer for Window<'_> {
    fn record(&mut self, s: &Sample) {
        self.inner.record(s);
        if s.time_s > self.from_s {
            self.n += 1;
            self.force_x += s.terrain_force_x_n;
            self.speed_x += s.velocity_m_s[0];
            self.belt_speed +=
                s.tracks.iter().map(|t| t.belt_speed_m_s).sum::<f64>() / TRACKS as f64;
            self.sinkage += s.tracks.iter().map(|t| t.sinkage_m).sum::<f64>() / TRACKS as f64;
            self.normal += s.tracks.iter().map(|t| t.normal_n).sum::<f64>() / TRACKS as f64;
            self.steadiness.add(s);
        }
    }

    fn scene_due(&self) -> Option<f64> {
        self.inner.scene_due()
    }

    fn record_scene(&mut self, scene: &crate::scene::Scene<'_>) {
        self.inner.record_scene(scene);
    }

    fn event(&mut self, time_s: f64, text: &str) {
        self.inner.event(time_s, text);
    }

    fn stop_requested(&self) -> Option<String> {
        self.inner.stop_requested()
    }
}

impl<'a> Window<'a> {
    fn new(inner: &'a mut dyn Observer, from_s: f64) -> Self {
        Self {
            inner,
            from_s,
            n: 0,
            force_x: 0.0,
            speed_x: 0.0,
            belt_speed: 0.0,
            sinkage: 0.0,
            normal: 0.0,
            steadiness: LoadSteadiness::default(),
        }
    }

    fn mean(&self, sum: f64) -> f64 {
        sum / self.n.max(1) as f64
    }
}

/// One steady point of the rig.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrawbarPoint {
    /// Imposed slip.
    pub slip: f64,
    /// Slip measured from the mean belt and hull speeds.
    pub measured_slip: f64,
    /// Drawbar pull per track (rig force / 4), N.
    pub drawbar_pull_n: f64,
    /// Mean belt sinkage, m.
    pub sinkage_m: f64,
    /// Mean normal load the soil carries per track, N.
    pub normal_n: f64,
    /// Steadiness of the window: [`LoadSteadiness::cv`] (dimensionless).
    pub normal_load_cv: f64,
}

/// Runs the rig at slip `slip` with the belts at `belt_speed`, m/s: settles for `settle_s`
/// and averages the drawbar pull over the next `measure_s`, s. At steady speed the rig's pull
/// equals the sum of the terrain forces along x, which is what is averaged.
pub fn drawbar_point(
    setup: &Setup,
    slip: f64,
    belt_speed: f64,
    settle_s: f64,
    measure_s: f64,
    observer: &mut dyn Observer,
) -> Result<DrawbarPoint, SimError> {
    let context = |e: SimError| e.during(&format!("drawbar-pull rig at slip {slip}"));
    let mut sim = setup
        .sim(belt_speed * (settle_s + measure_s), 0.0)
        .map_err(context)?;
    sim.command([TrackCommand::Speed(belt_speed); TRACKS]);
    sim.attach_rig((1.0 - slip) * belt_speed);
    let mut w = Window::new(observer, settle_s);
    sim.run(settle_s + measure_s, &mut w).map_err(context)?;
    Ok(DrawbarPoint {
        slip,
        measured_slip: 1.0 - w.mean(w.speed_x) / w.mean(w.belt_speed),
        drawbar_pull_n: w.mean(w.force_x) / TRACKS as f64,
        sinkage_m: w.mean(w.sinkage),
        normal_n: w.mean(w.normal),
        normal_load_cv: w.steadiness.cv(),
    })
}

/// One steady climb.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClimbPoint {
    /// Ramp slope, degrees.
    pub slope_deg: f64,
    /// Steady slip 1 − v/u_t (≥ 1 when the vehicle slides back).
    pub slip: f64,
    /// Steady speed up the ramp, m/s.
    pub speed_m_s: f64,
    /// Steadiness of the window: [`LoadSteadiness::cv`] (dimensionless).
    pub normal_load_cv: f64,
}

/// Drives the free vehicle up a ramp of `slope_deg` with the belts at `belt_speed`, m/s, and
/// measures its steady slip over `measure_s` after `settle_s`, s.
pub fn climb_point(
    setup: &Setup,
    slope_deg: f64,
    belt_speed: f64,
    settle_s: f64,
    measure_s: f64,
    observer: &mut dyn Observer,
) -> Result<ClimbPoint, SimError> {
    let context = |e: SimError| e.during(&format!("grade climb of {slope_deg} deg"));
    let mut sim = setup
        .sim(belt_speed * (settle_s + measure_s), slope_deg.to_radians())
        .map_err(context)?;
    sim.command([TrackCommand::Speed(belt_speed); TRACKS]);
    sim.launch(belt_speed);
    let mut w = Window::new(observer, settle_s);
    sim.run(settle_s + measure_s, &mut w).map_err(context)?;
    let speed = w.mean(w.speed_x);
    Ok(ClimbPoint {
        slope_deg,
        slip: 1.0 - speed / w.mean(w.belt_speed),
        speed_m_s: speed,
        normal_load_cv: w.steadiness.cv(),
    })
}
