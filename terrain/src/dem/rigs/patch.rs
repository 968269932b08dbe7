//! A moving DEM soil patch under one track, trading the belt's motion for its load each step.
//!
//! A trough of settled sand follows the track forward; the track's ground run is a rigid
//! belt between two idlers with grousers going round it (see `belt`) whose kinematics the
//! vehicle model imposes each step, and the summed particle force and torque are handed back.
//!
//! The patch, in world coordinates:
//! - a lane of width `width_m` centred on the track's start y, along world x (the track
//!   must run roughly along +x: the drawbar rig and straight runs; a turning track leaves
//!   the lane), with a floor and two side walls (plane walls, particle–particle coefficients,
//!   as the soil bin's), no rear wall (the rut behind the belt is free to slump) and a front
//!   wall that jumps forward as the track advances;
//! - the sand: one pre-settled slab (`slab_m` long, filled once in its own walled bin)
//!   repeated along the lane; recycling appends the same slab in front of the front wall when
//!   the module's front comes within `lead_m` of it (the wall moves to the slab's front) and
//!   removes the particles more than `trail_m` behind its rear. Both faces of a joint were
//!   packed against a wall, so no two particles overlap across it (each centre is at least
//!   its radius from the joint plane); the joint is a slightly looser plane every `slab_m`,
//!   an artefact of the method, the same in the first patch and in the recycled sand;
//! - the belt (see `belt::BeltLoop`): a box between the idler axes (one body: the module's
//!   rigid motion, its surface sliding backward at u along the module's forward axis x̂
//!   wherever that is tangent, u = belt speed), front and rear half-cylinder idlers of radius
//!   `idler_radius_m` turning at u/R, and grousers, one body each, that travel round the
//!   loop at u (translating on the runs, turning with the idlers round them).
//!
//! Time stepping: the vehicle step Δt is sub-stepped at the DEM step (23 sub-steps of
//! 0.17 ms in a 4 ms vehicle step at 15 mm particles); within it the belt moves at constant
//! velocity from the pose it was given (the module's rotation is held over the 4 ms), and the
//! load returned is the mean over the sub-steps: the coupling is explicit, like the analytic
//! station model's.
//!
//! Coarse graining (see `CoarseGraining`): particles `scale` × Table 1's 3 mm, all Table 1
//! coefficients unchanged (Bierwisch et al. 2009). A grouser shorter than a particle (the
//! post vehicle's 3.9 mm against a 30 mm diameter at scale 5) is not resolved: the belt then
//! grips through plate friction (μs = 0.52, Table 1 particle–rubber) and particle
//! interlocking only.

use serde::Serialize;

use super::belt::{BeltLoop, BeltSpec, Stretch};
use super::bench::tiled;
use super::bin::{BinSpec, FILL_FRICTION, SoilBed, equal_volume_surface, fill};
use crate::dem::{CoarseGraining, DemParams, DemWorld, Interaction, RigidBody, Rot3, Shape, V3};
use crate::error::{ParamError, check_range};

/// Index of the front wall among the lane walls' shapes (floor, rear, front, right, left:
/// the soil bin's order, so the settled bed's wall histories carry over).
const FRONT: usize = 2;
/// Index of the (removed) rear wall.
const REAR: usize = 1;
/// How far back the rear wall is parked, m (out of reach: no rear wall).
const PARKED_M: f64 = 1e4;
/// Idler radius of `PatchSpec::for_belt`, m: the sidecars' sprocket pitch radius (0.2 m in
/// every `assets/vehicles/*.tracks.toml`), front idler and rear sprocket taken alike.
pub const IDLER_RADIUS_M: f64 = 0.2;
/// Verlet skin of the patch in minimum particle radii (the soil bin's is
/// `params::SKIN_PER_RADIUS` = 0.3): sand dragged by a 1 m/s belt moves 0.013 R per DEM
/// step at s = 5, so a 0.3 R skin is rebuilt every ~10 steps, this one every ~36 (157
/// rebuilds per simulated second against 500); the longer pair list it keeps costs about
/// what the rebuilds save (64–67 CPU-s per simulated second with 0.3, 0.6 and 1.0 R).
pub const PATCH_SKIN_PER_RADIUS: f64 = 1.0;

