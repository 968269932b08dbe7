//! The analytic soil under a track: the belt's contact stations on the deformable bed, each
//! with Bekker's pressure–sinkage and Janosi–Hanamoto shear (`crate::belt`), plus the motion
//! resistances of eqs 26–28, and the bounds the explicit step puts on the contact.
//!
//! Each step [`StationSoil`] (a [`SoilModel`]) takes the module's state and returns the soil's
//! load on it, with the belt's shear thrust as the motor's load; it marks the shared bed with
//! the belt's rut.

use glam::Vec3;
use rapier3d::prelude::Pose;
use terrain::heightfield::Heightfield;
use terrain::{TrackGeometry, resistance};
use vehicle_models::{TRACKS, Vehicle};

use super::{SoilError, SoilModel, TrackLoad, TrackState};
use crate::belt::{Belt, ContactParams};
use crate::scene::{StationForce, v32, v64};

/// Sinkage that carries a track's weight share on the contact's linear toe, counted in f32
/// spacings of the bodies' coordinates, below which the toe is not made stiffer
/// (dimensionless).
///
/// Rapier holds poses in f32, so a track's sinkage moves in steps of its height's f32 spacing
/// (0.12 µm at 1–2 m). At the step's bound (ω·dt = 1) the pose rounds into a limit cycle a few
/// spacings wide, and one spacing is m·spacing/dt² of force: on the one-sand beach's berm (1.2 m
/// up) 1.2 % of the weight at 1 ms, 4.9 % at 0.5 ms, so the load chattered (mean step change 5 %)
/// and the run stopped as diverged. With the toe's sinkage 256 spacings deep a spacing is 0.4 %
/// of the weight: the same tow runs at every step from 0.1 to 4 ms (sampled load noise 0.1–0.4 %
/// of the weight, where 2 ms gave 0.5 % before).
const TOE_SPACINGS: f64 = 256.0;

/// The least sinkage at a track's weight share, m, that the f32 pose of bodies up to
/// `height_m` (m) from the world origin resolves ([`TOE_SPACINGS`] spacings of f32 there).
///
/// Assumption: the height sets the spacing. On a slope the along-track coordinate's spacing
/// also moves the surface under a station, by the slope times it (0.25 × 7.6 µm at x = 70 m on
/// the 14° dune); that is a rounding of a moving coordinate, not a limit cycle of the contact,
/// and is not counted.
pub fn resolvable_sinkage_m(height_m: f64) -> f64 {
    TOE_SPACINGS * height_m.abs() * f64::from(f32::EPSILON)
}

/// The bound on the soil's tangent contact stiffness under a track of `geometry` on `vehicle`
/// at step `dt_s`, s, on a bed whose bodies sit up to `height_m` (m) from the world origin
/// (the linear toe, `Heightfield::set_toe_stiffness`), Pa/m.
///
/// The soil force is explicit in the step, so it is bounded such that a track's heave on it,
/// with the track's share m of the vehicle mass, has ω·dt ≤ 1: K ≤ m/dt² over the contact area.
/// Nor is it stiffer than carrying the track's weight over [`resolvable_sinkage_m`], which binds
/// below √(that/g) (1.25 ms on a level rig, 3.6 ms on the built-in beaches). Near-rigid soils
/// reach it (Wong's heavy clays); a soil whose Bekker secant p/z at the track's weight exceeds it
/// sinks more than Bekker's ([`bekker_step_limit`], [`toe_sinkage_m`]).
pub fn contact_stiffness_bound(
    vehicle: &Vehicle,
    geometry: &TrackGeometry,
    dt_s: f64,
    height_m: f64,
) -> f64 {
    let m = vehicle.mass_kg() / TRACKS as f64;
    let stability = m / (dt_s.powi(2) * geometry.contact_area());
    let resolution =
        m * terrain::GRAVITY / (geometry.contact_area() * resolvable_sinkage_m(height_m));
    stability.min(resolution)
}

