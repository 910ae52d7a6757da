//! What a solve returns: the solution and a report that serialises to JSON.

use super::Outcome;
use super::callback::PhaseKind;
use super::counted::EvalCounts;
use super::errors::Errors;
use super::scaling::Scaling;
use super::status::Status;
use serde::Serialize;

/// The primal-dual point a solve ends at (the last iterate).
#[derive(Debug, Clone, Serialize)]
pub struct Solution {
    /// How the solve ended.
    pub status: Status,
    /// Variables x.
    pub x: Vec<f64>,
    /// Objective f(x).
    pub objective: f64,
    /// Constraint values g(x).
    pub constraints: Vec<f64>,
    /// Constraint multipliers λ (IPOPT's sign convention: ∇f + Jᵀλ − z_L + z_U = 0).
    pub lambda: Vec<f64>,
    /// Multipliers of the lower variable bounds (0 where unbounded).
    pub z_lower: Vec<f64>,
    /// Multipliers of the upper variable bounds (0 where unbounded).
    pub z_upper: Vec<f64>,
}

/// One line of the iteration history.
#[derive(Debug, Clone, Serialize)]
pub struct IterationRecord {
    /// The phase.
    pub phase: PhaseKind,
    /// Iteration number.
    pub iter: usize,
    /// Objective f (unscaled).
    pub objective: f64,
    /// ‖h‖∞, unscaled.
    pub inf_pr: f64,
    /// Scaled dual infeasibility.
    pub inf_du: f64,
    /// Barrier parameter.
    pub mu: f64,
    /// ‖Δw‖∞ of the search direction that led here (before the step size, as IPOPT's ||d||).
    pub step_norm: f64,
    /// δ_w of the step that led here.
    pub regularization: f64,
    /// Dual step size.
    pub alpha_du: f64,
    /// Primal step size.
    pub alpha_pr: f64,
    /// IPOPT's step tag (f, h, F, H, ...).
    pub tag: char,
    /// Backtracking trials.
    pub line_search_trials: usize,
}

/// Counters of the linear algebra.
#[derive(Debug, Clone, Copy, Default, serde::Serialize)]
pub struct KktStats {
    /// Numeric factorisations.
    pub factorizations: usize,
    /// Factorisations with a perturbation δ_w > 0 (inertia corrections).
    pub inertia_corrections: usize,
    /// Solves (each with its refinement).
    pub solves: usize,
    /// Iterative-refinement steps in all solves.
    pub refinement_steps: usize,
    /// Times the linear solver was asked for more accurate factorisations (a larger pivot
    /// threshold) and refactorised.
    pub quality_increases: usize,
}

/// Seconds spent in the parts of a solve.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct Timings {
    /// Whole solve.
    pub total: f64,
    /// Model evaluations (values and derivatives).
    pub evaluation: f64,
    /// KKT factorisations and solves.
    pub linear_solver: f64,
}

/// Statistics of a solve.
#[derive(Debug, Clone, Serialize)]
pub struct SolveReport {
    /// How the solve ended.
    pub status: Status,
    /// IPOPT-style EXIT message.
    pub message: String,
    /// Iterations (restoration iterations included).
    pub iterations: usize,
    /// Iterations of the restoration phase.
    pub restoration_iterations: usize,
    /// Final objective f.
    pub objective: f64,
    /// Final objective of the scaled problem, d_f f.
    pub scaled_objective: f64,
    /// Final errors (μ = 0), of the original and of the scaled problem.
    pub errors: Errors,
    /// Final overall scaled NLP error E₀.
    pub overall_error: f64,
    /// Final barrier parameter.
    pub mu: f64,
    /// Model evaluation counts (the scaling's gradient and Jacobian at x₀ included).
    pub evaluations: EvalCounts,
    /// The NLP scaling factors used.
    pub scaling: Scaling,
    /// Linear-algebra counts.
    pub linear_algebra: KktStats,
    /// Timings.
    pub timings: Timings,
    /// Per-iteration history, one record per iteration (iteration 0 included).
    pub history: Vec<IterationRecord>,
}

/// The solution and the report of `outcome`, with the framework's counts and timings.
pub(crate) fn assemble(
    outcome: Outcome,
    evaluations: EvalCounts,
    timings: Timings,
) -> (Solution, SolveReport) {
    let status = outcome.solution.status;
    let report = SolveReport {
        status,
        message: status.message().to_string(),
        iterations: outcome.iterations,
        restoration_iterations: outcome.restoration_iterations,
        objective: outcome.solution.objective,
        scaled_objective: outcome.scaled_objective,
        errors: outcome.errors,
        overall_error: outcome.overall_error,
        mu: outcome.mu,
        evaluations,
        scaling: outcome.scaling,
        linear_algebra: outcome.linear_algebra,
        timings,
        history: outcome.history,
    };
    (outcome.solution, report)
}
