//! The interior-point NLP solver: IPOPT's filter line-search algorithm (Wächter & Biegler
//! 2006) on a symmetric indefinite KKT solver from [`crate::linsol`], as the [`Algorithm`]
//! [`Ipm`] (`algorithm=ipm`, the default) of the framework in [`crate::solve`].
//!
//! ```
//! use stride::ipm::{Settings, Status};
//! use stride::algorithms::solve;
//! use stride::models::Hs071;
//! use stride::nlp::ModelNlp;
//! let nlp = ModelNlp::exact(Hs071).unwrap();
//! let settings = Settings { print_level: 0, ..Settings::default() };
//! let (solution, report) = solve(&nlp, &settings).unwrap();
//! assert_eq!(report.status, Status::Optimal);
//! assert!((solution.objective - 17.0140173).abs() < 1e-6);
//! ```

mod barrier;
mod errors;
mod init;
mod iterate;
mod kkt;
mod lbfgs;
mod line_search;
mod log;
mod problem;
mod progress;
mod restoration;
mod scaling;
mod solver;
mod warm_start;

// The framework's types and entry points, where users of the solver have always found them.
pub use crate::solve::{
    Callback, Errors, EvalCounts, Flow, HessianApproximation, IterationRecord, KktStats,
    LinearSolver, MuStrategy, NlpScalingMethod, PhaseKind, Scaling, Settings, SettingsError,
    Snapshot, Solution, SolveControl, SolveError, SolveReport, Status, Timings, WarmStart,
};

use crate::nlp::Nlp;
use crate::solve::{Algorithm, Outcome, Session};

/// The interior-point method.
#[derive(Debug, Clone, Copy, Default)]
pub struct Ipm;

impl Algorithm for Ipm {
    fn name(&self) -> &'static str {
        "ipm"
    }

    fn run(
        &self,
        nlp: &dyn Nlp,
        settings: &Settings,
        session: &mut Session<'_>,
    ) -> Result<Outcome, SolveError> {
        solver::run(nlp, settings, session)
    }
}