/// The largest distance from the world origin, m, of the bodies of `vehicle` on a bed whose
/// surface reaches `max_abs_height_m` (m) from it: that plus the hull origin's height over the
/// belts' ground run (`Vehicle::ground_depth_m`), the highest body.
pub fn bodies_height_m(max_abs_height_m: f64, vehicle: &Vehicle) -> f64 {
    max_abs_height_m + vehicle.ground_depth_m().abs()
}

/// The sinkage, m, at which the linear toe of [`contact_stiffness_bound`] carries a track's
/// weight share: g·dt² (the step's bound) or [`resolvable_sinkage_m`], the larger.
pub fn toe_sinkage_m(dt_s: f64, height_m: f64) -> f64 {
    (terrain::GRAVITY * dt_s.powi(2)).max(resolvable_sinkage_m(height_m))
}

/// The largest step, s, at which `soil`'s Bekker secant p/z at the track's weight share stays
/// within [`contact_stiffness_bound`], so that the static sinkage is Bekker's; at larger steps
/// it lies on the linear toe (for n < 1; infinite for n ≥ 1, which has no toe).
pub fn bekker_step_limit(vehicle: &Vehicle, geometry: &TrackGeometry, soil: &terrain::Soil) -> f64 {
    if soil.n() >= 1.0 {
        return f64::INFINITY;
    }
    let m = vehicle.mass_kg() / TRACKS as f64;
    let w = m * terrain::GRAVITY;
    let z = resistance::track_sinkage(soil, geometry, w);
    let secant = terrain::track::ground_pressure(geometry, w) / z;
    (m / (geometry.contact_area() * secant)).sqrt()
}

/// One track's station model: its belt and the per-station state of the last step.
#[derive(Debug, Clone)]
pub struct StationSoil {
    belt: Belt,
    params: ContactParams,
    /// The track's share of the vehicle mass, kg (it sets the heave damping).
    sprung_kg: f64,
    /// Each station's ground-plane slip velocity (along, across the track) this step, m/s.
    v_rel: Vec<[f64; 2]>,
    /// Whether each station touches soil this step.
    contact: Vec<bool>,
    /// Each station's soil force this step (for recorders).
    forces: Vec<StationForce>,
    /// Unit normal of the surface under the track's contact centre this step.
    up: Vec3,
}

impl StationSoil {
    /// A belt of `stations` stations under `geometry` at rest, with the contact law `params`,
    /// carrying a mass share of `sprung_kg`, kg.
    pub fn new(
        geometry: TrackGeometry,
        stations: usize,
        params: ContactParams,
        sprung_kg: f64,
    ) -> Self {
        let n = stations.max(1);
        Self {
            belt: Belt::new(geometry, stations, &params),
            params,
            sprung_kg,
            v_rel: vec![[0.0; 2]; n],
            contact: vec![false; n],
            forces: vec![StationForce::default(); n],
            up: Vec3::Z,
        }
    }