/// Fill seed of a patch unless its mission file sets one (`seed`): the one every patch
/// figure in the README was measured with.
pub const DEFAULT_PATCH_SEED: u64 = 11;

/// The sand of a patch, SI units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PatchSpec {
    /// Lane width (y), m.
    pub width_m: f64,
    /// Sand depth, m.
    pub depth_m: f64,
    /// Sand kept ahead of the module's front (the front idler), m.
    pub lead_m: f64,
    /// Sand kept behind the module's rear (the rear idler), m.
    pub trail_m: f64,
    /// Length of a slab, the unit the sand is laid and recycled in, m.
    pub slab_m: f64,
    /// Particle size: Table 1's 3 mm times the scale.
    pub coarse_graining: CoarseGraining,
    /// Settling time of the slab's fill, s (see `BinSpec::settle_s`).
    pub settle_s: f64,
    /// Particle–belt coefficients (Table 1 particle–rubber by default).
    pub belt_interaction: Interaction,
    /// Height of the grouser tips above the sand's equal-volume surface at the start, m (the
    /// vehicle settles onto the soil from there).
    pub start_gap_m: f64,
    /// Radius of the idlers the belt wraps round at both ends of the ground run, m.
    pub idler_radius_m: f64,
    /// Sand kept free ahead of the belt's front and behind its rear (the idlers' far points
    /// along the module's x), m; the sand beyond is held still each vehicle step
    /// (`DemWorld::hold`): it neither moves nor costs its pairs, and its grains bound the
    /// free sand as rigid ones would. Ahead it is the settled slabs the belt has not reached;
    /// behind, the rut it has left, which can no longer slump.
    pub free_m: f64,
    /// Verlet skin in minimum particle radii (see [`PATCH_SKIN_PER_RADIUS`]): only the cost
    /// depends on it (`tests/dem_patch.rs`: a fill and a moving-belt run come out the same
    /// to the bit with 0.3 R and 1.0 R).
    pub skin_per_radius: f64,
    /// Seed of the fill.
    pub seed: u64,
}

/// The size of a patch's lane where a user sets it, m; `None` keeps [`PatchSpec::for_belt`]'s
/// default (0.4 m deep, 0.2 m from each belt edge to its wall, and at least 8 and 6 particle
/// diameters).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct LaneSize {
    /// Sand depth, m: 8 particle diameters ..= 3 m.
    pub depth_m: Option<f64>,
    /// Gap between each belt edge and its side wall, m: 2 particle diameters ..= 3 m.
    pub wall_gap_m: Option<f64>,
    /// Sand kept free ahead of the belt's front and behind its rear, m: 2 particle diameters
    /// ..= 100 m; the sand beyond is held still (see [`PatchSpec::free_m`]).
    pub free_m: Option<f64>,
}

/// Lowest angle of repose of Table 1's sand over the scales measured (27–33°, README: the
/// rolling resistance), deg.
pub const REPOSE_MIN_DEG: f64 = 27.0;

/// Sand kept behind the belt's rear idler in a lane `depth_m` deep, m: at least 0.15 m, and the
/// run of a face slumped to the angle of repose, depth / tan 27°. The lane's rear end is a
/// free face (no wall), which slumps; with the old 0.15 m trail the slump reached under the
/// belt, and the sand under a module 1 m above it fell by 0.9, 7.3 and 18.9 mm in 0.75 s in
/// lanes 0.4, 0.55 and 0.7 m deep at 15 mm grains, by 0.5 mm and −0.4 mm in 0.4 and 0.7 m
/// lanes with a 1.2 m trail (`tests/dem_patch.rs`, `the_laid_sand_does_not_slump_under_the_belt`,
/// with `DEM_SCALE`, `DEM_DEPTH_M`, `DEM_TRAIL_M`).
pub fn trail_for_depth(depth_m: f64) -> f64 {
    (depth_m / REPOSE_MIN_DEG.to_radians().tan()).max(0.15)
}

