//! The track belt as a continuum of contact stations: shear displacement carried along the
//! belt and the soil forces on each station.
//!
//! The ground run of length L is cut into N equal stations; the shear displacement j (a 2-D
//! vector in the track frame: longitudinal, lateral) lives on the N + 1 station boundaries.
//! Belt material enters at the leading edge with j = 0 and is carried rearward at the belt
//! speed u_t while it slips over the ground at v_rel, so j obeys ∂j/∂t + u_t·∂j/∂s = v_rel
//! (s: distance from the leading edge). In steady state j = v_rel·s/u_t = −i·s, the paper's
//! eq 7 (Wong eq 2.55). It is integrated with an implicit upwind scheme (stable at any
//! u_t·dt/ds), and each station's mobilisation is the exact mean of the soil's shear curve
//! over a j varying linearly between its two boundaries, so in steady state the sum over
//! stations is the paper's eq 21 bracket for any N.

use terrain::shear::Mobilisation;
use terrain::{Soil, TrackGeometry, shear, track};

/// Displacement scale, m, over which the inflow boundary relaxes to j = 0 (keeps j continuous
/// when the belt stops: a held belt accumulates j everywhere).
const INFLOW_RELAXATION_M: f64 = 1e-4;

/// Length of a 2-D vector (plain square root: `hypot`'s overflow care costs here and is not needed).
fn norm(v: [f64; 2]) -> f64 {
    (v[0] * v[0] + v[1] * v[1]).sqrt()
}

/// Contact-law constants that the paper does not give.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactParams {
    /// Displacement that mobilises 95 % of the grouser passive thrust, as a fraction of the
    /// grouser height (dimensionless). Clough & Duncan (1991, in *Foundation Engineering
    /// Handbook*, 2nd ed., Table 6.2) give a wall movement of 0.5–1 % (dense) to 4 % (loose
    /// sand) of the wall height to reach the Rankine passive state; 2 % is used (medium dense).
    pub passive_mobilisation_ratio: f64,
    /// Damping ratio ζ of each track's heave on the soil (dimensionless): the soil's
    /// Kelvin–Voigt damping is c = 2ζ·√(K·m) with K the track's tangent normal stiffness this
    /// step and m its share of the vehicle mass, shared over the stations by their load (a
    /// station just touching n < 1 soil has an unbounded tangent but carries almost nothing). It only damps bounce and is zero in static equilibrium. Assumed: sand
    /// dissipates most of a load cycle's work plastically; ζ = 0.3 takes the heave ringing set
    /// off by a start down to 1 % within 0.5 s on the softest preset (ω ≈ 19 rad/s).
    pub heave_damping_ratio: f64,
    /// Speed, m/s, over which motion resistances build up as tanh(v/v₀) (Coulomb regularised,
    /// zero at rest): bulldozing and compaction with the ground speed, rolling with the belt
    /// speed. 0.03 m/s keeps them within 0.3 % of their full value at the rig's slowest
    /// carriage (slip 0.9 at 1 m/s: 0.1 m/s); 0.02 m/s let a braked vehicle creep on a slope.
    pub resistance_speed_m_s: f64,
}

impl Default for ContactParams {
    fn default() -> Self {
        Self {
            passive_mobilisation_ratio: 0.02,
            heave_damping_ratio: 0.3,
            resistance_speed_m_s: 0.03,
        }
    }
}

/// Soil forces on one station, in the track frame, N.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StationForce {
    /// Longitudinal (forward +).
    pub x: f64,
    /// Lateral (left +).
    pub y: f64,
    /// Static normal force p·b·Δs (without damping).
    pub normal: f64,
}

/// The belt of one track: station layout and shear-displacement field.
#[derive(Debug, Clone)]
pub struct Belt {
    geometry: TrackGeometry,
    ds: f64,
    /// Shear displacement of the belt against the ground at the N + 1 boundaries (front first), m.
    j: Vec<[f64; 2]>,
    passive_k: f64,
    /// Cached pressure laws of the last soil seen (keyed by its address).
    terms: Option<(usize, SoilTerms)>,
}

impl Belt {
    /// A belt of `stations` stations under `geometry`, at rest (j = 0).
    pub fn new(geometry: TrackGeometry, stations: usize, params: &ContactParams) -> Self {
        let n = stations.max(1);
        // 95 % at δ_p: 1 − e^(−3) = 0.95, so the exponential's scale is δ_p/3.
        let delta_p = params.passive_mobilisation_ratio * geometry.grouser.height_m;
        Self {
            geometry,
            ds: geometry.length_m / n as f64,
            j: vec![[0.0; 2]; n + 1],
            passive_k: (delta_p / 3.0).max(1e-9),
            terms: None,
        }
    }

