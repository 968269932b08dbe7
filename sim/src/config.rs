//! The simulation's numerical settings and their measured accuracy.

use crate::belt::ContactParams;

/// Numerical settings.
///
/// The defaults are chosen for speed at a stated accuracy (measured on the drawbar-pull rig,
/// pre and post, i = 0.05–0.5, against dt = 1 ms, 4 iterations, 20 stations):
/// - dt = 4 ms: the soil forces are explicit and the contact's tangent stiffness is bounded
///   for the step ([`crate::soil::station::contact_stiffness_bound`], ω·dt ≤ 1, and no stiffer
///   than the f32 poses resolve), so every soil runs stably; against 1 ms the steady drawbar
///   pull moves by at most 0.1 % on every preset whose Bekker sinkage the 4 ms toe keeps (not
///   joint-sand, whose micrometres it does not: 99 N, 3.8 %, on pre).
///   The calibrated sand keeps Bekker's sinkage up to 6.9 ms (post,
///   [`crate::soil::station::bekker_step_limit`]) and runs up to 10 ms.
/// - 2 solver iterations: the joints only carry the hull on its four pivots; more iterations
///   change nothing measurable in steady state.
/// - 10 stations per track: each station's mobilisation is the exact mean over a linear
///   shear-displacement profile, so steady drawbar pull does not depend on the station count
///   (5, 10 and 20 agree within 0.05 %); stations only resolve the pressure distribution.
/// - The terramechanics runs once per rapier step in a tight loop over the stations; the
///   pitch damper is a rapier joint motor, so the solver damps the stiff pitch mode implicitly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimConfig {
    /// Fixed step, s.
    pub dt_s: f64,
    /// Rapier velocity-solver iterations per step.
    pub solver_iterations: usize,
    /// Contact stations per track.
    pub stations: usize,
    /// Contact-law constants.
    pub contact: ContactParams,
    /// Damping of each module's pitch relative to the hull, N·m·s/rad.
    pub pitch_damping_nms: f64,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            dt_s: 0.004,
            solver_iterations: 2,
            stations: 10,
            contact: ContactParams::default(),
            pitch_damping_nms: 2.0e3,
        }
    }
}
