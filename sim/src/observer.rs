//! What the simulation reports each step, and the sink trait that receives it.
//!
//! The physics only calls [`Observer::record`]; recording back-ends (CSV here, Rerun and MCAP
//! later) implement the trait, so the world does not depend on any of them.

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
    /// The four tracks, in vehicle order.
    pub tracks: [TrackSample; 4],
    /// Buoyancy on the hull, N (0 without water).
    pub buoyancy_n: f64,
    /// Propulsor thrust, N (0 without a propulsor or aground).
    pub thrust_n: f64,
    /// Hitch tension of the towed pipeline, N (0 without one).
    pub hitch_tension_n: f64,
}

/// A sink for samples.
pub trait Observer {
    /// Receives the state after a step.
    fn record(&mut self, sample: &Sample);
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
