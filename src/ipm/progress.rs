//! The progress of the iterations: the iteration count, the streak of acceptable iterates, the
//! facts of the last step for the log, and the history.

use crate::solve::convergence::{is_acceptable, is_optimal};
use crate::solve::{Errors, IterationRecord, Settings, Status};

/// Step facts shown in the log line of the next iteration.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct StepInfo {
    pub alpha_pr: f64,
    pub alpha_du: f64,
    pub tag: char,
    pub trials: usize,
    pub step_norm: f64,
    pub regularization: f64,
}

/// Iterations done, the acceptable streak, the last step and the history.
#[derive(Debug, Clone)]
pub(crate) struct Progress {
    /// Iterations of this machine.
    pub iter: usize,
    acceptable_streak: usize,
    pub last: StepInfo,
    pub history: Vec<IterationRecord>,
}

impl Progress {
    pub fn new() -> Self {
        Self {
            iter: 0,
            acceptable_streak: 0,
            last: StepInfo {
                tag: ' ',
                ..StepInfo::default()
            },
            history: Vec::new(),
        }
    }

    /// Optimal, or acceptable for `acceptable_iter` consecutive iterates (0 disables).
    pub fn converged(&mut self, e0: &Errors, s: &Settings) -> Option<Status> {
        if is_optimal(e0, s) {
            return Some(Status::Optimal);
        }
        self.acceptable_streak = if is_acceptable(e0, s) {
            self.acceptable_streak + 1
        } else {
            0
        };
        (s.acceptable_iter > 0 && self.acceptable_streak >= s.acceptable_iter)
            .then_some(Status::Acceptable)
    }
}
