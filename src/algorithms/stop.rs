//! A stop request that a program embedding stride raises and clears around its own calls —
//! the Python package turns Ctrl-C into `KeyboardInterrupt` this way and then goes on solving.
//!
//! [`crate::solve::interrupt`] is the command line's: process-wide and never cleared, since the
//! command exits after an interrupt. This one is cleared by its [`Watch`]: while at least one
//! watch is alive, every solve started through [`super::solve_controlled`] (and so every solve
//! of the AMPL driver, the gait, the paper and the benchmark runner) checks the request at each
//! iterate and ends as [`Status::UserStop`](crate::solve::Status::UserStop) once it is raised.
//! Without a watch, solves run exactly as before: no callback is added.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

static WATCHES: AtomicUsize = AtomicUsize::new(0);
static REQUESTED: AtomicBool = AtomicBool::new(false);

/// Arms the stop request while it lives; the last watch dropped clears a raised request.
#[derive(Debug)]
pub struct Watch(());

impl Watch {
    /// Arms the request (watches nest: several threads may each hold one).
    pub fn new() -> Self {
        WATCHES.fetch_add(1, Ordering::SeqCst);
        Watch(())
    }
}

impl Default for Watch {
    fn default() -> Self {
        Self::new()
    }
}

impl Drop for Watch {
    fn drop(&mut self) {
        if WATCHES.fetch_sub(1, Ordering::SeqCst) == 1 {
            REQUESTED.store(false, Ordering::SeqCst);
        }
    }
}

/// Asks every watched solve to stop at its next iterate. Async-signal-safe (one atomic
/// store), so a signal handler may call it.
pub fn request() {
    REQUESTED.store(true, Ordering::SeqCst);
}

/// Whether a stop was requested since the watches were armed.
pub fn requested() -> bool {
    REQUESTED.load(Ordering::SeqCst)
}

/// Whether any watch is alive.
pub(super) fn armed() -> bool {
    WATCHES.load(Ordering::SeqCst) > 0
}
