//! The single-shoe drag test (paper §3.3): a loaded track shoe dragged through the soil bin.
//!
//! A track shoe with one straight or V-shaped grouser (see `shoe`), loaded vertically, left
//! to settle, accelerated to the shearing speed and dragged through the bin while the soil
//! thrust (the horizontal force resisting the drag) is recorded.
//!
//! The rig, as in the paper's Fig. 16 soil bin: the shoe slides on a vertical rail (free
//! to sink, no pitch, roll or sideways motion) under a dead load W — its mass is W/g, so
//! the load's inertia is that of the counterweights — and a carriage prescribes its
//! horizontal motion. The sinkage is integrated with semi-implicit Euler at the DEM step.

use std::ops::ControlFlow;

use rayon::prelude::*;
use serde::Serialize;

use super::bin::{BinSpec, FILL_FRICTION, SoilBed, bulk_density, fill, gross_bulk_density};
use super::shoe::{ShoePart, ShoeSpec};
use crate::dem::{CoarseGraining, DemParams, DemWorld, FACES, Face, Interaction, RigidBody, V3};
use crate::earth_pressure::rankine_passive_reach;
use crate::error::{ParamError, check_range};

/// The test's timeline and speed (paper §3.3), s and m/s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Timeline {
    /// Settling under load at rest, s (paper: 0–0.6 s).
    pub settle_s: f64,
    /// Linear acceleration to the drag speed, s (paper: 0.6–0.7 s).
    pub accel_s: f64,
    /// Drag speed, m/s (paper: 0.2 m/s).
    pub speed_m_s: f64,
    /// End of the test, s.
    pub end_s: f64,
    /// Start of the window whose mean thrust is the steady value, s (paper: from 1.4 s).
    pub steady_from_s: f64,
    /// Thrust sampling interval (each sample is the mean over it), s.
    pub sample_s: f64,
}

impl Timeline {
    /// The paper's: settle to 0.6 s, accelerate to 0.2 m/s by 0.7 s, drag to 2.0 s and
    /// average from 1.4 s, when the paper's curves have converged.
    pub const PAPER: Timeline = Timeline {
        settle_s: 0.6,
        accel_s: 0.1,
        speed_m_s: 0.2,
        end_s: 2.0,
        steady_from_s: 1.4,
        sample_s: 5e-3,
    };

    /// A compressed timeline for tests and `--quick`: settle 0.2 s (the loaded shoe's
    /// bounce has died out by then), accelerate over 0.05 s, drag to 0.55 s and average
    /// from 0.35 s (0.065 m of travel; the shoe is still digging in, so this mean is a trend
    /// indicator, not the paper's converged value).
    pub const QUICK: Timeline = Timeline {
        settle_s: 0.2,
        accel_s: 0.05,
        speed_m_s: 0.2,
        end_s: 0.55,
        steady_from_s: 0.35,
        sample_s: 5e-3,
    };

    /// Checks every field; the error names it and its allowed range.
    pub fn validate(&self) -> Result<(), ParamError> {
        let o = "drag timeline";
        check_range(o, "settle_s", self.settle_s, 0.0, 100.0, "s")?;
        check_range(o, "accel_s", self.accel_s, 0.0, 100.0, "s")?;
        check_range(o, "speed_m_s", self.speed_m_s, 0.0, 10.0, "m/s")?;
        let moving = self.settle_s + self.accel_s;
        check_range(
            o,
            "steady_from_s",
            self.steady_from_s,
            moving,
            1000.0,
            "s (after the acceleration)",
        )?;
        check_range(
            o,
            "end_s",
            self.end_s,
            self.steady_from_s,
            1000.0,
            "s (after steady_from_s)",
        )?;
        check_range(o, "sample_s", self.sample_s, 1e-6, 1.0, "s")?;
        Ok(())
    }

    /// Prescribed drag speed at time `t`, m/s.
    pub fn speed(&self, t: f64) -> f64 {
        if t <= self.settle_s {
            0.0
        } else if t >= self.settle_s + self.accel_s {
            self.speed_m_s
        } else {
            self.speed_m_s * (t - self.settle_s) / self.accel_s
        }
    }

    /// Distance dragged by time `t`, m (the integral of [`Self::speed`]).
    pub fn distance(&self, t: f64) -> f64 {
        let moving = (t - self.settle_s).max(0.0);
        if moving < self.accel_s {
            0.5 * self.speed_m_s * moving * moving / self.accel_s
        } else {
            self.speed_m_s * (moving - 0.5 * self.accel_s)
        }
    }

