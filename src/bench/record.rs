//! One run's result, as written to `runs.csv` and `runs.json`.

use crate::solve::EvalCounts;
use serde::{Deserialize, Serialize};

/// The result of solving one problem with one variant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// Problem name.
    pub problem: String,
    /// Variant name.
    pub variant: String,
    /// Number of variables.
    pub n: usize,
    /// Number of constraints.
    pub m: usize,
    /// The solver's status (`optimal`, `max_iterations`, …), or `panic` / `error` when the run
    /// did not return one.
    pub status: String,
    /// The solver claimed success (optimal or acceptable).
    pub claimed: bool,
    /// The claim holds: claimed and passed the independent check.
    pub solved: bool,
    /// Iterations (0 when the run did not return).
    pub iterations: usize,
    /// Calls of the problem's own functions. For a finite-difference variant these are the
    /// calls the differences made (an FD gradient of n variables costs n + 1 or 2n objective
    /// values), so the counts compare the work of exact and approximate derivatives; their
    /// total is the profiles' evaluation measure.
    pub evaluations: EvalCounts,
    /// Wall time of the solve in seconds, the median of the repeats.
    pub seconds: f64,
    /// Objective at the returned point (NaN when none).
    pub objective: f64,
    /// Checked unscaled primal infeasibility (constraints and bounds, relative to 1 + |bound|).
    pub primal_infeasibility: f64,
    /// Checked unscaled dual infeasibility (stationarity and multiplier signs, scaled as IPOPT's
    /// s_d).
    pub dual_infeasibility: f64,
    /// Checked complementarity (scaled as IPOPT's s_c).
    pub complementarity: f64,
    /// What went wrong: the failed check, the panic message or the error.
    pub note: String,
}

impl RunRecord {
    /// The fields that do not depend on the machine's speed: everything but `seconds`.
    pub fn without_time(&self) -> RunRecord {
        RunRecord {
            seconds: 0.0,
            ..self.clone()
        }
    }
}
