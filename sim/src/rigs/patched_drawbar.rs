//! The drawbar-pull rig with one track on a DEM patch ([`crate::soil::dem_patch`]), the other
//! three on the analytic station bed: the general rig ([`drawbar_point`]) with a patch model,
//! reported as the patched track against its analytic side partner on the same run.

use vehicle_models::Track;

use super::{DrawbarPoint, Setup, drawbar_point};
use crate::error::SimError;
use crate::observer::Observer;
use crate::soil::TrackSoils;
use crate::soil::dem_patch::DemPatchOptions;
use crate::soil::shared::SharedSoil;

/// One drawbar-pull point with one track on a DEM patch, and the comparison it is for (means
/// over the measuring window; serialised without the rig's point).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PatchedDrawbarPoint {
    /// The rig's point (whole vehicle, per-track mean), as [`drawbar_point`] reports it.
    #[serde(skip)]
    pub point: DrawbarPoint,
    /// Commanded slip.
    pub slip: f64,
    /// The track on the patch.
    pub track: Track,
    /// Coarse-graining scale of the patch: particle radius over Table 1's 3 mm.
    pub scale: f64,
    /// Fill seed of the patch.
    pub seed: u64,
    /// Mean tractive force of the patched track, N.
    pub patch_tractive_n: f64,
    /// The analytic track compared: its side partner ([`Track::side_partner`]).
    pub analytic_track: Track,
    /// Mean tractive force of the analytic track, N.
    pub analytic_tractive_n: f64,
    /// Mean normal load of the patched track, N.
    pub patch_normal_n: f64,
    /// Mean normal load of the compared analytic track, N.
    pub analytic_normal_n: f64,
    /// Mean sinkage of the patched track, m.
    pub patch_sinkage_m: f64,
    /// Mean sinkage of the compared analytic track, m.
    pub analytic_sinkage_m: f64,
    /// Sand depth of the patch's lane, m.
    pub lane_depth_m: f64,
    /// Width of the patch's lane, wall to wall, m.
    pub lane_width_m: f64,
    /// Sand kept free ahead of the belt's front and behind its rear, m (beyond it, held still).
    pub free_m: f64,
    /// Particles in the patch at the end.
    pub particles: usize,
    /// Of them, held still at the end (the far field beyond `free_m`).
    pub held_particles: usize,
    /// DEM sub-steps per vehicle step.
    pub substeps: usize,
}

/// [`drawbar_point`] with every track on the analytic bed, or with `patch` the patched point
/// ([`PatchedDrawbarPoint`]: track `patch.track` on a DEM patch of `patch.scale` × 3 mm
/// particles laid under it at [`Setup::ground_run_start`], compared with the analytic track at
/// the other end of the same side, fl ↔ rl, fr ↔ rr), which is also reported to `observer` as
/// an event.
pub fn drawbar_point_with(
    setup: &Setup,
    slip: f64,
    belt_speed: f64,
    settle_s: f64,
    measure_s: f64,
    patch: Option<&DemPatchOptions>,
    observer: &mut dyn Observer,
) -> Result<(DrawbarPoint, Option<PatchedDrawbarPoint>), SimError> {
    let Some(o) = patch else {
        let point = drawbar_point(
            setup,
            TrackSoils::analytic(),
            slip,
            belt_speed,
            settle_s,
            measure_s,
            observer,
        )?;
        return Ok((point, None));
    };
    let t0 = std::time::Instant::now();
    let track = o.track;
    let shared = SharedSoil::new(o.model(
        &setup.geometry,
        setup.vehicle.sidecar.drivetrain.sprocket_radius_m,
        setup.ground_run_start(track),
    )?);
    let soils = TrackSoils::analytic().with(track, Box::new(shared.clone()));
    let point = drawbar_point(
        setup, soils, slip, belt_speed, settle_s, measure_s, observer,
    )?;
    let (particles, held_particles, substeps, lane) = shared.with(|s| {
        let spec = s.patch.spec();
        (
            s.patch.world().particles.len(),
            s.held,
            s.substeps,
            [spec.depth_m, spec.width_m, spec.free_m],
        )
    });
    let analytic = track.side_partner();
    let (p, a) = (point.tracks[track], point.tracks[analytic]);
    let patched = PatchedDrawbarPoint {
        point,
        slip,
        track,
        scale: o.scale,
        seed: o.seed,
        patch_tractive_n: p.tractive_n,
        analytic_track: analytic,
        analytic_tractive_n: a.tractive_n,
        patch_normal_n: p.normal_n,
        analytic_normal_n: a.normal_n,
        patch_sinkage_m: p.sinkage_m,
        analytic_sinkage_m: a.sinkage_m,
        lane_depth_m: lane[0],
        lane_width_m: lane[1],
        free_m: lane[2],
        particles,
        held_particles,
        substeps,
    };
    let text = format!(
        "slip {slip}: DEM-patched track {track} tractive {:.0} N (normal {:.0} N, sinkage \
         {:.1} mm), analytic track {analytic} tractive {:.0} N (normal {:.0} N); lane {:.2} m \
         deep, {:.2} m wide, {particles} particles ({held_particles} held beyond {:.2} m), \
         {substeps} DEM sub-steps per step, {:.1} s wall",
        p.tractive_n,
        p.normal_n,
        p.sinkage_m * 1e3,
        a.tractive_n,
        a.normal_n,
        lane[0],
        lane[1],
        lane[2],
        t0.elapsed().as_secs_f64()
    );
    observer.event(settle_s + measure_s, &text);
    Ok((point, Some(patched)))
}