    /// Distance dragged by the end, m.
    pub fn travel(&self) -> f64 {
        self.distance(self.end_s)
    }
}

/// One test's record, SI units.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DragRecord {
    /// Sample times from the start of the test (end of each interval), s.
    pub time_s: Vec<f64>,
    /// Soil thrust, the soil's horizontal force against the drag, mean over each interval, N.
    pub thrust_n: Vec<f64>,
    /// Vertical soil reaction, mean over each interval, N.
    pub vertical_n: Vec<f64>,
    /// Sinkage of the grouser tips below the initial surface, m.
    pub sinkage_m: Vec<f64>,
    /// Mean thrust over the steady window, N.
    pub steady_thrust_n: f64,
    /// Standard deviation of the samples in the steady window, N.
    pub steady_thrust_std_n: f64,
    /// Mean vertical reaction over the steady window, N (≈ the load once settled).
    pub steady_vertical_n: f64,
    /// The steady thrust split by the part of the shoe it acts on, N.
    pub steady_thrust_parts: ForceParts,
    /// The steady vertical reaction split by the part of the shoe it acts on, N.
    pub steady_vertical_parts: ForceParts,
}

/// A force on the shoe split by the part of it that the force acts on ([`ShoePart`]), N;
/// the parts sum to the force.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct ForceParts {
    /// On the leading grouser's front faces and the plate's front edge.
    pub leading_n: f64,
    /// On the front faces of the grousers behind the leading one.
    pub inner_fronts_n: f64,
    /// On the rear faces.
    pub rears_n: f64,
    /// On the plate's underside.
    pub plate_underside_n: f64,
    /// On the grouser tips.
    pub tips_n: f64,
    /// On the side faces.
    pub flanks_n: f64,
    /// On the top of the plate.
    pub top_n: f64,
}

impl ForceParts {
    /// The soil thrust (−x) and the vertical reaction (+z) on `shoe` whose shapes carry
    /// `face_force` (as [`RigidBody::face_force`]), each split by part, N.
    fn of(shoe: &ShoeSpec, face_force: &[[V3; FACES]]) -> (Self, Self) {
        const ORDER: [Face; FACES] = [
            Face::NegX,
            Face::PosX,
            Face::NegY,
            Face::PosY,
            Face::NegZ,
            Face::PosZ,
        ];
        let (mut thrust, mut vertical) = (Self::default(), Self::default());
        for (shape, faces) in face_force.iter().enumerate() {
            for (&face, f) in ORDER.iter().zip(faces) {
                let part = shoe.part(shape, face);
                *thrust.slot(part) -= f.x;
                *vertical.slot(part) += f.z;
            }
        }
        (thrust, vertical)
    }

    /// The field of `part`.
    fn slot(&mut self, part: ShoePart) -> &mut f64 {
        match part {
            ShoePart::Leading => &mut self.leading_n,
            ShoePart::InnerFronts => &mut self.inner_fronts_n,
            ShoePart::Rears => &mut self.rears_n,
            ShoePart::PlateUnderside => &mut self.plate_underside_n,
            ShoePart::Tips => &mut self.tips_n,
            ShoePart::Flanks => &mut self.flanks_n,
            ShoePart::Top => &mut self.top_n,
        }
    }

    /// These parts plus `o` times `w`.
    fn plus(self, o: &Self, w: f64) -> Self {
        Self {
            leading_n: self.leading_n + w * o.leading_n,
            inner_fronts_n: self.inner_fronts_n + w * o.inner_fronts_n,
            rears_n: self.rears_n + w * o.rears_n,
            plate_underside_n: self.plate_underside_n + w * o.plate_underside_n,
            tips_n: self.tips_n + w * o.tips_n,
            flanks_n: self.flanks_n + w * o.flanks_n,
            top_n: self.top_n + w * o.top_n,
        }
    }

    /// The mean of `parts`.
    pub fn mean<'a>(parts: impl ExactSizeIterator<Item = &'a ForceParts>) -> Self {
        let w = 1.0 / parts.len().max(1) as f64;
        parts.fold(Self::default(), |acc, p| acc.plus(p, w))
    }

    /// Their sum, N (the whole force).
    pub fn total(&self) -> f64 {
        self.leading_n
            + self.inner_fronts_n
            + self.rears_n
            + self.plate_underside_n
            + self.tips_n
            + self.flanks_n
            + self.top_n
    }
}