/// Largest lane depth and wall gap a user may set, m.
const LANE_LIMIT_M: f64 = 3.0;

/// Largest free zone a user may set, m: longer than any lane (the whole lane free).
const FREE_LIMIT_M: f64 = 100.0;

/// Sand kept free ahead of the belt's front and behind its rear by default, m (and at least 4
/// particle diameters). Under the post track at 15 mm grains, against the whole lane free, it
/// changes the tractive force by −2.6 % and +0.4 % and the sinkage by +1.7 % and +1.8 % at
/// slips 0.3 and 0.1 (the packing's own scatter is ±2 % and ±3.5 %), and holds 35 % of the
/// sand still: 1.36–1.41 times less CPU time (README: *The held far field*).
pub const FREE_DEFAULT_M: f64 = 0.2;

/// Most particles a patch may hold: about 3 GB of particle state and neighbour lists, and
/// hours per simulated second at the measured 0.3 µs per particle-step.
pub const MAX_PATCH_PARTICLES: f64 = 5.0e6;

/// Refuses a patch of `spec` over `length_m` of lane with particles of mean radius `r`, m,
/// whose sand would hold more than [`MAX_PATCH_PARTICLES`] (at a solid fraction of 0.6, about
/// the settled Table 1 sand's), before anything is filled.
fn check_particle_count(spec: &PatchSpec, length_m: f64, r: f64) -> Result<(), ParamError> {
    let grain_m3 = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    let count = 0.6 * length_m * spec.width_m * spec.depth_m / grain_m3;
    if count <= MAX_PATCH_PARTICLES {
        return Ok(());
    }
    Err(ParamError {
        owner: "DEM patch".to_string(),
        field: "particle count",
        value: count.round(),
        allowed: format!(
            "at most {MAX_PATCH_PARTICLES} (a coarser scale, or a shallower or narrower lane)"
        ),
    })
}

impl LaneSize {
    /// Checks the set sizes against particles `scale` × 3 mm; the error names `owner`, the
    /// field and its range (the interior fraction of [`equal_volume_surface`] needs 8
    /// diameters of depth, a wall two diameters clear of the belt's edge).
    pub fn validate(&self, owner: &str, scale: f64) -> Result<(), ParamError> {
        let d = 2.0 * CoarseGraining::table1(scale)?.radius();
        // To 0.1 mm, upward past float noise, so that the range reads "0.24", not
        // "0.24000000000000002".
        let diameters = |k: f64| (k * d * 1e4 - 1e-6).ceil() / 1e4;
        if let Some(v) = self.depth_m {
            check_range(
                owner,
                "depth_m",
                v,
                diameters(8.0),
                LANE_LIMIT_M,
                "m (8 diameters up)",
            )?;
        }
        if let Some(v) = self.wall_gap_m {
            check_range(
                owner,
                "wall_gap_m",
                v,
                diameters(2.0),
                LANE_LIMIT_M,
                "m (2 diameters up)",
            )?;
        }
        if let Some(v) = self.free_m {
            check_range(
                owner,
                "free_m",
                v,
                diameters(2.0),
                FREE_LIMIT_M,
                "m (2 diameters up)",
            )?;
        }
        Ok(())
    }
}

