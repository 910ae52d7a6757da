//! What the framework keeps while an algorithm runs: the clock and the limits (`max_iter`,
//! `max_wall_time`), the user's callback, the log destination and the warm start. An algorithm
//! asks its [`Session`] whether a limit is reached and hands it every iterate; it never reads
//! these settings itself, so every algorithm stops and reports the same way.

use super::callback::{Callback, Flow, Snapshot};
use super::settings::Settings;
use super::status::Status;
use super::warm_start::WarmStart;
use std::io::Write;
use std::time::Instant;

/// The framework's side of a running solve.
pub struct Session<'c> {
    started: Instant,
    max_iter: usize,
    max_wall_time: f64,
    callback: Option<&'c mut Callback<'c>>,
    out: Out<'c>,
    warm_start: Option<&'c WarmStart>,
}

/// The log destination: the caller's writer, or standard output.
enum Out<'c> {
    Given(&'c mut dyn Write),
    Stdout(std::io::Stdout),
}

impl<'c> Session<'c> {
    /// A session started now, with the limits of `settings`, logging to `out` (`None`:
    /// standard output).
    pub(crate) fn new(
        settings: &Settings,
        out: Option<&'c mut dyn Write>,
        callback: Option<&'c mut Callback<'c>>,
        warm_start: Option<&'c WarmStart>,
    ) -> Self {
        Self {
            started: Instant::now(),
            max_iter: settings.max_iter,
            max_wall_time: settings.max_wall_time,
            callback,
            out: out.map_or_else(|| Out::Stdout(std::io::stdout()), Out::Given),
            warm_start,
        }
    }

    /// Where the log goes.
    pub fn out(&mut self) -> &mut dyn Write {
        match &mut self.out {
            Out::Given(out) => *out,
            Out::Stdout(out) => out,
        }
    }

    /// The checked primal-dual point to start from, if the user gave one.
    pub fn warm_start(&self) -> Option<&'c WarmStart> {
        self.warm_start
    }

    /// Seconds since the solve started.
    pub fn elapsed(&self) -> f64 {
        self.started.elapsed().as_secs_f64()
    }

    /// Seconds left before `max_wall_time` (0 once it has passed): an algorithm hands it to
    /// an inner solver that may run long within one iteration.
    pub fn remaining_time(&self) -> f64 {
        (self.max_wall_time - self.elapsed()).max(0.0)
    }

    /// The status a limit imposes after `iterations` iterations (all phases counted), if any;
    /// a stop requested through [`super::interrupt`] ends the solve as a user stop.
    pub fn limit(&self, iterations: usize) -> Option<Status> {
        if super::interrupt::stop_requested() {
            Some(Status::UserStop)
        } else if iterations >= self.max_iter {
            Some(Status::MaxIterations)
        } else if self.elapsed() > self.max_wall_time {
            Some(Status::TimeLimit)
        } else {
            None
        }
    }

    /// Hands an iterate to the user's callback; [`Flow::Stop`] ends the solve as
    /// [`Status::UserStop`].
    pub fn observe(&mut self, snapshot: &Snapshot<'_>) -> Flow {
        match self.callback.as_deref_mut() {
            Some(callback) => callback(snapshot),
            None => Flow::Continue,
        }
    }

    /// Whether a callback is installed (so an algorithm may skip building snapshots).
    pub fn has_callback(&self) -> bool {
        self.callback.is_some()
    }
}