/// What a drag test shows an observer after each sample (e.g. a recorder).
#[derive(Debug, Clone, Copy)]
pub struct DragSample<'a> {
    /// Time from the start of the test, s.
    pub time_s: f64,
    /// The bin's particles and the shoe (`world.bodies[shoe]`).
    pub world: &'a DemWorld,
    /// Index of the shoe among `world.bodies`.
    pub shoe: usize,
    /// Soil thrust over the sample, N.
    pub thrust_n: f64,
    /// Vertical soil reaction over the sample, N.
    pub vertical_n: f64,
    /// Sinkage of the grouser tips, m.
    pub sinkage_m: f64,
}

/// Drags `shoe` through a copy of `bed` on `timeline`, the shoe–sand contact having the
/// sand's elastic moduli (the paper gives none for rubber) and `interaction`'s coefficients
/// (Table 1 particle–rubber by default). The shoe starts at the −x end with its grouser tips
/// at the surface; the bin must be long enough for the travel (and for a drag free of the far
/// wall, as long as [`bin_length_for`] makes it).
pub fn drag(
    bed: &SoilBed,
    shoe: &ShoeSpec,
    interaction: &Interaction,
    timeline: &Timeline,
) -> Result<DragRecord, ParamError> {
    drag_observed(bed, shoe, interaction, timeline, &mut |_| {
        ControlFlow::Continue(())
    })
}

