//! What a rig measures over its window: the means of the whole vehicle and of each track, and
//! the steadiness of the tracks' normal loads.

use vehicle_models::TRACKS;

use crate::observer::{Observer, Sample};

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

/// One track's means over a rig's measuring window, SI units.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrackMeans {
    /// Tractive force, N.
    pub tractive_n: f64,
    /// Normal load the soil carries, N.
    pub normal_n: f64,
    /// Sinkage, m.
    pub sinkage_m: f64,
}

/// Forwards samples and averages them over a window starting at `from_s`.
pub(super) struct Window<'a> {
    inner: &'a mut dyn Observer,
    from_s: f64,
    n: usize,
    force_x: f64,
    speed_x: f64,
    belt_speed: f64,
    sinkage: f64,
    normal: f64,
    /// Each track's sums of tractive force, normal load and sinkage.
    tracks: [TrackMeans; TRACKS],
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
            for (sum, t) in self.tracks.iter_mut().zip(&s.tracks) {
                sum.tractive_n += t.tractive_n;
                sum.normal_n += t.normal_n;
                sum.sinkage_m += t.sinkage_m;
            }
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
    pub(super) fn new(inner: &'a mut dyn Observer, from_s: f64) -> Self {
        Self {
            inner,
            from_s,
            n: 0,
            force_x: 0.0,
            speed_x: 0.0,
            belt_speed: 0.0,
            sinkage: 0.0,
            normal: 0.0,
            tracks: [TrackMeans::default(); TRACKS],
            steadiness: LoadSteadiness::default(),
        }
    }

    fn mean(&self, sum: f64) -> f64 {
        sum / self.n.max(1) as f64
    }

    /// Mean terrain force along x on the whole vehicle, N.
    pub(super) fn force_x(&self) -> f64 {
        self.mean(self.force_x)
    }

    /// Mean hull speed along x, m/s.
    pub(super) fn speed_x(&self) -> f64 {
        self.mean(self.speed_x)
    }

    /// Mean belt speed over the tracks, m/s.
    pub(super) fn belt_speed(&self) -> f64 {
        self.mean(self.belt_speed)
    }

    /// Mean sinkage over the tracks, m.
    pub(super) fn sinkage(&self) -> f64 {
        self.mean(self.sinkage)
    }

    /// Mean normal load over the tracks, N.
    pub(super) fn normal(&self) -> f64 {
        self.mean(self.normal)
    }

    /// Each track's means.
    pub(super) fn tracks(&self) -> [TrackMeans; TRACKS] {
        self.tracks.map(|t| TrackMeans {
            tractive_n: self.mean(t.tractive_n),
            normal_n: self.mean(t.normal_n),
            sinkage_m: self.mean(t.sinkage_m),
        })
    }

    /// The normal loads' steadiness ([`LoadSteadiness::cv`]).
    pub(super) fn cv(&self) -> f64 {
        self.steadiness.cv()
    }
}
