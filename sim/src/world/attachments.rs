//! What the hull carries or is held by: water (buoyancy and drag), the propulsor, the towed
//! pipeline and the drawbar rig's carriage, with the positioning that goes with them.

use glam::Vec3;
use rapier3d::prelude::*;

use super::Sim;
use crate::pipeline::{Pipeline, PipelineError, PipelineNumerics, PipelineSpec};
use crate::water::{BoxHull, Propulsor, Water};

/// The hull in water: its buoyant box, the water, and an optional propulsor with its command.
pub(super) struct Afloat {
    pub(super) water: Water,
    hull: BoxHull,
    propulsor: Option<Propulsor>,
    command: f64,
}

impl Sim {
    /// Puts the hull in `water`: each step the box `hull` (centred on the hull body's origin,
    /// axes along the hull's) carries buoyancy and drag (`BoxHull::apply`). The track modules
    /// are not buoyant. Water assumes vertical gravity, so use it with `slope_rad` = 0 (a
    /// shaped bed gives the slope).
    pub fn with_water(mut self, water: Water, hull: BoxHull) -> Self {
        self.afloat = Some(Afloat {
            water,
            hull,
            propulsor: None,
            command: 0.0,
        });
        self
    }

    /// Fits `propulsor` to the hull; it thrusts while the hull is afloat (`Propulsor::apply`
    /// with buoyancy over the whole vehicle's weight). Without water it never thrusts.
    pub fn with_propulsor(mut self, propulsor: Propulsor) -> Self {
        if let Some(a) = &mut self.afloat {
            a.propulsor = Some(propulsor);
        }
        self
    }

    /// Sets the propulsor command, clamped to [−1, 1] by the propulsor's thrust law.
    pub fn command_propulsor(&mut self, command: f64) {
        if let Some(a) = &mut self.afloat {
            a.command = command;
        }
    }

    /// Builds a towed pipeline back (−x of the hull, horizontally) from `hitch_m` (m, hull
    /// frame), laid on the bed (its axis a radius above the surface) or, where there is water
    /// over it, at the water level ([`Pipeline::build_laid`]), and hitches its front end there.
    /// Call after [`Sim::with_water`] so the pipe is laid afloat where it floats.
    pub fn with_pipeline(
        mut self,
        spec: PipelineSpec,
        numerics: PipelineNumerics,
        hitch_m: [f64; 3],
    ) -> Result<Self, PipelineError> {
        let pose = *self.world.bodies[self.hull].position();
        let front = pose.transform_point(Vec3::from(hitch_m.map(|v| v as f32)));
        let trailing = pose.rotation * Vec3::NEG_X;
        let r = 0.5 * spec.outer_diameter_m;
        let level = self
            .afloat
            .as_ref()
            .map_or(f64::NEG_INFINITY, |a| a.water.level_m);
        let bed = &self.bed;
        let mut pipeline = Pipeline::build_laid(
            spec,
            numerics,
            &mut self.world.bodies,
            &mut self.world.impulse_joints,
            front.as_dvec3(),
            trailing.as_dvec3(),
            &|x, y| (bed.surface(x, y).0 + r).max(level),
        )?;
        pipeline.hitch(self.hull, hitch_m);
        self.pipeline = Some(pipeline);
        Ok(self)
    }

    /// The towed pipeline, if any.
    pub fn pipeline(&self) -> Option<&Pipeline> {
        self.pipeline.as_ref()
    }

    /// Raises every body of the vehicle and its pipeline by `dz_m`, m (to start afloat over a
    /// deep bed: `new` spawns on the bed).
    pub fn lift(&mut self, dz_m: f64) {
        let dz = Vec3::new(0.0, 0.0, dz_m as f32);
        let segments = self
            .pipeline
            .iter()
            .flat_map(|p| p.segments().iter().copied());
        let handles: Vec<_> = std::iter::once(self.hull)
            .chain(self.tracks.iter().map(|t| t.handle))
            .chain(segments)
            .collect();
        for h in handles {
            let rb = &mut self.world.bodies[h];
            let at = rb.translation();
            rb.set_translation(at + dz, true);
        }
    }

    /// Tows the hull by a dynamometer that holds its ground-level hitch (under the hull
    /// origin) at forward speed `speed_m_s`, m/s: a joint locking only the x translation to
    /// a kinematic carriage, so the rig carries no weight and, at ground level, no pitching moment.
    pub fn attach_rig(&mut self, speed_m_s: f64) {
        let hitch_local = Vec3::new(0.0, 0.0, -self.ground_depth);
        let hitch = self.world.bodies[self.hull]
            .position()
            .transform_point(hitch_local);
        let carriage = self.world.insert_body(
            RigidBodyBuilder::kinematic_velocity_based()
                .translation(hitch)
                .linvel(Vec3::new(speed_m_s as f32, 0.0, 0.0)),
        );
        let joint = GenericJointBuilder::new(JointAxesMask::LIN_X)
            .local_anchor1(hitch_local)
            .local_anchor2(Vec3::ZERO);
        self.world.insert_impulse_joint(self.hull, carriage, joint);
        self.rig = Some(carriage);
        // Start the vehicle at the carriage speed so the run begins near steady state.
        self.set_body_speed(speed_m_s);
    }

    /// Water and pipeline loads on the hull for this step (nothing without either, so a dry
    /// untowed run is unchanged). The hull's forces are cleared first: the water and the hitch
    /// only add to them.
    pub(super) fn hull_loads(&mut self) {
        if self.afloat.is_none() && self.pipeline.is_none() {
            return;
        }
        let rb = &mut self.world.bodies[self.hull];
        rb.reset_forces(true);
        rb.reset_torques(true);
        let (mut buoyancy, mut thrust) = (0.0, 0.0);
        if let Some(a) = &self.afloat {
            buoyancy = a.hull.apply(rb, &a.water).buoyancy_n;
            if let Some(p) = &a.propulsor {
                thrust = p.apply(rb, a.command, buoyancy / self.weight_n);
            }
        }
        self.sample.buoyancy_n = buoyancy;
        self.sample.thrust_n = thrust;
        if let Some(p) = &mut self.pipeline {
            let bed = &self.bed;
            let water = self.afloat.as_ref().map(|a| &a.water);
            let loads = p.apply_forces(&mut self.world.bodies, water, &|x, y| bed.surface(x, y).0);
            self.sample.hitch_tension_n = loads.hitch_tension_n;
        }
    }
}
