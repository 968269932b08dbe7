//! What the simulation reports each step, and the sink trait that receives it.
//!
//! The physics only calls [`Observer`]'s methods; recording back-ends (the in-memory
//! [`Recorder`] here, Rerun and MCAP in the `recording` crate) implement the trait, so the world
//! does not depend on any of them.

use vehicle_models::TRACKS;

use crate::scene::Scene;

/// Per-track state in one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrackSample {
    /// Normal load carried by the soil (static part), N.
    pub normal_n: f64,
    /// Net forward terrain force on the track along its own x axis (thrust − resistances), N.
    pub tractive_n: f64,
    /// Mean sinkage of the belt below the original surface, m.
    pub sinkage_m: f64,
    /// Belt speed, m/s.
    pub belt_speed_m_s: f64,
    /// Motor torque at the sprocket, N·m.
    pub torque_nm: f64,
    /// Electrical power, W.
    pub power_w: f64,
}

/// One step's state.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Sample {
    /// Simulated time, s.
    pub time_s: f64,
    /// Hull centre-of-mass position (x, y, z), m.
    pub position_m: [f64; 3],
    /// Hull velocity (x, y, z), m/s.
    pub velocity_m_s: [f64; 3],
    /// Hull heading (yaw about z), rad.
    pub yaw_rad: f64,
    /// Hull pitch (about the yawed y axis, + nose down), rad.
    pub pitch_rad: f64,
    /// Hull roll (about the hull's x axis), rad.
    pub roll_rad: f64,
    /// Sum of terrain forces on the vehicle along world x, N.
    pub terrain_force_x_n: f64,
    /// The four tracks, in vehicle order (index with a `Track`).
    pub tracks: [TrackSample; TRACKS],
    /// Buoyancy on the hull, N (0 without water).
    pub buoyancy_n: f64,
    /// Propulsor thrust, N (0 without a propulsor or aground).
    pub thrust_n: f64,
    /// Hitch tension of the towed pipeline, N (0 without one).
    pub hitch_tension_n: f64,
}

/// Belt speed below which a track's slip is reported as 0 (a stopped belt has no slip), m/s.
const MIN_SLIP_BELT_SPEED_M_S: f64 = 0.05;

impl Sample {
    /// Hull velocity along its own forward (x) axis, m/s: on a slope this is the speed along
    /// the surface, which is what a track's slip compares with its belt speed.
    pub fn forward_speed_m_s(&self) -> f64 {
        let (y, p) = (self.yaw_rad, self.pitch_rad);
        let fwd = [p.cos() * y.cos(), p.cos() * y.sin(), -p.sin()];
        (0..3).map(|k| fwd[k] * self.velocity_m_s[k]).sum()
    }

    /// Whether the soil, rather than the water, carries the vehicle: the tracks' soil normal
    /// loads add up to more than the buoyancy (with buoyancy + soil ≈ weight, the beach tow's
    /// `afloat_share = 0.5` rule without needing the weight).
    pub fn aground(&self) -> bool {
        self.tracks.iter().map(|t| t.normal_n).sum::<f64>() > self.buoyancy_n
    }

    /// Each track's slip where it means something: `None` while the vehicle is afloat
    /// ([`Self::aground`]) or for a track carrying no soil load, whose belt turns against
    /// water (eq 5 then compares the belt with a hull pushed by the propulsor).
    pub fn slips_aground(&self) -> [Option<f64>; TRACKS] {
        let aground = self.aground();
        let slips = self.slips();
        std::array::from_fn(|k| (aground && self.tracks[k].normal_n > 0.0).then_some(slips[k]))
    }

    /// Each track's longitudinal slip i = (u_t − v)/u_t (paper eq 5, with v the hull's
    /// forward speed and u_t the belt speed); 0 while |u_t| < 0.05 m/s.
    pub fn slips(&self) -> [f64; TRACKS] {
        let v = self.forward_speed_m_s();
        self.tracks.map(|t| {
            if t.belt_speed_m_s.abs() < MIN_SLIP_BELT_SPEED_M_S {
                0.0
            } else {
                1.0 - v / t.belt_speed_m_s
            }
        })
    }
}