impl PatchSpec {
    /// A patch for `belt` with particles `scale` × 3 mm in a lane of `lane`'s size, by
    /// default belt width plus 0.2 m (and at least 6 particle diameters) each side and 0.4 m
    /// deep (at least 8 diameters); the sand more than [`FREE_DEFAULT_M`] (at least 4
    /// diameters) ahead of the belt or behind it held still; 0.25 m lead, a trail of
    /// [`trail_for_depth`], slabs of 8 diameters (at least 0.2 m), idlers of
    /// [`IDLER_RADIUS_M`], the sand's equal-volume
    /// surface starting half a grain radius below the grouser tips. Under the post track the
    /// default lane gives the tractive force and sinkage of one 1.0 m deep to 0.5 % and 3.2 %,
    /// of one 0.4 m from the walls to 5 % and 6.4 % (README: *The lane*).
    pub fn for_belt(belt: &BeltSpec, scale: f64, lane: LaneSize) -> Result<Self, ParamError> {
        lane.validate("DEM patch lane", scale)?;
        let cg = CoarseGraining::table1(scale)?;
        let d = 2.0 * cg.radius();
        let gap = lane.wall_gap_m.unwrap_or((6.0 * d).max(0.2));
        let depth_m = lane.depth_m.unwrap_or((8.0 * d).max(0.4));
        Ok(Self {
            width_m: belt.width_m + 2.0 * gap,
            depth_m,
            lead_m: 0.25,
            trail_m: trail_for_depth(depth_m),
            slab_m: (8.0 * d).max(0.2),
            coarse_graining: cg,
            settle_s: 0.2,
            belt_interaction: Interaction::TABLE1_PARTICLE_RUBBER,
            start_gap_m: 0.5 * cg.radius(),
            idler_radius_m: IDLER_RADIUS_M,
            free_m: lane.free_m.unwrap_or((4.0 * d).max(FREE_DEFAULT_M)),
            skin_per_radius: PATCH_SKIN_PER_RADIUS,
            seed: DEFAULT_PATCH_SEED,
        })
    }

    fn bin(&self) -> BinSpec {
        BinSpec {
            length_m: self.slab_m,
            width_m: self.width_m,
            depth_m: self.depth_m,
            radius_m: self.coarse_graining.radius(),
            radius_spread: 0.1,
            settle_s: self.settle_s,
            fill_friction: FILL_FRICTION,
            seed: self.seed,
        }
    }
}

/// The belt's imposed motion for one vehicle step, world frame, SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeltState {
    /// Middle of the ground run on the belt surface, m.
    pub centre: V3,
    /// Module-to-world rotation.
    pub rotation: Rot3,
    /// Velocity of `centre`, m/s.
    pub velocity: V3,
    /// Module angular velocity, rad/s.
    pub angular_velocity: V3,
    /// Belt speed u (ground run moving backward along the module at u), m/s.
    pub belt_speed_m_s: f64,
}

/// The sand's load on the belt, mean over one vehicle step, world frame, SI units.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct BeltLoad {
    /// Force on the belt, N.
    pub force_n: [f64; 3],
    /// Torque on the belt about the ground-run centre at the step's start, N·m.
    pub torque_nm: [f64; 3],
    /// Force component along the module's forward axis, N (the net tractive force).
    pub tractive_n: f64,
    /// Force component along world up, N (the normal load on level ground).
    pub normal_n: f64,
    /// Depth of the belt surface below the undisturbed sand's equal-volume surface, m.
    pub sinkage_m: f64,
    /// DEM sub-steps taken.
    pub substeps: usize,
    /// Particles held still over the step (see [`PatchSpec::free_m`]).
    pub held: usize,
}

/// A DEM soil patch following one track.
#[derive(Debug, Clone)]
pub struct DemPatch {
    world: DemWorld,
    belt: BeltLoop,
    spec: PatchSpec,
    /// Body ids: the plate, the front and rear idlers, then one per grouser.
    plate_id: usize,
    idler_ids: [usize; 2],
    grouser_ids: std::ops::Range<usize>,
    walls_id: usize,
    /// World x of the front wall, m.
    front_x: f64,
    /// World offset of the lane's origin (rear-right-floor corner of the filled bin), m.
    origin: V3,
    /// The slab template: positions relative to its bin's origin, m, and radii, m.
    slab: Vec<(V3, f64)>,
    /// Undisturbed sand surface (its equal-volume surface), m (world z).
    surface_z: f64,
    /// Belt travel round the loop so far (grouser phase), m.
    phase_m: f64,
    /// Simulated time not yet stepped, s.
    debt_s: f64,
    /// Particles added and removed by recycling.
    recycled: (usize, usize),
    /// Wall clock spent recycling and holding the far field, s.
    recycle_s: f64,
}

