//! The trait every symmetric indefinite solver implements.

use super::{Inertia, LinsolError, SymmetricPattern};

/// A symmetric indefinite solver: symbolic analysis once per pattern, numeric factorisation
/// returning the inertia, solves.
///
/// The trait is object safe, so the IPM can hold a `Box<dyn SymmetricSolver>` chosen at run time
/// (see [`super::LinearSolverChoice`]).
pub trait SymmetricSolver {
    /// Short backend name for logs and reports.
    fn name(&self) -> &'static str;

    /// Symbolic analysis of a pattern (ordering, elimination tree). Invalidates any previous
    /// factorisation. Call again only when the pattern changes.
    fn analyze(&mut self, pattern: &SymmetricPattern) -> Result<(), LinsolError>;

    /// Numeric factorisation of the matrix with `values` given in pattern order (duplicates are
    /// summed). Returns the inertia of the matrix. On error the previous factorisation is
    /// invalidated.
    fn factor(&mut self, values: &[f64]) -> Result<Inertia, LinsolError>;

    /// Solves K x = rhs in place with the last factorisation.
    fn solve(&mut self, rhs: &mut [f64]) -> Result<(), LinsolError>;

    /// Whether [`Self::factor`] returns the true inertia.
    fn provides_inertia(&self) -> bool {
        true
    }

    /// True if the backend factorises without pivoting and therefore needs a quasi-definite
    /// matrix (δc > 0 on the constraint block) for a reliable factorisation and inertia. With
    /// δc = 0 such a backend may report zero eigenvalues for a non-singular KKT matrix (it never
    /// hides them), which an IPM answers by regularising the constraint block anyway.
    fn needs_quasi_definite(&self) -> bool {
        false
    }

    /// Number of stored entries of the factor after the last analysis, if known.
    fn factor_nnz(&self) -> Option<usize> {
        None
    }

    /// The magnitude up to which a pivot counts as a zero eigenvalue (0 for a backend without
    /// such a tolerance).
    fn zero_pivot_tol(&self) -> f64 {
        0.0
    }

    /// Sets [`Self::zero_pivot_tol`] for the next factorisations (ignored by a backend without
    /// such a tolerance).
    fn set_zero_pivot_tol(&mut self, _tol: f64) {}

    /// Makes the next factorisations more accurate (a larger pivot threshold), asked when a
    /// solve stays inaccurate after refinement; false if the backend cannot. IPOPT's
    /// `IncreaseQuality` of its linear solvers.
    fn increase_quality(&mut self) -> bool {
        false
    }

    /// How many pivots the last factorisation replaced by a small ±δ (a backend without
    /// pivoting): the factor is then one of a perturbed matrix, and solves with it need
    /// refinement against the true one to full accuracy.
    fn regularized_pivots(&self) -> usize {
        0
    }
}

/// A boxed solver is a solver, so `&mut Box<dyn SymmetricSolver>` can be passed wherever a
/// `&mut S` is expected (e.g. [`super::solve_refined`]).
impl<S: SymmetricSolver + ?Sized> SymmetricSolver for Box<S> {
    fn name(&self) -> &'static str {
        (**self).name()
    }

    fn analyze(&mut self, pattern: &SymmetricPattern) -> Result<(), LinsolError> {
        (**self).analyze(pattern)
    }

    fn factor(&mut self, values: &[f64]) -> Result<Inertia, LinsolError> {
        (**self).factor(values)
    }

    fn solve(&mut self, rhs: &mut [f64]) -> Result<(), LinsolError> {
        (**self).solve(rhs)
    }

    fn provides_inertia(&self) -> bool {
        (**self).provides_inertia()
    }

    fn needs_quasi_definite(&self) -> bool {
        (**self).needs_quasi_definite()
    }

    fn factor_nnz(&self) -> Option<usize> {
        (**self).factor_nnz()
    }

    fn zero_pivot_tol(&self) -> f64 {
        (**self).zero_pivot_tol()
    }

    fn set_zero_pivot_tol(&mut self, tol: f64) {
        (**self).set_zero_pivot_tol(tol)
    }

    fn increase_quality(&mut self) -> bool {
        (**self).increase_quality()
    }

    fn regularized_pivots(&self) -> usize {
        (**self).regularized_pivots()
    }
}
