//! Exit statuses of `uatv` (documented in `uatv --help` and the README) and the status each
//! error ends the program with.

use crate::error::Error;

/// The command did what was asked.
pub const SUCCESS: u8 = 0;
/// A simulation diverged, a mission failed with `--fail-on-stall`, a sweep had failed
/// cases, or an output could not be written during the run.
pub const FAILURE: u8 = 1;
/// Bad input: a file, field, flag or output path refused before anything ran.
pub const BAD_INPUT: u8 = 2;
/// Interrupted by SIGINT or SIGTERM; what ran is written and closed (128 + SIGINT).
pub const INTERRUPTED: u8 = 130;
/// Standard output closed by its reader (128 + SIGPIPE, as a shell reports a SIGPIPE death).
pub const BROKEN_PIPE: u8 = 141;

/// The exit status `e` ends `uatv` with.
pub fn status(e: &Error) -> u8 {
    match e {
        Error::Terrain(_)
        | Error::Param(_)
        | Error::Vehicle(_)
        | Error::Io { .. }
        | Error::Parse { .. }
        | Error::Value { .. }
        | Error::Input { .. }
        | Error::Field { .. }
        | Error::Flag { .. }
        | Error::Usage(_)
        | Error::Immobilised { .. }
        | Error::RecordingPath(_) => BAD_INPUT,
        Error::Simulation {
            source: sim::SimError::Stopped { .. },
            ..
        }
        | Error::Run {
            source: sim::SimError::Stopped { .. },
            ..
        } => INTERRUPTED,
        Error::Incomplete(_) if recording::interrupt::requested() => INTERRUPTED,
        Error::BrokenPipe => BROKEN_PIPE,
        Error::Simulation { .. }
        | Error::Run { .. }
        | Error::NoFigure(_)
        | Error::MissionFailed(_)
        | Error::Incomplete(_)
        | Error::Fit(_)
        | Error::Recording(_)
        | Error::Serialize { .. }
        | Error::Plot { .. } => FAILURE,
    }
}