impl DemPatch {
    /// Fills a patch for `belt` whose ground run starts centred at `centre` (world, m, the
    /// track along +x): the sand's surface, the datum of sinkage, is its equal-volume surface
    /// ([`equal_volume_surface`] over the lane two mean diameters from its walls), placed
    /// `spec.start_gap_m` below the grouser tips, so that where the belt starts does not
    /// depend on the lane's size, and in grain radii not on the grains (the highest grains
    /// stand 1.1–1.2 R above that surface, so the default half radius starts the tips
    /// 0.6–0.7 R into them, as the old placement did at scale 8; with the tips on the surface
    /// the belt bounced off the scale-8 sand at its first step). Until 24 Dec the mean top of the
    /// highest tenth of the grains was placed a quarter radius below the tips: that level
    /// lies a tenth of the bed's depth into it (after the drawbar rig's 0.75 s rest the belt
    /// stood 33.0 mm deep in a 0.55 m lane's sand, 12.3 mm in a 0.4 m one's, about 7 mm of that
    /// the slump of [`trail_for_depth`]). Fills one slab and lays it along the lane.
    pub fn new(spec: &PatchSpec, belt: BeltSpec, centre: V3) -> Result<Self, ParamError> {
        let belt = BeltLoop::new(belt, spec.idler_radius_m)?;
        let b = &belt.belt;
        check_range(
            "DEM patch",
            "width_m",
            spec.width_m,
            b.width_m,
            10.0,
            "m (at least the belt width)",
        )?;
        check_range("DEM patch", "lead_m", spec.lead_m, 0.0, 10.0, "m")?;
        check_range("DEM patch", "trail_m", spec.trail_m, 0.0, 10.0, "m")?;
        check_range("DEM patch", "free_m", spec.free_m, 0.0, FREE_LIMIT_M, "m")?;
        check_range(
            "DEM patch",
            "skin_per_radius",
            spec.skin_per_radius,
            0.05,
            3.0,
            "minimum radii",
        )?;
        let r = spec.coarse_graining.radius();
        check_range("DEM patch", "particle radius", r, 1e-4, 0.1, "m")?;
        let reach = belt.half_reach_m();
        let needed = spec.trail_m + 2.0 * reach + spec.lead_m;
        let slabs = (needed / spec.slab_m).ceil().max(1.0) as usize;
        check_particle_count(spec, slabs as f64 * spec.slab_m, r)?;
        let slab_bin = spec.bin();
        let r_min = slab_bin.min_radius();
        let params = DemParams {
            skin_m: spec.skin_per_radius * r_min,
            ..DemParams::table1(r_min)?
        };
        let slab_bed = fill(&slab_bin, params)?;
        let slab = slab_particles(&slab_bed);
        let bed = tiled(&slab_bed, slabs, 1)?;
        let d = 2.0 * r;
        let sand_surface = equal_volume_surface(
            &bed.world,
            [2.0 * d, bed.spec.length_m - 2.0 * d],
            [2.0 * d, spec.width_m - 2.0 * d],
        );
        let origin = V3::new(
            centre.x - reach - spec.trail_m,
            centre.y - 0.5 * spec.width_m,
            centre.z - b.grouser_height_m - spec.start_gap_m - sand_surface,
        );
        let mut world = bed.world;
        for p in &mut world.particles.pos {
            *p += origin;
        }
        let walls_id = 0;
        {
            let w = &mut world.bodies[walls_id];
            w.position = origin;
            if let Shape::Plane { point, .. } = &mut w.shapes[REAR] {
                point.x = -PARKED_M;
            }
        }
        let law = world.surface_law(Some(&world.params().material), &spec.belt_interaction)?;
        let body = |shapes: Vec<Shape>| RigidBody::new(centre, shapes, law);
        let plate_id = world.add_body(body(vec![belt.plate()]));
        let [front, rear] = belt.idlers();
        let idler_ids = [
            world.add_body(body(vec![front])),
            world.add_body(body(vec![rear])),
        ];
        let first = world.bodies.len();
        for k in 0..belt.grouser_count() {
            world.add_body(body(belt.grouser(k, 0.0).0));
        }
        let grouser_ids = first..world.bodies.len();
        Ok(Self {
            world,
            belt,
            spec: *spec,
            plate_id,
            idler_ids,
            grouser_ids,
            walls_id,
            front_x: origin.x + slabs as f64 * spec.slab_m,
            origin,
            slab,
            surface_z: origin.z + sand_surface,
            phase_m: 0.0,
            debt_s: 0.0,
            recycled: (0, 0),
            recycle_s: 0.0,
        })
    }