    /// Number of stations.
    pub fn stations(&self) -> usize {
        self.j.len() - 1
    }

    /// Station length Δs, m.
    pub fn station_length(&self) -> f64 {
        self.ds
    }

    /// The track geometry.
    pub fn geometry(&self) -> &TrackGeometry {
        &self.geometry
    }

    /// Longitudinal position of station `k`'s centre from the contact centre (front +), m.
    pub fn station_x(&self, k: usize) -> f64 {
        0.5 * self.geometry.length_m - (k as f64 + 0.5) * self.ds
    }

    /// Shear displacement at boundary `k` (0 = front edge), m.
    pub fn displacement(&self, k: usize) -> [f64; 2] {
        self.j[k]
    }

    /// Advances j by `dt`, s, with belt speed `belt_speed` (m/s, + drives forward: the ground
    /// run moves rearward relative to the track) and the belt's velocity relative to the
    /// ground at each station, `v_rel[k]` (track frame, m/s). Stations out of contact
    /// (`in_contact[k]` false) release their displacement: the belt lifts off the soil.
    pub fn advance(&mut self, belt_speed: f64, v_rel: &[[f64; 2]], in_contact: &[bool], dt: f64) {
        let n = self.stations();
        let c = belt_speed.abs() * dt / self.ds;
        let c_in = belt_speed.abs() * dt / INFLOW_RELAXATION_M;
        let node_v = |k: usize| -> [f64; 2] {
            let (a, b) = (v_rel[k.saturating_sub(1)], v_rel[k.min(n - 1)]);
            [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])]
        };
        let order: Vec<usize> = if belt_speed >= 0.0 {
            (0..=n).collect()
        } else {
            (0..=n).rev().collect()
        };
        let mut upstream: Option<[f64; 2]> = None;
        for k in order {
            let v = node_v(k);
            let j = &mut self.j[k];
            let (gain, prev) = match upstream {
                None => (c_in, [0.0; 2]),
                Some(p) => (c, p),
            };
            for a in 0..2 {
                j[a] = (j[a] + dt * v[a] + gain * prev[a]) / (1.0 + gain);
            }
            upstream = Some(*j);
        }
        for k in 0..n {
            if !in_contact[k] && (k == 0 || !in_contact[k - 1]) {
                self.j[k] = [0.0; 2];
            }
        }
        if !in_contact[n - 1] {
            self.j[n] = [0.0; 2];
        }
    }

    /// Soil forces on station `k` under static normal pressure `pressure_pa` on `soil`, N.
    ///
    /// Base shear: Mohr–Coulomb strength (eq 3) mobilised by |j| (Janosi–Hanamoto, Wong eq
    /// 2.56, or Wong's hump where the soil has one) along −j, so the same law gives traction
    /// and the lateral resistance that skid steering works against. Grouser passive thrust (eq 22, F2) and flank shear (eq 23, F3)
    /// are the paper's per-track terms shared over the stations by length (both are affine in
    /// the pressure, so the shares sum to the analytic values) and mobilised longitudinally by
    /// the displacement the Rankine passive state needs ([`ContactParams`]); no thrust at j = 0.
    pub fn station_force(&mut self, k: usize, soil: &Soil, pressure_pa: f64) -> StationForce {
        if pressure_pa <= 0.0 {
            return StationForce::default();
        }
        let terms = self.terms(soil);
        let g = &self.geometry;
        let (a, b) = (self.j[k], self.j[k + 1]);
        let normal = pressure_pa * g.width_m * self.ds;
        let mut f = StationForce {
            normal,
            ..Default::default()
        };
        let mid = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
        let mag = norm(mid);
        if mag > 0.0 {
            let m = soil.mobilisation().mean_between(norm(a), norm(b));
            let tau =
                (terms.strength0 + terms.strength_slope * pressure_pa) * g.width_m * self.ds * m;
            f.x -= tau * mid[0] / mag;
            f.y -= tau * mid[1] / mag;
        }
        if mid[0] != 0.0 {
            let passive = terms.passive0 + terms.passive_slope * pressure_pa;
            let m = Mobilisation::Exponential {
                k_m: self.passive_k,
            }
            .mean_between(a[0].abs(), b[0].abs());
            f.x -= passive * m * mid[0].signum();
        }
        f
    }

    /// The affine pressure laws of `soil`, recomputed only when the soil changes (zones).
    fn terms(&mut self, soil: &Soil) -> SoilTerms {
        let key = std::ptr::from_ref(soil) as usize;
        if let Some((k, t)) = self.terms
            && k == key
        {
            return t;
        }
        let g = &self.geometry;
        // Track-total F2 (eq 22) and F3 (eq 23) at a uniform pressure p, times this station's
        // share Δs/L; both are affine in p, as is the Mohr–Coulomb strength (eq 3).
        let share = self.ds / g.length_m;
        let passive = |p: f64| {
            let load = p * g.contact_area();
            (track::grouser_thrust(soil, g, load) + track::flank_shear(g, load)) * share
        };
        let t = SoilTerms {
            strength0: shear::strength(soil, 0.0),
            strength_slope: (shear::strength(soil, AFFINE_PROBE_PA) - shear::strength(soil, 0.0))
                / AFFINE_PROBE_PA,
            passive0: passive(0.0),
            passive_slope: (passive(AFFINE_PROBE_PA) - passive(0.0)) / AFFINE_PROBE_PA,
        };
        self.terms = Some((key, t));
        t
    }
}

