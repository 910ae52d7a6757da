//! Symmetric indefinite linear solvers behind one trait (faer sparse LDLᵀ, stride's
//! multifrontal LDLᵀ, dense LBLᵀ), with AMD or METIS orderings.
//!
//! Every solver follows the same life cycle: [`SymmetricSolver::analyze`] once per sparsity
//! pattern, [`SymmetricSolver::factor`] for each new set of values (it returns the
//! [`Inertia`]), then any number of [`SymmetricSolver::solve`] calls. Matrices are given by the
//! coordinate pattern of their lower triangle ([`SymmetricPattern`]) and a value slice in pattern
//! order. [`solve_refined`] adds iterative refinement on top of any solver.
//!
//! All faer calls of the crate live in this module; no faer type appears in its public API.

mod choice;
mod csc;
mod dense_lblt;
mod error;
mod faer_ldlt;
mod inertia;
mod multifrontal;
mod ordering;
mod pattern;
mod postorder;
mod refine;
mod solver;

pub use choice::LinearSolverChoice;
pub use dense_lblt::DenseLblt;
pub use error::LinsolError;
pub use faer_ldlt::{FactorKind, FactorThreads, FaerLdlt, FaerLdltOptions, PARALLEL_MIN_WORK};
pub use inertia::Inertia;
pub use multifrontal::{MultifrontalLdlt, MultifrontalOptions};
pub use ordering::{AUTO_MIN_DENSITY, AUTO_MIN_ORDER, Ordering};
pub use pattern::{SymmetricPattern, symmetric_matvec};
pub use refine::{Refinement, refine_from, residual_ratio, solve_refined};
pub use solver::SymmetricSolver;
