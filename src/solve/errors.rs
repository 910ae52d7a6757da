//! The termination measures of a solve: the errors of the original problem (unscaled) and of
//! the scaled problem an algorithm works on (Wächter & Biegler 2006, eq. (5)).

use serde::Serialize;

/// The parts of the optimality error at one iterate: those of the original problem
/// (unscaled) and those of the scaled interior-point problem that E_μ is made of.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct Errors {
    /// ‖∇f + Jᵀy − z_L + z_U‖∞ of the original problem (slack rows included).
    pub dual_infeasibility: f64,
    /// Violation of the constraint bounds g_L ≤ g(x) ≤ g_U (max-norm).
    pub constraint_violation: f64,
    /// Violation of the original (unrelaxed) variable bounds (max-norm); at most about
    /// `bound_relax_factor`·max(1, |bound|), as in IPOPT 3.14.
    pub bound_violation: f64,
    /// ‖h(w)‖∞ of the interior-point form, unscaled (the log's inf_pr).
    pub primal_infeasibility: f64,
    /// max |(w − w_L) z_L − μ/d_f|, |(w_U − w) z_U − μ/d_f| of the original problem for the μ
    /// given (μ is the scaled problem's barrier parameter).
    pub complementarity: f64,
    /// Dual infeasibility of the scaled problem.
    pub scaled_dual_infeasibility: f64,
    /// ‖h(w)‖∞ of the scaled problem.
    pub scaled_primal_infeasibility: f64,
    /// Complementarity of the scaled problem for the μ given.
    pub scaled_complementarity: f64,
    /// s_d.
    pub dual_scaling: f64,
    /// s_c.
    pub compl_scaling: f64,
}

impl Errors {
    /// E_μ = max(dual/s_d, primal, compl/s_c) of the scaled problem.
    pub fn overall(&self) -> f64 {
        (self.scaled_dual_infeasibility / self.dual_scaling)
            .max(self.scaled_primal_infeasibility)
            .max(self.scaled_complementarity / self.compl_scaling)
    }

    /// max(dual, constraint violation, complementarity) of the original problem.
    pub fn unscaled_overall(&self) -> f64 {
        self.dual_infeasibility
            .max(self.constraint_violation)
            .max(self.complementarity)
    }
}