/// A sink for samples, scenes and mission events.
pub trait Observer {
    /// Receives the state after a step.
    fn record(&mut self, sample: &Sample);

    /// Simulated time from which this observer wants its next [`Scene`], s; `None` (the
    /// default) for never, so the world builds no scene for observers that draw nothing.
    fn scene_due(&self) -> Option<f64> {
        None
    }

    /// Receives the geometry after a step once `scene_due` has come.
    fn record_scene(&mut self, _scene: &Scene<'_>) {}

    /// A mission event (start, grounding, arrival, stall, error) at `time_s`, s.
    fn event(&mut self, _time_s: f64, _text: &str) {}

    /// Why the run should stop after this step (a user interrupt, say), or `None` to go on;
    /// the world then ends the run with `SimError::Stopped`, its state valid up to there.
    fn stop_requested(&self) -> Option<String> {
        None
    }
}

/// Feeds two observers (a mission's own recorder and a file sink, say).
pub struct Tee<'a>(pub &'a mut dyn Observer, pub &'a mut dyn Observer);

impl Observer for Tee<'_> {
    fn record(&mut self, sample: &Sample) {
        self.0.record(sample);
        self.1.record(sample);
    }

    fn scene_due(&self) -> Option<f64> {
        match (self.0.scene_due(), self.1.scene_due()) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }

    fn record_scene(&mut self, scene: &Scene<'_>) {
        for o in [&mut *self.0, &mut *self.1] {
            if o.scene_due().is_some_and(|t| scene.time_s >= t) {
                o.record_scene(scene);
            }
        }
    }

    fn event(&mut self, time_s: f64, text: &str) {
        self.0.event(time_s, text);
        self.1.event(time_s, text);
    }

    fn stop_requested(&self) -> Option<String> {
        self.0.stop_requested().or_else(|| self.1.stop_requested())
    }
}

/// Keeps every `every`-th sample in memory.
#[derive(Debug, Clone)]
pub struct Recorder {
    /// Keep one sample in this many steps (≥ 1).
    pub every: usize,
    seen: usize,
    /// The kept samples.
    pub samples: Vec<Sample>,
}

impl Recorder {
    /// A recorder keeping one sample in `every` steps.
    pub fn new(every: usize) -> Self {
        Self {
            every: every.max(1),
            seen: 0,
            samples: Vec::new(),
        }
    }
}

impl Observer for Recorder {
    fn record(&mut self, sample: &Sample) {
        if self.seen.is_multiple_of(self.every) {
            self.samples.push(sample.clone());
        }
        self.seen += 1;
    }
}

/// Discards everything (headless benchmarks).
#[derive(Debug, Clone, Copy, Default)]
pub struct Discard;

impl Observer for Discard {
    fn record(&mut self, _sample: &Sample) {}
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Afloat (buoyancy above the soil's share) no track has a slip; aground, only the tracks
    /// that carry soil load have one.
    #[test]
    fn slip_is_left_out_afloat_and_off_the_soil() {
        let mut s = Sample {
            velocity_m_s: [0.5, 0.0, 0.0],
            buoyancy_n: 30_000.0,
            ..Sample::default()
        };
        for t in &mut s.tracks {
            t.belt_speed_m_s = 1.0;
            t.normal_n = 1_000.0;
        }
        assert!(!s.aground());
        assert_eq!(s.slips_aground(), [None; TRACKS]);
        s.buoyancy_n = 2_000.0;
        s.tracks[1].normal_n = 0.0;
        assert!(s.aground());
        assert_eq!(s.slips_aground(), [Some(0.5), None, Some(0.5), Some(0.5)]);
    }
}
