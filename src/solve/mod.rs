//! The algorithm interface and what the framework owns around every algorithm (argmin's
//! executor is the model): settings with their validation, the problem check, evaluation
//! counters and clock ([`EvalCounts`]), limits, the user's callback and the warm start
//! ([`Session`]), and the [`Solution`] and [`SolveReport`] built from what the algorithm
//! returns ([`Outcome`]), with IPOPT's final summary.
//!
//! The framework runs the [`Algorithm`] it is given ([`solve_by`]) and names none: the
//! `algorithm` option is resolved above it, in [`crate::algorithms`], whose `solve` is the
//! usual entry point.

mod callback;
pub(crate) mod convergence;
mod counted;
mod errors;
pub(crate) mod filter;
mod fixed;
pub(crate) mod format;
pub mod interrupt;
pub(crate) mod phase;
pub(crate) mod proximity;
mod push;
mod report;
mod scaling;
pub mod sensitivity;
mod session;
mod settings;
mod status;
mod summary;
mod warm_start;

pub use callback::{Callback, Flow, PhaseKind, Snapshot};
pub(crate) use counted::Counted;
pub use counted::EvalCounts;
pub use errors::Errors;
pub(crate) use push::push_into;
pub use report::{IterationRecord, KktStats, Solution, SolveReport, Timings};
pub use scaling::Scaling;
pub use session::Session;
pub use settings::{
    AlgorithmKind, FixedVariableTreatment, HessianApproximation, LinearSolver, LinearSolverOrder,
    MuStrategy, NlpScalingMethod, Settings, SettingsError, SqpGlobalization, YesNo,
};
pub(crate) use settings::{read_options_file, with_origin};
pub use status::Status;
pub use warm_start::WarmStart;

use crate::linsol::LinsolError;
use crate::nlp::Nlp;
use std::io::Write;
use thiserror::Error;

