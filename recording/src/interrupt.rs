//! Ctrl-C: the first interrupt asks running simulations to stop after their current step, so
//! results and recordings are written and closed; a second one exits at once.

use std::sync::atomic::{AtomicBool, Ordering};

static REQUESTED: AtomicBool = AtomicBool::new(false);

/// Installs the SIGINT (and SIGTERM) handler; harmless to call more than once.
pub fn install() {
    // A second installation fails with `MultipleHandlers`: the first handler stays, as wanted.
    let _ = ctrlc::set_handler(|| {
        if REQUESTED.swap(true, Ordering::SeqCst) {
            eprintln!("\ninterrupted again: exiting without closing files");
            std::process::exit(130);
        }
        eprintln!(
            "\ninterrupt: stopping after this step and closing files (Ctrl-C again to abort)"
        );
    });
}

/// Whether an interrupt has arrived.
pub fn requested() -> bool {
    REQUESTED.load(Ordering::Relaxed)
}
