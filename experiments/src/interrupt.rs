//! Ctrl-C: the first press asks the work to stop and keep what it has, the second ends the
//! process at once.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Once;

/// Set by the first Ctrl-C; solvers and the runner read it.
pub static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Install the handler (once per process) and return the flag it sets.
pub fn install() -> &'static AtomicBool {
    static INSTALL: Once = Once::new();
    INSTALL.call_once(|| {
        let installed = ctrlc::set_handler(|| {
            if INTERRUPTED.swap(true, Ordering::SeqCst) {
                eprintln!("\ninterrupted again: quitting at once");
                std::process::exit(130);
            }
            eprintln!(
                "\ninterrupted: stopping and keeping what is done (Ctrl-C again quits at once)"
            );
        });
        if let Err(e) = installed {
            // Without a handler, Ctrl-C ends the process as it would anyway.
            eprintln!("warning: Ctrl-C handler not installed: {e}");
        }
    });
    &INTERRUPTED
}