/// A solve could not start (or its restoration phase could not be set up).
#[derive(Debug, Error)]
pub enum SolveError {
    /// The settings are invalid.
    #[error(transparent)]
    Settings(#[from] SettingsError),
    /// The KKT pattern could not be analysed.
    #[error("linear solver: {0}")]
    Linsol(#[from] LinsolError),
    /// The problem data are inconsistent.
    #[error("invalid problem: {0}")]
    Problem(String),
    /// The model cannot be evaluated at the start point.
    #[error("cannot evaluate the {what} at the start point: {reason}")]
    StartPoint {
        /// Which function.
        what: &'static str,
        /// Why.
        reason: String,
    },
    /// The feasibility restoration phase could not be set up.
    #[error("the restoration phase could not start at iteration {iteration}: {source}")]
    Restoration {
        /// The iteration whose line search failed.
        iteration: usize,
        /// Why the restoration problem could not be set up.
        source: Box<SolveError>,
    },
}

/// What an algorithm hands back to the framework; the framework adds the evaluation counts and
/// timings and builds the [`SolveReport`].
#[derive(Debug)]
pub struct Outcome {
    /// The final primal-dual point and status.
    pub solution: Solution,
    /// Iterations, all phases.
    pub iterations: usize,
    /// Iterations of a feasibility restoration phase.
    pub restoration_iterations: usize,
    /// The objective of the scaled problem at the end.
    pub scaled_objective: f64,
    /// The final errors (μ = 0).
    pub errors: Errors,
    /// The final overall scaled error.
    pub overall_error: f64,
    /// The final barrier parameter (0 for an algorithm without one).
    pub mu: f64,
    /// The NLP scaling factors used.
    pub scaling: Scaling,
    /// Linear-algebra counts.
    pub linear_algebra: KktStats,
    /// Seconds in factorisations and linear solves (the SQP method: its convexifying
    /// factorisations and its QP solves).
    pub linear_solver_seconds: f64,
    /// One record per iteration, iteration 0 included.
    pub history: Vec<IterationRecord>,
}

/// An NLP algorithm: given the (counted) problem, the validated settings and the session, it
/// iterates until its own convergence test or a limit of the session ends it.
pub trait Algorithm: Sync {
    /// The name the `algorithm` option selects it by.
    fn name(&self) -> &'static str;
    /// Solves `nlp` (already checked by [`crate::nlp::validate`]) from its start point or the
    /// session's warm start.
    fn run(
        &self,
        nlp: &dyn Nlp,
        settings: &Settings,
        session: &mut Session<'_>,
    ) -> Result<Outcome, SolveError>;
}

/// What a solve may be given beyond the problem and the settings.
#[derive(Default)]
pub struct SolveControl<'c> {
    /// Where the log goes (per `print_level`); `None`: standard output.
    pub out: Option<&'c mut dyn Write>,
    /// Called at every iterate, in every phase; returning [`Flow::Stop`] ends the solve.
    pub callback: Option<&'c mut Callback<'c>>,
    /// A primal-dual point to start from instead of the model's start.
    pub warm_start: Option<&'c WarmStart>,
}

/// Solves `nlp` with `algorithm` and `settings`, with the log destination, callback and
/// warm start of `control`: validates the settings, the problem and the warm start, takes
/// fixed variables out of the problem (per `fixed_variable_treatment`), runs the algorithm
/// on the counted problem, and builds the report. The framework knows no algorithm: the one
/// the `algorithm` option names is chosen above it ([`crate::algorithms`]).
pub fn solve_by(
    algorithm: &dyn Algorithm,
    nlp: &dyn Nlp,
    settings: &Settings,
    control: SolveControl<'_>,
) -> Result<(Solution, SolveReport), SolveError> {
    settings.validate()?;
    crate::nlp::validate(nlp).map_err(SolveError::Problem)?;
    let info = nlp.info();
    if let Some(warm) = control.warm_start {
        warm.check(&info.variable_names, info.m())
            .map_err(SolveError::Problem)?;
    }
    let reduced = match settings.fixed_variable_treatment {
        FixedVariableTreatment::RelaxBounds => None,
        _ => fixed::WithoutFixed::new(nlp),
    };
    let (mut solution, report) = match &reduced {
        None => run(algorithm, nlp, info, settings, control)?,
        Some(reduced) => solve_reduced(algorithm, reduced, info, settings, control)?,
    };
    let moved = honor_bounds(
        &mut solution.x,
        &info.variable_bounds,
        settings.honor_original_bounds == YesNo::Yes,
    );
    if moved {
        reevaluate(nlp, &mut solution);
    }
    Ok((solution, report))
}

/// Solves the problem without its fixed variables: the warm start restricted to the free
/// ones, the callback's snapshots and the solution expanded to the full problem.
fn solve_reduced(
    algorithm: &dyn Algorithm,
    reduced: &fixed::WithoutFixed<'_>,
    info: &crate::nlp::ProblemInfo,
    settings: &Settings,
    control: SolveControl<'_>,
) -> Result<(Solution, SolveReport), SolveError> {
    let warm = control.warm_start.map(|w| reduced.reduce_warm_start(w));
    let has_callback = control.callback.is_some();
    let mut user = control.callback;
    let mut expanding = |s: &Snapshot<'_>| match user.as_deref_mut() {
        Some(callback) => reduced.expanded(s, callback),
        None => Flow::Continue,
    };
    let out = control.out.map(|out| -> &mut dyn Write { out });
    let control = SolveControl {
        out,
        callback: has_callback.then_some(&mut expanding as &mut Callback<'_>),
        warm_start: warm.as_ref(),
    };
    let (solution, report) = run(algorithm, reduced, info, settings, control)?;
    let duals = settings.fixed_variable_treatment == FixedVariableTreatment::MakeParameter;
    Ok((reduced.expand_solution(solution, duals), report))
}

/// Runs `algorithm` on the counted `nlp` and builds the report; prints the final summary
/// for the problem `info` describes.
fn run(
    algorithm: &dyn Algorithm,
    nlp: &dyn Nlp,
    info: &crate::nlp::ProblemInfo,
    settings: &Settings,
    control: SolveControl<'_>,
) -> Result<(Solution, SolveReport), SolveError> {
    let counted = Counted::new(nlp);
    let mut session = Session::new(settings, control.out, control.callback, control.warm_start);
    let outcome = algorithm.run(&counted, settings, &mut session)?;
    let timings = Timings {
        total: session.elapsed(),
        evaluation: counted.seconds(),
        linear_solver: outcome.linear_solver_seconds,
    };
    let (solution, report) = report::assemble(outcome, counted.counts(), timings);
    if settings.print_level >= 1 {
        summary::write(session.out(), &report, info);
    }
    Ok((solution, report))
}

/// Fixed variables (lower = upper) exactly at their value, and with `all` every variable
/// projected into its original bounds: the algorithms work on bounds relaxed by
/// `bound_relax_factor`, so their iterates may lie outside by that much.
/// Returns whether any variable moved.
fn honor_bounds(x: &mut [f64], bounds: &crate::nlp::Bounds, all: bool) -> bool {
    let mut moved = false;
    for ((x, &lo), &hi) in x.iter_mut().zip(&bounds.lower).zip(&bounds.upper) {
        if lo == hi || (all && lo <= hi) {
            let clamped = x.clamp(lo, hi);
            moved |= clamped != *x;
            *x = clamped;
        }
    }
    moved
}

/// The objective and constraint values at the solution's (projected) x, so that they are
/// those of the point returned: a fixed variable sits up to `bound_relax_factor` off its
/// value during the solve, which can move f by more than the tolerance when f is sensitive
/// to it (an ODE's initial state). Kept as they were if x cannot be evaluated.
fn reevaluate(nlp: &dyn Nlp, solution: &mut Solution) {
    let mut c = vec![0.0; solution.constraints.len()];
    if let (Ok(f), Ok(())) = (
        nlp.objective(&solution.x),
        nlp.constraints(&solution.x, &mut c),
    ) {
        solution.objective = f;
        solution.constraints = c;
    }
}