/// [`drag`], showing `observe` every sample; when it breaks, the test ends there and the
/// record (and its steady means) covers the samples so far.
pub fn drag_observed(
    bed: &SoilBed,
    shoe: &ShoeSpec,
    interaction: &Interaction,
    timeline: &Timeline,
    observe: &mut dyn FnMut(&DragSample<'_>) -> ControlFlow<()>,
) -> Result<DragRecord, ParamError> {
    shoe.validate()?;
    timeline.validate()?;
    let mut world = bed.world.clone();
    let law = world.surface_law(Some(&world.params().material), interaction)?;
    let margin = 4.0 * bed.spec.radius_m;
    let half_len = 0.5 * shoe.plate_length();
    let x0 = margin + half_len;
    check_range(
        "track shoe",
        "travel_m + shoe length",
        x0 + half_len + timeline.travel() + margin,
        0.0,
        bed.spec.length_m,
        "m (the bin length)",
    )?;
    check_range(
        "track shoe",
        "width_m",
        shoe.width_m,
        0.0,
        bed.spec.width_m - 2.0 * margin,
        "m (bin width less 4 diameters)",
    )?;
    let tip_z = bed.surface_z;
    let z0 = tip_z + shoe.grouser_height_m;
    let id = world.add_body(RigidBody::new(
        V3::new(x0, 0.5 * bed.spec.width_m, z0),
        shoe.shapes(),
        law,
    ));
    let mass = shoe.load_n / crate::GRAVITY;
    let dt = world.dt();
    let per_sample = ((timeline.sample_s / dt).round() as usize).max(1);
    let samples = ((timeline.end_s / dt).ceil() as usize).div_ceil(per_sample);
    let mut rec = DragRecord {
        time_s: Vec::with_capacity(samples),
        thrust_n: Vec::with_capacity(samples),
        vertical_n: Vec::with_capacity(samples),
        sinkage_m: Vec::with_capacity(samples),
        steady_thrust_n: 0.0,
        steady_thrust_std_n: 0.0,
        steady_vertical_n: 0.0,
        steady_thrust_parts: ForceParts::default(),
        steady_vertical_parts: ForceParts::default(),
    };
    let mut vz = 0.0;
    let t0 = world.time();
    let mut steady_parts = (ForceParts::default(), ForceParts::default());
    for _ in 0..samples {
        let (mut fx, mut fz) = (0.0, 0.0);
        let mut parts = (ForceParts::default(), ForceParts::default());
        for _ in 0..per_sample {
            world.step();
            let t = world.time() - t0;
            let b = &mut world.bodies[id];
            fx += b.force.x;
            fz += b.force.z;
            let (thrust, vertical) = ForceParts::of(shoe, &b.face_force);
            parts = (parts.0.plus(&thrust, 1.0), parts.1.plus(&vertical, 1.0));
            if mass > 0.0 {
                vz += dt * (b.force.z - shoe.load_n) / mass;
            }
            b.velocity = V3::new(timeline.speed(t), 0.0, vz);
            b.position += b.velocity * dt;
        }
        let k = per_sample as f64;
        if world.time() - t0 > timeline.steady_from_s {
            steady_parts = (
                steady_parts.0.plus(&parts.0, 1.0 / k),
                steady_parts.1.plus(&parts.1, 1.0 / k),
            );
        }
        rec.time_s.push(world.time() - t0);
        rec.thrust_n.push(-fx / k);
        rec.vertical_n.push(fz / k);
        rec.sinkage_m.push(z0 - world.bodies[id].position.z);
        let flow = observe(&DragSample {
            time_s: world.time() - t0,
            world: &world,
            shoe: id,
            thrust_n: -fx / k,
            vertical_n: fz / k,
            sinkage_m: z0 - world.bodies[id].position.z,
        });
        if flow.is_break() {
            break;
        }
    }
    let steady: Vec<usize> = (0..rec.time_s.len())
        .filter(|&i| rec.time_s[i] > timeline.steady_from_s)
        .collect();
    let n = steady.len().max(1) as f64;
    let mean = |v: &[f64]| steady.iter().map(|&i| v[i]).sum::<f64>() / n;
    rec.steady_thrust_n = mean(&rec.thrust_n);
    rec.steady_vertical_n = mean(&rec.vertical_n);
    rec.steady_thrust_parts = ForceParts::default().plus(&steady_parts.0, 1.0 / n);
    rec.steady_vertical_parts = ForceParts::default().plus(&steady_parts.1, 1.0 / n);
    let m = rec.steady_thrust_n;
    rec.steady_thrust_std_n = (steady
        .iter()
        .map(|&i| (rec.thrust_n[i] - m).powi(2))
        .sum::<f64>()
        / n)
        .sqrt();
    Ok(rec)
}

/// Peak friction angle of the Table 1 sand, rad: 40.4°, the direct shear box's peak at scale
/// 2.5 (in `assets/soils/dem-sand.toml`'s provenance), the steepest the sand fails at.
const TABLE1_PEAK_FRICTION_RAD: f64 = 40.4 * std::f64::consts::PI / 180.0;

/// Bin length a drag of a plate `plate_length_m` long needs on `timeline`, m: four particle
/// radii behind the plate at the start, its travel, and ahead of it at the end the reach of a
/// Rankine passive wedge as deep as the bin (no failure in the bin reaches further). A shorter
/// clearance ahead lets the far wall prop the sand the plate pushes: at scale 2.5 the 300 mm
/// Table 2 plate (15 mm grousers, 100 mm apart, 1000 N) draws 767 N with 30 mm ahead, 703 N
/// with 60 mm and 562–609 N from 100 to 300 mm (`tests/dem_bin_clearance.rs`).
pub fn bin_length_for(bin: &BinSpec, plate_length_m: f64, timeline: &Timeline) -> f64 {
    4.0 * bin.radius_m
        + plate_length_m
        + timeline.travel()
        + rankine_passive_reach(bin.depth_m, TABLE1_PEAK_FRICTION_RAD)
}

/// Coarse graining of [`DragTest::quick`]'s particles (7.5 mm).
pub const QUICK_SCALE: f64 = 2.5;

/// A soil-bin drag campaign: one bin, one timeline, many shoes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DragTest {
    /// The bin and its filling.
    pub bin: BinSpec,
    /// The timeline of every drag.
    pub timeline: Timeline,
    /// Particle–shoe coefficients.
    pub shoe_interaction: Interaction,
    /// The coarse graining of the particles.
    pub coarse_graining: CoarseGraining,
}

impl DragTest {
    /// The paper's bin (2.5 × 1 × 0.2 m) and timeline with particles `scale` times the
    /// Table 1 radius (scale 1 is the paper's 3 mm: about 2.7 million particles).
    pub fn paper(scale: f64) -> Result<Self, ParamError> {
        let cg = CoarseGraining::table1(scale)?;
        Ok(Self {
            bin: BinSpec {
                length_m: 2.5,
                width_m: 1.0,
                depth_m: 0.2,
                radius_m: cg.radius(),
                radius_spread: 0.1,
                settle_s: 0.3,
                fill_friction: FILL_FRICTION,
                seed: 1,
            },
            timeline: Timeline::PAPER,
            shoe_interaction: Interaction::TABLE1_PARTICLE_RUBBER,
            coarse_graining: cg,
        })
    }

