//! SIGINT and SIGTERM end a run at the next step boundary: the runner writes the last
//! snapshot and `run.json` (status "interrupted") and the command exits with 128 + the
//! signal (130, 143). A second signal while the first is handled ends the process at once
//! (exit 1), for a run whose last write hangs.

use signal_hook::consts::{SIGINT, SIGTERM};
use signal_hook::flag;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize};

/// The stop request the runner polls, set to the signal's number when one arrives; None
/// (with a warning) where the handlers cannot be installed, and the signals then act as
/// they do by default.
pub fn on_signals() -> Option<Arc<AtomicUsize>> {
    let stop = Arc::new(AtomicUsize::new(0));
    let seen = Arc::new(AtomicBool::new(false));
    for sig in [SIGINT, SIGTERM] {
        let installed = flag::register_conditional_shutdown(sig, 1, Arc::clone(&seen))
            .and_then(|_| flag::register(sig, Arc::clone(&seen)))
            .and_then(|_| flag::register_usize(sig, Arc::clone(&stop), sig as usize));
        if let Err(e) = installed {
            eprintln!("warning: no clean stop on signal {sig}: {e}");
            return None;
        }
    }
    Some(stop)
}