    /// The DEM world (particles in world coordinates; `snapshot` for recorders).
    pub fn world(&self) -> &DemWorld {
        &self.world
    }

    /// The patch's sand and lane.
    pub fn spec(&self) -> &PatchSpec {
        &self.spec
    }

    /// How far the sand reaches behind and ahead of the ground run's centre, m: the belt's
    /// half length and its idler, plus the trail behind, plus the lead and up to one slab
    /// laid early ahead (recycling keeps it within these).
    pub fn reach_m(&self) -> [f64; 2] {
        let reach = self.belt.half_reach_m();
        [
            reach + self.spec.trail_m,
            reach + self.spec.lead_m + self.spec.slab_m,
        ]
    }

    /// Undisturbed sand surface height (the equal-volume surface of the laid sand), m.
    pub fn surface_z(&self) -> f64 {
        self.surface_z
    }

    /// Particles added and removed by recycling so far.
    pub fn recycled(&self) -> (usize, usize) {
        self.recycled
    }

    /// Wall clock spent recycling and holding the far field so far, s.
    pub fn recycle_s(&self) -> f64 {
        self.recycle_s
    }

    /// Appends slabs in front and drops sand behind while the module with its front and
    /// rear ends at `front`/`rear` x (world, m) needs it.
    fn recycle(&mut self, front: f64, rear: f64) -> Result<(), ParamError> {
        let mut changed = false;
        while front + self.spec.lead_m > self.front_x {
            let at = V3::new(self.front_x, self.origin.y, self.origin.z);
            for &(p, r) in &self.slab {
                self.world.add_particle(at + p, V3::ZERO, r)?;
            }
            self.recycled.0 += self.slab.len();
            self.front_x += self.spec.slab_m;
            if let Shape::Plane { point, .. } = &mut self.world.bodies[self.walls_id].shapes[FRONT]
            {
                point.x = self.front_x - self.origin.x;
            }
            changed = true;
        }
        if changed {
            let cut = rear - self.spec.trail_m;
            let keep: Vec<bool> = self
                .world
                .particles
                .pos
                .iter()
                .map(|p| p.x >= cut)
                .collect();
            let removed = keep.iter().filter(|k| !**k).count();
            if removed > 0 {
                self.world.retain_particles(&keep);
                self.recycled.1 += removed;
            }
        }
        Ok(())
    }

