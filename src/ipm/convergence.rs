//! The optimality error E_μ with the scalings s_d and s_c (Wächter & Biegler 2006, eq. (5)),
//! and the unscaled errors of the original problem that termination and reports use.

use super::iterate::{Evaluated, Iterate};
use super::problem::Problem;
use crate::nlp::Nlp;
use serde::Serialize;

/// The parts of the optimality error at one iterate.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct Errors {
    /// ‖∇f + Jᵀy − z_L + z_U‖∞.
    pub dual_infeasibility: f64,
    /// Violation of the constraint bounds g_L ≤ g(x) ≤ g_U (max-norm).
    pub constraint_violation: f64,
    /// Violation of the original (unrelaxed) variable bounds (max-norm); at most about
    /// `bound_relax_factor`·max(1, |bound|), as in IPOPT 3.14.
    pub bound_violation: f64,
    /// ‖h(w)‖∞ of the interior-point form (the log's inf_pr).
    pub primal_infeasibility: f64,
    /// max |(w − w_L) z_L − μ|, |(w_U − w) z_U − μ| for the μ given.
    pub complementarity: f64,
    /// s_d.
    pub dual_scaling: f64,
    /// s_c.
    pub compl_scaling: f64,
}

impl Errors {
    /// E_μ = max(dual/s_d, primal, compl/s_c).
    pub fn overall(&self) -> f64 {
        (self.dual_infeasibility / self.dual_scaling)
            .max(self.primal_infeasibility)
            .max(self.complementarity / self.compl_scaling)
    }
}

fn max_abs(v: impl Iterator<Item = f64>) -> f64 {
    v.fold(0.0, |a, b| a.max(b.abs()))
}

impl<N: Nlp> Problem<'_, N> {
    /// The errors at `it` for barrier parameter `mu` (μ = 0 for the NLP's own error).
    pub fn errors(&self, it: &Iterate, ev: &Evaluated, mu: f64, s_max: f64) -> Errors {
        let mut dual = vec![0.0; self.nw()];
        self.jacobian_transpose_times(&ev.jac, &it.y, &mut dual);
        let dual_inf = max_abs((0..self.nw()).map(|i| ev.grad[i] + dual[i] - it.zl[i] + it.zu[i]));
        let compl_l = self
            .has_lower
            .iter()
            .map(|&i| (it.w[i] - self.lower[i]) * it.zl[i] - mu);
        let compl_u = self
            .has_upper
            .iter()
            .map(|&i| (self.upper[i] - it.w[i]) * it.zu[i] - mu);
        let complementarity = max_abs(compl_l.chain(compl_u));
        let nb = self.has_lower.len() + self.has_upper.len();
        let z1: f64 = it.zl.iter().chain(&it.zu).map(|v| v.abs()).sum();
        let y1: f64 = it.y.iter().map(|v| v.abs()).sum();
        let denom = (self.m + nb).max(1) as f64;
        Errors {
            dual_infeasibility: dual_inf,
            constraint_violation: self.constraint_violation(&it.w, &ev.h),
            bound_violation: self.bound_violation(&it.w),
            primal_infeasibility: max_abs(ev.h.iter().copied()),
            complementarity,
            dual_scaling: s_max.max((y1 + z1) / denom) / s_max,
            compl_scaling: s_max.max(z1 / nb.max(1) as f64) / s_max,
        }
    }

    /// Violation of g_L ≤ g(x) ≤ g_U at w with residual h(w).
    pub(crate) fn constraint_violation(&self, w: &[f64], h: &[f64]) -> f64 {
        let info = self.nlp.info();
        let (gl, gu) = (&info.constraint_bounds.lower, &info.constraint_bounds.upper);
        let g = |j: usize| match self.row_slack[j] {
            Some(k) => h[j] + w[self.n + k],
            None => h[j] + gl[j],
        };
        max_abs((0..self.m).map(|j| {
            let gj = g(j);
            (gl[j] - gj).max(gj - gu[j]).max(0.0)
        }))
    }

    /// Violation of the unrelaxed bounds x_L ≤ x ≤ x_U.
    fn bound_violation(&self, w: &[f64]) -> f64 {
        let info = self.nlp.info();
        let (xl, xu) = (&info.variable_bounds.lower, &info.variable_bounds.upper);
        max_abs((0..self.n).map(|i| (xl[i] - w[i]).max(w[i] - xu[i]).max(0.0)))
    }
}
