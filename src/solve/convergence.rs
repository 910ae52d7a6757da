//! The convergence and acceptability tests on the optimality errors ([`Errors`]) that both
//! algorithms apply at μ = 0 (IPOPT's termination criteria: `tol` on the scaled overall error
//! of Wächter & Biegler 2006, eq. (5), and the unscaled `dual_inf_tol`, `constr_viol_tol`,
//! `compl_inf_tol`; the `acceptable_*` tolerances for the acceptable level).

use super::{Errors, Settings};

/// Convergence: E₀ ≤ tol and the unscaled dual infeasibility, constraint violation and
/// complementarity within their tolerances.
pub(crate) fn is_optimal(e0: &Errors, s: &Settings) -> bool {
    e0.overall() <= s.tol
        && e0.dual_infeasibility <= s.dual_inf_tol
        && e0.constraint_violation <= s.constr_viol_tol
        && e0.complementarity <= s.compl_inf_tol
}

/// The acceptable level: the same tests with the `acceptable_*` tolerances.
pub(crate) fn is_acceptable(e0: &Errors, s: &Settings) -> bool {
    e0.overall() <= s.acceptable_tol
        && e0.dual_infeasibility <= s.acceptable_dual_inf_tol
        && e0.constraint_violation <= s.acceptable_constr_viol_tol
        && e0.complementarity <= s.acceptable_compl_inf_tol
}