    /// The quick test: 7.5 mm particles (scale [`QUICK_SCALE`]) in a 0.4 × 0.34 × 0.1 m bin
    /// (about 4,600 particles), wide enough for a 280 mm shoe and lengthened for long shoes
    /// by [`Self::run`], on the quick timeline.
    pub fn quick() -> Self {
        Self::quick_bin(CoarseGraining {
            reference_radius_m: 3e-3,
            scale: QUICK_SCALE,
        })
    }

    /// The quick bin and timeline with particles `scale` times Table 1's 3 mm radius: finer
    /// grains resolve closely spaced grousers, at a cost growing about as scale⁻⁴.
    pub fn quick_at(scale: f64) -> Result<Self, ParamError> {
        Ok(Self::quick_bin(CoarseGraining::table1(scale)?))
    }

    fn quick_bin(cg: CoarseGraining) -> Self {
        Self {
            bin: BinSpec {
                length_m: 0.4,
                width_m: 0.34,
                depth_m: 0.1,
                radius_m: cg.radius(),
                radius_spread: 0.1,
                settle_s: 0.2,
                fill_friction: FILL_FRICTION,
                seed: 1,
            },
            timeline: Timeline::QUICK,
            shoe_interaction: Interaction::TABLE1_PARTICLE_RUBBER,
            coarse_graining: cg,
        }
    }

    /// The test with its bin lengthened where needed to hold the longest of `shoes`, its
    /// travel, four particle radii behind and the passive wedge ahead ([`bin_length_for`]).
    pub fn with_room_for(mut self, shoes: &[ShoeSpec]) -> Self {
        let longest = shoes.iter().map(|s| s.plate_length()).fold(0.0, f64::max);
        self.bin.length_m =
            self.bin
                .length_m
                .max(bin_length_for(&self.bin, longest, &self.timeline));
        self
    }

    /// Fills the bin once (Table 1 sand at this coarse graining).
    pub fn prepare(&self) -> Result<SoilBed, ParamError> {
        fill(&self.bin, DemParams::table1(self.bin.min_radius())?)
    }

    /// Fills the bin, lengthened where needed ([`Self::with_room_for`]), and drags each shoe
    /// through a fresh copy of it, the shoes in parallel
    /// (each drag is independent of the thread count, so the results are those of one
    /// thread).
    pub fn run(&self, shoes: &[ShoeSpec]) -> Result<DragCampaign, ParamError> {
        let test = self.with_room_for(shoes);
        let bed = test.prepare()?;
        let records = shoes
            .par_iter()
            .map(|s| drag(&bed, s, &test.shoe_interaction, &test.timeline))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(campaign(&bed, records))
    }

    /// [`Self::run`], showing `observe` every sample with the index of the shoe in `shoes`;
    /// when it breaks, that shoe's test ends there (see [`drag_observed`]) and the campaign
    /// holds the shoes tested so far.
    pub fn run_observed(
        &self,
        shoes: &[ShoeSpec],
        observe: &mut dyn FnMut(usize, &DragSample<'_>) -> ControlFlow<()>,
    ) -> Result<DragCampaign, ParamError> {
        let test = self.with_room_for(shoes);
        let bed = test.prepare()?;
        let mut records = Vec::with_capacity(shoes.len());
        let mut stopped = false;
        for (k, s) in shoes.iter().enumerate() {
            let mut watch = |d: &DragSample<'_>| {
                let flow = observe(k, d);
                stopped |= flow.is_break();
                flow
            };
            let interaction = &test.shoe_interaction;
            records.push(drag_observed(
                &bed,
                s,
                interaction,
                &test.timeline,
                &mut watch,
            )?);
            if stopped {
                break;
            }
        }
        Ok(campaign(&bed, records))
    }
}

/// The campaign of `records` dragged through copies of `bed`.
fn campaign(bed: &SoilBed, records: Vec<DragRecord>) -> DragCampaign {
    DragCampaign {
        particles: bed.world.particles.len(),
        bulk_density_kg_m3: bulk_density(bed),
        gross_bulk_density_kg_m3: gross_bulk_density(bed),
        time_step_s: bed.world.dt(),
        records,
    }
}

/// The results of a campaign.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DragCampaign {
    /// Particles in the bin.
    pub particles: usize,
    /// Interior bulk density of the settled bed, kg/m³.
    pub bulk_density_kg_m3: f64,
    /// Wall-inclusive bulk density (all sand over bin area × surface height), kg/m³.
    pub gross_bulk_density_kg_m3: f64,
    /// DEM time step, s.
    pub time_step_s: f64,
    /// One record per shoe, in order.
    pub records: Vec<DragRecord>,
}
