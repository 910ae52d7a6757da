//! How a solve ended, with IPOPT's EXIT messages and a hint at the likely cause.

use serde::{Deserialize, Serialize};

/// The outcome of a solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// The optimality error fell below `tol` (and the unscaled tolerances hold).
    Optimal,
    /// The acceptable tolerances held for `acceptable_iter` consecutive iterations.
    Acceptable,
    /// `max_iter` iterations without convergence.
    MaxIterations,
    /// `max_wall_time` exceeded.
    TimeLimit,
    /// The feasibility restoration phase converged to a point that minimises the constraint
    /// violation without reaching feasibility: the problem is (locally) infeasible.
    LocalInfeasibility,
    /// The feasibility restoration phase could not find a point the filter accepts.
    RestorationFailed,
    /// The iterates grew beyond `diverging_iterates_tol`: the problem may be unbounded.
    Diverging,
    /// The user's callback asked to stop.
    UserStop,
    /// No inertia correction produced a usable search direction.
    StepComputationFailed,
    /// The model could not be evaluated (NaN/Inf or an evaluation error) where it had to be.
    EvaluationError,
    /// The search direction became too small to make progress.
    TinyStep,
    /// The iterates stopped making progress: many iterations without lowering the best
    /// optimality error (the SQP method's test).
    Stalled,
}

impl Status {
    /// True for the two success statuses.
    pub fn is_success(self) -> bool {
        matches!(self, Status::Optimal | Status::Acceptable)
    }

    /// IPOPT's EXIT line, with a hint at the likely cause for failures.
    pub fn message(self) -> &'static str {
        match self {
            Status::Optimal => "Optimal Solution Found.",
            Status::Acceptable => "Solved To Acceptable Level.",
            Status::MaxIterations => {
                "Maximum Number of Iterations Exceeded. (Check scaling and derivatives with `stride gradcheck`.)"
            }
            Status::TimeLimit => "Maximum wallclock time exceeded.",
            Status::LocalInfeasibility => {
                "Converged to a point of local infeasibility. Problem may be infeasible. (The constraints cannot be met near this point: check them, or start elsewhere.)"
            }
            Status::RestorationFailed => {
                "Restoration Phase Failed. (No nearby point is both feasible enough and acceptable: degenerate constraints, bad derivatives — try `stride gradcheck` — or poor scaling.)"
            }
            Status::Diverging => {
                "Iterates diverging; problem might be unbounded. (Add bounds, or check the objective's sign.)"
            }
            Status::UserStop => "Stopping optimization at current point as requested by user.",
            Status::StepComputationFailed => {
                "Error in step computation! (The KKT matrix stayed singular: degenerate constraints or bad second derivatives.)"
            }
            Status::EvaluationError => {
                "Invalid number in NLP function or derivative detected. (The model returned NaN/Inf or failed to evaluate.)"
            }
            Status::TinyStep => "Search Direction is becoming Too Small.",
            Status::Stalled => {
                "Stopped making progress. (The optimality error has not fallen for many iterations: a point without multipliers, such as a cusp of the constraints, or degenerate constraints.)"
            }
        }
    }
}
