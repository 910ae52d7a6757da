//! The optimality error E_μ of the scaled problem with the factors s_d and s_c (Wächter &
//! Biegler 2006, eq. (5)), and the unscaled errors of the original problem that termination
//! ([`crate::solve::convergence`]) and reports use.

use super::iterate::{Evaluated, Iterate};
use super::problem::Problem;
use crate::solve::Errors;

fn max_abs(v: impl Iterator<Item = f64>) -> f64 {
    v.fold(0.0, |a, b| a.max(b.abs()))
}

impl Problem<'_> {
    /// The errors at `it` for barrier parameter `mu` (μ = 0 for the NLP's own error).
    pub fn errors(&self, it: &Iterate, ev: &Evaluated, mu: f64, s_max: f64) -> Errors {
        let mut dual = vec![0.0; self.nw()];
        self.jacobian_transpose_times(&ev.jac, &it.y, &mut dual);
        let dual_of = |i: usize| ev.grad[i] + dual[i] - it.zl[i] + it.zu[i];
        let dual_inf = max_abs((0..self.nw()).map(dual_of));
        let unscaled_dual_inf =
            max_abs((0..self.nw()).map(|i| self.unscaled_dual_component(i, dual_of(i))));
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
        let dc = &self.scaling.constraints;
        Errors {
            dual_infeasibility: unscaled_dual_inf,
            constraint_violation: self.constraint_violation(&it.w, &ev.h),
            bound_violation: self.bound_violation(&it.w),
            primal_infeasibility: max_abs(ev.h.iter().zip(dc).map(|(h, dc)| h / dc)),
            complementarity: complementarity / self.scaling.objective,
            scaled_dual_infeasibility: dual_inf,
            scaled_primal_infeasibility: max_abs(ev.h.iter().copied()),
            scaled_complementarity: complementarity,
            dual_scaling: s_max.max((y1 + z1) / denom) / s_max,
            compl_scaling: s_max.max(z1 / nb.max(1) as f64) / s_max,
        }
    }

    /// Violation of g_L ≤ g(x) ≤ g_U at w with (scaled) residual h(w), unscaled.
    pub(crate) fn constraint_violation(&self, w: &[f64], h: &[f64]) -> f64 {
        let info = self.nlp.info();
        let (gl, gu) = (&info.constraint_bounds.lower, &info.constraint_bounds.upper);
        let dc = &self.scaling.constraints;
        let g = |j: usize| match self.row_slack[j] {
            Some(k) => (h[j] + w[self.n + k]) / dc[j],
            None => h[j] / dc[j] + gl[j],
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
