//! A process-wide request to stop every running solve at its next iteration boundary, as
//! [`super::Status::UserStop`] with the iterate reached. The command line sets it from its
//! Ctrl-C handler (setting it is async-signal-safe: one atomic store); a program embedding
//! stride may set it from its own.

use std::sync::atomic::{AtomicBool, Ordering};

static REQUESTED: AtomicBool = AtomicBool::new(false);

/// Asks every running and future solve to stop at its next iteration boundary.
pub fn request_stop() {
    REQUESTED.store(true, Ordering::SeqCst);
}

/// Whether a stop was requested.
pub fn stop_requested() -> bool {
    REQUESTED.load(Ordering::SeqCst)
}