    /// One step of the module in `state` (its belt's ground run `state.belt_depth_m` below its
    /// origin, running at `state.belt_speed_m_s`): advances the belt's shear displacement,
    /// marks `bed`, and returns the soil's load (world force, torque about the centre of
    /// mass), the belt's shear thrust along the track as its belt force (what loads the
    /// motor; the resistances act on the module, not through the belt).
    fn load(&mut self, state: &TrackState, bed: &mut Heightfield, dt: f64) -> TrackLoad {
        // The f32 pose and velocities rapier holds (the state widened them exactly), so the
        // station arithmetic is rapier's own.
        let pose = Pose::from_parts(v32(state.position_m), state.rotation());
        let com = v32(state.com_m);
        let (linvel, angvel) = (v32(state.velocity_m_s), v32(state.angular_velocity_rad_s));
        let velocity_at_point = |p: Vec3| linvel + angvel.cross(p - com);
        let (belt_speed, belt_depth) = (state.belt_speed_m_s, state.belt_depth_m as f32);
        let geometry = *self.belt.geometry();
        let (b, ds) = (geometry.width_m, self.belt.station_length());
        // Ground-plane axes along and across the track in the tangent plane of the surface under
        // the track centre (level beds: the horizontal plane, gravity carrying any ramp slope).
        let along = pose.rotation * Vec3::X;
        let centre = pose.transform_point(Vec3::new(0.0, 0.0, -belt_depth));
        let (_, [gx, gy]) = bed.surface(f64::from(centre.x), f64::from(centre.y));
        let up = Vec3::new(-gx as f32, -gy as f32, 1.0).normalize();
        self.up = up;
        let ex = (along - up * along.dot(up)).normalize_or(Vec3::X);
        let ey = up.cross(ex);
        let n = self.belt.stations();
        let mut points = Vec::with_capacity(n);
        for k in 0..n {
            let p =
                pose.transform_point(Vec3::new(self.belt.station_x(k) as f32, 0.0, -belt_depth));
            let v = velocity_at_point(p);
            self.v_rel[k] = [f64::from(v.dot(ex)) - belt_speed, f64::from(v.dot(ey))];
            points.push((p, v));
        }
        let mut pressures = Vec::with_capacity(n);
        for (k, (p, _)) in points.iter().enumerate() {
            // Sinkage along the surface normal: vertical depth below the surface times cos(slope).
            let z =
                (bed.surface(f64::from(p.x), f64::from(p.y)).0 - f64::from(p.z)) * f64::from(up.z);
            let c = bed.pressure(f64::from(p.x), f64::from(p.y), b, z);
            self.contact[k] = c.pressure_pa > 0.0;
            pressures.push((z, c));
        }
        self.belt
            .advance(belt_speed, &self.v_rel, &self.contact, dt);
        // Heave damping c = 2ζ√(K·m) (ContactParams), shared over the stations by their load: a
        // station just touching soil with n < 1 has an unbounded tangent (dp/dz ∝ z^(n−1)) but
        // carries almost nothing, and must not get the damping of the whole track.
        let stiffness: f64 = pressures
            .iter()
            .map(|(_, c)| c.stiffness_pa_m * b * ds)
            .sum();
        let load: f64 = pressures.iter().map(|(_, c)| c.pressure_pa).sum();
        let damping_per_pa = if stiffness > 0.0 && load > 0.0 {
            2.0 * self.params.heave_damping_ratio * (self.sprung_kg * stiffness).sqrt() / load
        } else {
            0.0
        };

        let (mut force, mut torque) = (Vec3::ZERO, Vec3::ZERO);
        let mut apply = |f: Vec3, at: Vec3| {
            force += f;
            torque += (at - com).cross(f);
        };
        let (mut normal, mut belt_x, mut sinkage_sum, mut touching) = (0.0, 0.0, 0.0, 0usize);
        for k in 0..n {
            let (p, v) = points[k];
            let (z, c) = pressures[k];
            self.forces[k] = StationForce {
                point_m: v64(p),
                force_n: [0.0; 3],
            };
            if c.pressure_pa <= 0.0 {
                continue;
            }
            let soil = bed.soil_at(f64::from(p.x), f64::from(p.y));
            let f = self.belt.station_force(k, soil, c.pressure_pa);
            let damping = -damping_per_pa * c.pressure_pa * f64::from(v.dot(up));
            let fz = (f.normal + damping).max(0.0);
            let station = ex * f.x as f32 + ey * f.y as f32 + up * fz as f32;
            self.forces[k].force_n = v64(station);
            apply(station, p);
            normal += f.normal;
            belt_x += f.x;
            sinkage_sum += z;
            touching += 1;
        }
        // The belt covers its footprint while any station bears, so the whole footprint stays
        // in its pass (below); a belt off the soil (afloat, airborne) covers nothing.
        if touching > 0 {
            press_footprint(bed, &pose, &geometry, belt_depth, up);
        }

        // Motion resistances oppose the track's ground velocity, regularised as tanh(v/v₀).
        let params = &self.params;
        let v_ground = f64::from(linvel.dot(ex));
        let direction = (v_ground / params.resistance_speed_m_s).tanh();
        // Rolling resistance W·f (eq 28) with the soil's normal load for W cos θ, at the contact
        // centre. It opposes the belt's rolling (a braked track sliding has none), as tanh(u_t/v₀).
        let rolling = -resistance::ROLLING_COEFFICIENT
            * normal
            * (belt_speed / params.resistance_speed_m_s).tanh();
        apply(ex * rolling as f32, centre);
        let mut resist = 0.0;
        // Bulldozing (eq 26) and compaction (eq 27) where the leading station meets soil that is
        // less sunk than it. On virgin soil all of eq 27; on a rut of depth z_u the grouser tips
        // re-enter their own pattern and only the compaction beyond it counts, eq 27(z) − eq 27(z_u).
        let lead = if v_ground >= 0.0 { 0 } else { n - 1 };
        let (lead_p, _) = points[lead];
        let (z, c) = pressures[lead];
        if c.pressure_pa > 0.0 {
            let ahead = lead_p + ex * (v_ground.signum() * ds) as f32;
            let zu = bed
                .max_sinkage(f64::from(ahead.x), f64::from(ahead.y))
                .min(z);
            let soil = bed.soil_at(f64::from(lead_p.x), f64::from(lead_p.y));
            let compacted = if zu > 0.0 {
                resistance::compaction(soil, &geometry, zu)
            } else {
                0.0
            };
            resist += resistance::compaction(soil, &geometry, z) - compacted
                + resistance::bulldozing(soil, b, z - zu);
        }
        apply(ex * (-resist * direction) as f32, lead_p);
        let resist_x = rolling - resist * direction;

        TrackLoad {
            force_n: v64(force),
            torque_nm: v64(torque),
            tractive_n: belt_x + resist_x,
            belt_force_n: belt_x,
            normal_n: normal,
            sinkage_m: if touching > 0 {
                sinkage_sum / touching as f64
            } else {
                0.0
            },
        }
    }
}

