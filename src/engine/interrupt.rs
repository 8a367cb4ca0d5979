//! The process-wide interrupt request (Ctrl-C, SIGINT): the handler only sets a flag; long loops
//! (the run loop, particle-factory fills, world set-up) poll it and stop cleanly, so a run writes
//! its checkpoint and a fill ends with an error instead of finishing first. A second Ctrl-C ends
//! the process at once with status 130.

use crate::{Result, SandfishError};
use std::sync::Once;
use std::sync::atomic::{AtomicBool, Ordering};

/// Exit status of a process stopped by SIGINT: 128 + 2, what a shell reports.
pub const INTERRUPTED_STATUS: u8 = 130;

static REQUESTED: AtomicBool = AtomicBool::new(false);
static INSTALL: Once = Once::new();

/// The flag the Ctrl-C handler sets.
pub fn flag() -> &'static AtomicBool {
    &REQUESTED
}

/// Whether an interrupt has been requested.
pub fn requested() -> bool {
    REQUESTED.load(Ordering::Relaxed)
}

/// Installs the Ctrl-C handler once per process (later calls do nothing). Until it is installed,
/// SIGINT ends the process at once, as for any program.
pub fn install_handler() -> Result<()> {
    let mut outcome = Ok(());
    INSTALL.call_once(|| {
        outcome = ctrlc::set_handler(|| {
            if REQUESTED.swap(true, Ordering::Relaxed) {
                std::process::exit(i32::from(INTERRUPTED_STATUS));
            }
        })
        .map_err(|e| SandfishError::Simulation {
            message: format!("cannot install the Ctrl-C handler: {e}"),
        });
    });
    outcome
}

/// `Err` naming `phase` if an interrupt has been requested, for loops that cannot checkpoint.
pub fn check(phase: &str) -> Result<()> {
    if requested() {
        Err(SandfishError::Simulation {
            message: format!("interrupted during {phase}"),
        })
    } else {
        Ok(())
    }
}
