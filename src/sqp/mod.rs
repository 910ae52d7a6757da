//! Sequential quadratic programming, the paper's solver family (SNOPT's), beside the
//! interior-point method: the `algorithm=sqp` option.
//!
//! A line search on the ℓ1 merit function ([`solver`]) over QP subproblems solved by
//! clarabel ([`qp`]), with the exact Lagrangian Hessian made positive definite by the
//! inertia machinery of `linsol` ([`convexify`]). Still to come: the filter, quasi-Newton
//! Hessians, the elastic mode for inconsistent linearisations and the second-order
//! correction.

pub mod convexify;
pub mod qp;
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
