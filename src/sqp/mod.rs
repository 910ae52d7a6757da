//! Sequential quadratic programming, the paper's solver family (SNOPT's), beside the
//! interior-point method: the `algorithm=sqp` option.
//!
//! Each iteration ([`solver`]) solves a QP subproblem with clarabel ([`qp`]), its solution
//! polished to the QP's exact optimum on its active set ([`polish`]), or its elastic form
//! when the linearisation is inconsistent ([`elastic`]), with the exact
//! Lagrangian Hessian made positive definite by the inertia machinery of `linsol`
//! ([`convexify`]) or a damped BFGS matrix, dense ([`bfgs`]) or limited-memory ([`lbfgs`]),
//! and accepts the step by the filter it shares with the interior-point method
//! ([`crate::solve`]'s) or an ℓ1 merit function, with second-order corrections
//! ([`line_search`]).

mod bfgs;
pub mod convexify;
mod elastic;
mod hessian;
mod initial_multipliers;
mod lbfgs;
mod line_search;
mod pinned;
mod point;
mod polish;
pub mod qp;
mod restoration;
mod solver;

pub use convexify::{Convexifier, NotConvexifiable};
pub use qp::{QpData, QpFailure, QpShape, QpSolution, QpSubproblem};

use crate::nlp::Nlp;
use crate::solve::{Algorithm, Outcome, Session, Settings, SolveError};

/// The SQP method as an [`Algorithm`] (`algorithm=sqp`).
pub struct Sqp;

impl Algorithm for Sqp {
    fn name(&self) -> &'static str {
        "sqp"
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
