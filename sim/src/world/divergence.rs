//! The checks that stop a run whose step has gone unstable: non-finite state, runaway speed
//! or spin, a track bouncing off the soil, sustained load chatter.

use super::{Sim, TrackBody};
use crate::error::SimError;
use crate::scene::v32;

/// Speed above which the state is taken as runaway, m/s (the vehicle tops out near 2 m/s).
const RUNAWAY_SPEED_M_S: f32 = 50.0;
/// Speed of a track in soil contact along the surface normal under it, beyond the free-fall
/// speed √(2·g·z) over the deepest sinkage z of the four tracks, taken as a numerical bounce, m/s.
///
/// A track that sinks legitimately into softer soil (a step from wet to dry sand, 0.5 → 31 mm)
/// can at most fall through the sinkage (its own, or a partner's that carries the hull down),
/// the soil only slowing it, so it moves along the
/// normal slower than √(2·g·z); the margin covers the geometric part (a track running at
/// 1 m/s over a 14° crest moves 0.24 m/s off the surface plane under its centre while it
/// pitches over). An unstable step pumps energy into the stiff contact and throws the track
/// off the soil much faster. Tracks out of contact (afloat, airborne) are not checked: there
/// is no soil to bounce on, and the runaway limits still apply.
const BOUNCE_SPEED_M_S: f64 = 0.2;
/// Weight of the newest step in the moving average of normal-load changes (≈ 1/200 steps,
/// long enough that start-up transients average out and only sustained chatter remains).
const CHATTER_SMOOTHING: f64 = 0.005;
/// Mean step-to-step change of a track's normal load, as a fraction of its weight share, taken
/// as an unstable step: a stable run changes it by well under 1 % per step, an unstable one by
/// tens of per cent as the stiff contact pumps energy into the bounce.
const CHATTER_LIMIT: f64 = 0.05;
/// Spin rate taken as runaway, rad/s.
const RUNAWAY_SPIN_RAD_S: f32 = 10.0;

impl TrackBody {
    /// Updates the chatter average with this step's normal load, the track's weight share
    /// being `track_weight_n`, N.
    pub(super) fn note_normal_load(&mut self, track_weight_n: f64) {
        let change = (self.sample.normal_n - self.previous_normal).abs() / track_weight_n;
        self.chatter += CHATTER_SMOOTHING * (change - self.chatter);
        self.previous_normal = self.sample.normal_n;
    }
}

impl Sim {
    /// Divergence checks after a step: non-finite state, runaway speed or spin of any body, a
    /// track in soil contact bouncing along the surface normal faster than falling through its
    /// sinkage allows ([`BOUNCE_SPEED_M_S`]), sustained load chatter ([`CHATTER_LIMIT`]).
    pub(super) fn check(&self) -> Result<(), SimError> {
        for (name, h) in std::iter::once(("hull", self.hull))
            .chain(self.tracks.iter().map(|t| (t.track.label(), t.handle)))
        {
            let rb = &self.world.bodies[h];
            let bad = |what: &str| SimError::Diverged {
                time_s: self.time_s,
                what: format!("{name} {what}"),
            };
            if !(rb.translation().is_finite() && rb.linvel().is_finite() && rb.angvel().is_finite())
            {
                return Err(bad("state is not finite"));
            }
            let (v, w) = (rb.linvel(), rb.angvel().length());
            if v.length() > RUNAWAY_SPEED_M_S || w > RUNAWAY_SPIN_RAD_S {
                return Err(bad(&format!(
                    "runs away (speed {:.2} m/s, spin {:.2} rad/s): a numerical blow-up",
                    v.length(),
                    w
                )));
            }
        }
        // The tracks hang from one hull, which a partner sinking into soft soil carries down with
        // it: a track can fall through the deepest sinkage of the four (a track on a DEM patch,
        // whose own sinkage from the patch surface is still ≤ 0, rides down with the hull as the
        // analytic tracks settle 0.1 m into dem-sand at 0.2 m/s).
        let deepest = self
            .tracks
            .iter()
            .filter(|t| t.sample.normal_n > 0.0)
            .map(|t| t.sample.sinkage_m)
            .fold(0.0_f64, f64::max);
        for t in &self.tracks {
            if t.sample.normal_n <= 0.0 {
                continue;
            }
            let up = v32(t.soil.surface_normal());
            let v_normal = f64::from(self.world.bodies[t.handle].linvel().dot(up));
            let fall = (2.0 * terrain::GRAVITY * deepest).sqrt();
            if v_normal.abs() > BOUNCE_SPEED_M_S + fall {
                return Err(SimError::Diverged {
                    time_s: self.time_s,
                    what: format!(
                        "track {} runs away: it bounces at {v_normal:.2} m/s along the surface \
                         normal, beyond {BOUNCE_SPEED_M_S} m/s + the free-fall speed {fall:.2} m/s \
                         over the deepest track sinkage, {:.1} mm (its own {:.1} mm)",
                        t.track,
                        deepest * 1e3,
                        t.sample.sinkage_m * 1e3
                    ),
                });
            }
        }
        for t in &self.tracks {
            if t.chatter > CHATTER_LIMIT {
                return Err(SimError::Diverged {
                    time_s: self.time_s,
                    what: format!(
                        "track {}'s normal load chatters ({:.0} % of its weight per step on \
                         average)",
                        t.track,
                        t.chatter * 100.0
                    ),
                });
            }
        }
        Ok(())
    }
}
