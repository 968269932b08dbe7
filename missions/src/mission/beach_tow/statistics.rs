//! The beach tow's running statistics, an observer of every step: distance, hitch tension,
//! energy, slip and sinkage aground, the zone and afloat events, and the stall detector.

use sim::{Observer, Sample};
use terrain::beach::Beach;
use vehicle_models::TRACKS;

use super::schema::BeachTowSection;
use crate::mission::results::TensionStats;

/// Mean of the four tracks' slips.
pub fn mean_slip(sample: &Sample) -> f64 {
    sample.slips().iter().sum::<f64>() / TRACKS as f64
}

/// Mean slip of the tracks on the soil ([`Sample::slips_aground`]); NaN while afloat or with
/// no track on the soil, so a plot leaves a gap there instead of a meaningless value.
pub fn mean_slip_aground(sample: &Sample) -> f64 {
    let on_soil: Vec<f64> = sample.slips_aground().into_iter().flatten().collect();
    if on_soil.is_empty() {
        f64::NAN
    } else {
        on_soil.iter().sum::<f64>() / on_soil.len() as f64
    }
}

/// Hull speed over the ground (horizontal), m/s.
pub fn ground_speed(sample: &Sample) -> f64 {
    sample.velocity_m_s[0].hypot(sample.velocity_m_s[1])
}

/// Statistics of one beach tow, updated from each step's sample ([`Observer::record`]).
pub struct TowStatistics<'a> {
    section: &'a BeachTowSection,
    beach: &'a Beach,
    /// Vehicle weight, N (buoyancy above `afloat_share` of it counts as afloat).
    weight_n: f64,
    dt_s: f64,
    /// Steps recorded.
    steps: usize,
    /// Steps recorded aground.
    aground: usize,
    tension_sum_n: f64,
    peak_tension_n: f64,
    steady_sum_n: f64,
    steady_n: usize,
    energy_j: f64,
    slip_sum: [f64; TRACKS],
    sinkage_sum_m: [f64; TRACKS],
    distance_m: f64,
    last_xy: [f64; 2],
    max_cross_track_m: f64,
    stalling_s: f64,
    stalled_at_x_m: Option<f64>,
    zone: String,
    afloat: bool,
    events: Vec<(f64, String)>,
}

impl<'a> TowStatistics<'a> {
    /// Statistics from the settled `start` sample of a vehicle weighing `weight_n`, N, on
    /// `beach`, stepped every `dt_s`, s.
    pub fn new(
        section: &'a BeachTowSection,
        beach: &'a Beach,
        start: &Sample,
        weight_n: f64,
        dt_s: f64,
    ) -> Self {
        let p = start.position_m;
        Self {
            section,
            beach,
            weight_n,
            dt_s,
            steps: 0,
            aground: 0,
            tension_sum_n: 0.0,
            peak_tension_n: 0.0,
            steady_sum_n: 0.0,
            steady_n: 0,
            energy_j: 0.0,
            slip_sum: [0.0; TRACKS],
            sinkage_sum_m: [0.0; TRACKS],
            distance_m: 0.0,
            last_xy: [p[0], p[1]],
            max_cross_track_m: 0.0,
            stalling_s: 0.0,
            stalled_at_x_m: None,
            zone: beach.zone_at(p[0]).1.to_string(),
            afloat: start.buoyancy_n >= section.propulsor.afloat_share * weight_n,
            events: Vec::new(),
        }
    }

    /// The beach zone the hull was last in.
    pub fn zone(&self) -> &str {
        &self.zone
    }

    /// Whether the hull was last afloat.
    pub fn afloat(&self) -> bool {
        self.afloat
    }

    /// The zone at cross-shore position `x_m`, m.
    pub fn zone_at(&self, x_m: f64) -> String {
        self.beach.zone_at(x_m).1.to_string()
    }

    /// Notes the guidance's cross-track error, m, before a step.
    pub fn cross_track(&mut self, cross_m: f64) {
        self.max_cross_track_m = self.max_cross_track_m.max(cross_m.abs());
    }

    /// Where the vehicle stalled (x, m): slip above the stall limit for the stall time.
    pub fn stalled_at(&self) -> Option<f64> {
        self.stalled_at_x_m
    }

    /// The zone and afloat events since the last call, (time s, text), in order.
    pub fn take_events(&mut self) -> Vec<(f64, String)> {
        std::mem::take(&mut self.events)
    }

    /// Path length driven, m.
    pub fn distance_m(&self) -> f64 {
        self.distance_m
    }

    /// Largest cross-track error, m.
    pub fn max_cross_track_m(&self) -> f64 {
        self.max_cross_track_m
    }

    /// Energy drawn by the belts and the propulsor, J.
    pub fn energy_j(&self) -> f64 {
        self.energy_j
    }

    /// Hitch tension: mean over every step, peak, and mean over the steady stretch, N.
    pub fn tension(&self) -> TensionStats {
        TensionStats {
            mean: per_step(self.tension_sum_n, self.steps),
            peak: self.peak_tension_n,
            steady: (self.steady_n > 0).then(|| self.steady_sum_n / self.steady_n as f64),
        }
    }

    /// Mean slip of each track while aground.
    pub fn slip(&self) -> [f64; TRACKS] {
        self.slip_sum.map(|v| per_step(v, self.aground))
    }

    /// Mean sinkage of each track while aground, m.
    pub fn sinkage_m(&self) -> [f64; TRACKS] {
        self.sinkage_sum_m.map(|v| per_step(v, self.aground))
    }
}

fn per_step(v: f64, n: usize) -> f64 {
    if n == 0 { 0.0 } else { v / n as f64 }
}

impl Observer for TowStatistics<'_> {
    fn record(&mut self, s: &Sample) {
        let b = self.section;
        let (dt, t, x) = (self.dt_s, s.time_s, s.position_m[0]);
        self.steps += 1;
        self.distance_m += (x - self.last_xy[0]).hypot(s.position_m[1] - self.last_xy[1]);
        self.last_xy = [x, s.position_m[1]];
        self.tension_sum_n += s.hitch_tension_n;
        self.peak_tension_n = self.peak_tension_n.max(s.hitch_tension_n);
        if let Some([a, c]) = b.steady_x_m
            && x >= a
            && x <= c
        {
            self.steady_sum_n += s.hitch_tension_n;
            self.steady_n += 1;
        }
        self.energy_j += s.tracks.iter().map(|t| t.power_w).sum::<f64>() * dt;
        let zone = self.zone_at(x);
        if zone != self.zone {
            self.events
                .push((t, format!("enters {zone} at x = {x:.2} m")));
            self.zone = zone;
        }
        let afloat = s.buoyancy_n >= b.propulsor.afloat_share * self.weight_n;
        if afloat != self.afloat {
            let what = if afloat { "afloat" } else { "grounded" };
            self.events.push((t, format!("{what} at x = {x:.2} m")));
            self.afloat = afloat;
        }
        if afloat {
            self.energy_j += b.propulsor.input_power_w * dt;
            self.stalling_s = 0.0;
            return;
        }
        self.aground += 1;
        for (k, (i, t)) in s.slips().iter().zip(&s.tracks).enumerate() {
            self.slip_sum[k] += i;
            self.sinkage_sum_m[k] += t.sinkage_m;
        }
        self.stalling_s = if mean_slip(s) > b.stall_slip {
            self.stalling_s + dt
        } else {
            0.0
        };
        if self.stalling_s >= b.stall_s {
            self.stalled_at_x_m = Some(x);
        }
    }
}
