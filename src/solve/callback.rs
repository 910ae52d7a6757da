//! The per-iteration callback: a snapshot of the iterate in the original problem's terms, in
//! every phase, and the callback's answer.

use serde::Serialize;

/// Which phase of the solver produced an iterate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PhaseKind {
    /// The regular filter line-search phase.
    Regular,
    /// The feasibility restoration phase.
    Restoration,
}

/// The iterate as a callback sees it, unscaled and in the model's variables.
///
/// In the restoration phase `x`, `objective` and `constraint_violation` are those of the
/// original problem at the restoration iterate, while `lambda`, `z_lower`, `z_upper`,
/// `dual_infeasibility` and `complementarity` belong to the restoration problem.
#[derive(Debug, Clone, Copy)]
pub struct Snapshot<'a> {
    /// The phase.
    pub phase: PhaseKind,
    /// Iteration number (restoration iterations count in the total, as in IPOPT).
    pub iteration: usize,
    /// Variables x.
    pub x: &'a [f64],
    /// Constraint multipliers.
    pub lambda: &'a [f64],
    /// Multipliers of the lower variable bounds.
    pub z_lower: &'a [f64],
    /// Multipliers of the upper variable bounds.
    pub z_upper: &'a [f64],
    /// Objective f(x).
    pub objective: f64,
    /// Violation of g_L ≤ g(x) ≤ g_U (max-norm).
    pub constraint_violation: f64,
    /// Dual infeasibility (max-norm, unscaled).
    pub dual_infeasibility: f64,
    /// Complementarity for μ = 0 (max-norm).
    pub complementarity: f64,
    /// Barrier parameter.
    pub mu: f64,
}

/// What the callback wants the solver to do next.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flow {
    /// Go on iterating.
    Continue,
    /// Stop now: the solve ends with [`Status::UserStop`](super::Status::UserStop) at this
    /// iterate.
    Stop,
}

/// A per-iteration callback; called once per iterate, iteration 0 included.
pub type Callback<'c> = dyn FnMut(&Snapshot<'_>) -> Flow + 'c;