impl SoilModel for StationSoil {
    fn name(&self) -> &'static str {
        "analytic station bed"
    }

    fn step(
        &mut self,
        state: &TrackState,
        bed: &mut Heightfield,
        dt_s: f64,
    ) -> Result<TrackLoad, SoilError> {
        Ok(self.load(state, bed, dt_s))
    }

    fn stations(&self) -> &[StationForce] {
        &self.forces
    }

    fn surface_normal(&self) -> [f64; 3] {
        v64(self.up)
    }
}

/// Marks every bed cell under the belt's ground run with the rigid plate's sinkage there (zero
/// where the run hangs above the surface), keeping it in its pass.
///
/// A ground point under the belt is loaded for the whole time the belt covers it, so the rut it
/// keeps is the deepest the plate reached over that time. Marking only the cells under the
/// station centres (one cell in four to nine) made each station re-load the rut its neighbour
/// had left one station transit earlier (Δs/v ≈ 0.1 s): a delayed stiffness feedback that pumps
/// energy into the heave mode (regenerative chatter), on every soft soil and at any step.
/// Marking only the points the run sinks into ended the pass of a cell whose sample point
/// hung above the surface while a station beside it still bore on it: a flat run bridging a
/// concave slope change (a dune toe) bears on its two end stations only, the sinkage there
/// crossing zero within a cell. That station then met its own cell as a finished rut, on the
/// unloading line of stiffness k_u = 5·p_u/z_u, five times the explicit step's bound (ω·dt
/// ≈ 2.2): its load dropped to zero and back each step, and the track chattered.
fn press_footprint(
    bed: &mut Heightfield,
    pose: &Pose,
    geometry: &TrackGeometry,
    depth: f32,
    up: Vec3,
) {
    let length = geometry.length_m;
    let front = pose.transform_point(Vec3::new((0.5 * length) as f32, 0.0, -depth));
    let rear = pose.transform_point(Vec3::new((-0.5 * length) as f32, 0.0, -depth));
    // Points along the ground run no more than one cell apart in x and in y, so no cell under
    // the belt's centre line is skipped (each mark covers the rows across the belt's width).
    let cell = bed.grid().cell_m;
    let d = (rear - front).as_dvec3();
    let points = (d.x.abs() / cell[0]).max(d.y.abs() / cell[1]).ceil() as usize + 1;
    for k in 0..points {
        let p = front.as_dvec3() + d * (k as f64 / (points - 1) as f64);
        let z = (bed.surface(p.x, p.y).0 - p.z) * f64::from(up.z);
        bed.press(p.x, p.y, geometry.width_m, z.max(0.0));
    }
}