/// Pressure at which the affine laws are sampled for their slope, Pa.
const AFFINE_PROBE_PA: f64 = 1.0e4;

/// A soil's strength and grouser-thrust laws as affine functions of the station pressure.
#[derive(Debug, Clone, Copy, PartialEq)]
struct SoilTerms {
    /// Shear strength at zero pressure (cohesion), Pa.
    strength0: f64,
    /// d(strength)/dp (tan φ).
    strength_slope: f64,
    /// Station share of F2 + F3 at zero pressure, N.
    passive0: f64,
    /// Its slope with pressure, N/Pa.
    passive_slope: f64,
}

#[cfg(test)]
mod tests {
    use super::*;
    use terrain::performance::{Operating, evaluate};

    fn setup() -> (Soil, TrackGeometry) {
        let g = TrackGeometry::from_mm_deg(280.0, 630.0, 15.0, 75.0, 45.0, 50.0).unwrap();
        (Soil::preset("dry-sand").unwrap(), g)
    }

    /// Runs a belt at slip `i` on uniform pressure until steady; returns the summed forward force.
    fn steady_thrust(stations: usize, slip: f64) -> (f64, Belt) {
        let (soil, g) = setup();
        let mut belt = Belt::new(g, stations, &ContactParams::default());
        let ut = 1.0;
        let v = vec![[-slip * ut, 0.0]; stations];
        let contact = vec![true; stations];
        for _ in 0..2000 {
            belt.advance(ut, &v, &contact, 0.005);
        }
        let p = terrain::track::ground_pressure(&g, 10_000.0);
        let fx = (0..stations)
            .map(|k| belt.station_force(k, &soil, p).x)
            .sum();
        (fx, belt)
    }

    #[test]
    fn steady_displacement_is_slip_times_distance() {
        let (_, belt) = steady_thrust(20, 0.2);
        for k in 0..=20 {
            let s = k as f64 * belt.station_length();
            assert!(
                (belt.displacement(k)[0] + 0.2 * s).abs() < 1e-4 * (1.0 + s),
                "node {k}"
            );
        }
    }

    #[test]
    fn steady_thrust_equals_the_papers_h() {
        let (soil, g) = setup();
        for slip in [0.05, 0.1, 0.3, 0.6] {
            let h = evaluate(&soil, &g, &Operating::new(10_000.0, slip, 0.0).unwrap()).h_n;
            for n in [4, 20] {
                let (fx, _) = steady_thrust(n, slip);
                // The passive thrust's first millimetres of mobilisation are the only difference.
                assert!((fx / h - 1.0).abs() < 0.003, "i {slip} N {n}: {fx} vs {h}");
            }
        }
    }

    #[test]
    fn no_thrust_at_zero_slip() {
        let (fx, _) = steady_thrust(20, 0.0);
        assert_eq!(fx, 0.0);
    }

    #[test]
    fn held_belt_accumulates_displacement() {
        let (_, g) = setup();
        let mut belt = Belt::new(g, 5, &ContactParams::default());
        belt.advance(0.0, &[[0.0, 0.01]; 5], &[true; 5], 0.1);
        for k in 0..=5 {
            assert!((belt.displacement(k)[1] - 0.001).abs() < 1e-12);
        }
    }
}