    /// Poses every belt body for a DEM step: the module at `centre` with `state`'s rotation
    /// and velocities, the belt `self.phase_m` round its loop at speed `state.belt_speed_m_s`.
    fn pose(&mut self, state: &BeltState, centre: V3) {
        let (rot, v, w) = (state.rotation, state.velocity, state.angular_velocity);
        let u = state.belt_speed_m_s;
        let ex = rot.apply(V3::new(1.0, 0.0, 0.0));
        // Relative to the module, the idlers and the belt on them turn at Ω = u/R about the
        // module's y axis (the ground run, below the axes, moves backward).
        let spin = rot.apply(V3::new(0.0, u / self.belt.idler_radius_m, 0.0));
        // A body turning at Ω about the axis through module point a, referred to the centre:
        // v_c + Ω × (c − a), ω + Ω.
        let turning = |a: V3| (v + spin.cross(rot.apply(a) * -1.0), w + spin);
        let set = |b: &mut RigidBody, (vel, omega): (V3, V3), surface: V3| {
            b.position = centre;
            b.rotation = rot;
            b.velocity = vel;
            b.angular_velocity = omega;
            b.surface_velocity = surface;
        };
        set(&mut self.world.bodies[self.plate_id], (v, w), ex * -u);
        for (id, a) in self.idler_ids.into_iter().zip(self.belt.axes()) {
            set(&mut self.world.bodies[id], turning(a), V3::ZERO);
        }
        for (k, id) in self.grouser_ids.clone().enumerate() {
            let (shapes, at) = self.belt.grouser(k, self.phase_m);
            let motion = match at.stretch {
                // On a run the belt translates backward along its local x at u.
                Stretch::Run => (v - rot.apply(at.rotation.apply(V3::new(u, 0.0, 0.0))), w),
                Stretch::Idler(a) => turning(a),
            };
            let b = &mut self.world.bodies[id];
            set(b, motion, V3::ZERO);
            b.shapes = shapes;
        }
    }

    /// Advances the sand by `dt_s` s of vehicle time with the belt moving as `state` says
    /// and returns the mean load on the belt (zero when `dt_s` is shorter than one DEM step:
    /// the time is carried to the next call).
    pub fn step(&mut self, state: &BeltState, dt_s: f64) -> Result<BeltLoad, ParamError> {
        check_range("DEM patch step", "dt_s", dt_s, 0.0, 1.0, "s")?;
        let ex = state.rotation.apply(V3::new(1.0, 0.0, 0.0));
        let half = ex * self.belt.half_reach_m();
        let t0 = std::time::Instant::now();
        let (front, rear) = ((state.centre + half).x, (state.centre - half).x);
        self.recycle(front, rear)?;
        let (lo, hi) = (rear - self.spec.free_m, front + self.spec.free_m);
        let held = self.world.hold(|p| p.x < lo || p.x > hi);
        self.recycle_s += t0.elapsed().as_secs_f64();
        let dt = self.world.dt();
        self.debt_s += dt_s;
        let n = (self.debt_s / dt + 1e-9).floor() as usize;
        self.debt_s -= n as f64 * dt;
        let (mut force, mut torque) = (V3::ZERO, V3::ZERO);
        for j in 0..n {
            let offset = state.velocity * (j as f64 * dt);
            self.pose(state, state.centre + offset);
            self.world.step();
            self.phase_m += state.belt_speed_m_s * dt;
            for b in &self.world.bodies[self.plate_id..] {
                force += b.force;
                // About the step's starting centre: τ = τ_b + (x_b − x_0) × F.
                torque += b.torque + offset.cross(b.force);
            }
        }
        let k = 1.0 / n.max(1) as f64;
        let (force, torque) = (force * k, torque * k);
        Ok(BeltLoad {
            force_n: force.to_array(),
            torque_nm: torque.to_array(),
            tractive_n: force.dot(ex),
            normal_n: force.z,
            sinkage_m: self.surface_z - state.centre.z,
            substeps: n,
            held,
        })
    }
}

/// A settled slab's particles relative to its bin origin.
fn slab_particles(bed: &SoilBed) -> Vec<(V3, f64)> {
    let p = &bed.world.particles;
    p.pos
        .iter()
        .copied()
        .zip(p.radius.iter().copied())
        .collect()
}
