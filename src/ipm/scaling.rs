//! The scaled problem's view of the factors of [`Scaling`]: the factors at the start point, and
//! the maps of values and multipliers back to the original problem.

use super::problem::{EvalFailure, Problem};
use crate::solve::{NlpScalingMethod, Scaling, Settings};

/// The factors of `s.nlp_scaling_method` from the gradients at x₀, evaluated through the
/// (still unscaled) problem `p`.
pub(crate) fn scaling_at(
    p: &Problem<'_>,
    x0: &[f64],
    s: &Settings,
) -> Result<Scaling, EvalFailure> {
    let (mut grad, mut jac) = (Vec::new(), Vec::new());
    if s.nlp_scaling_method == NlpScalingMethod::GradientBased {
        let mut w = x0.to_vec();
        w.resize(p.nw(), 0.0);
        grad = vec![0.0; p.nw()];
        p.gradient(&w, &mut grad)?;
        if p.m > 0 {
            jac = vec![0.0; p.jacobian_pattern().nnz()];
            p.jacobian(&w, &mut jac)?;
        }
    }
    let rows = p.jacobian_pattern().rows();
    Ok(Scaling::from_gradients(&grad, rows, &jac, p.m, s))
}

impl Problem<'_> {
    /// The model objective f from the scaled d_f f.
    pub fn unscaled_objective(&self, scaled: f64) -> f64 {
        scaled / self.scaling.objective
    }

    /// The model's constraint multipliers y_j = ŷ_j d_c,j / d_f.
    pub fn unscaled_multipliers(&self, y: &[f64]) -> Vec<f64> {
        let df = self.scaling.objective;
        y.iter()
            .zip(&self.scaling.constraints)
            .map(|(y, dc)| y * dc / df)
            .collect()
    }

    /// The model's bound multipliers of x, z = ẑ / d_f.
    pub fn unscaled_bound_multipliers(&self, z: &[f64]) -> Vec<f64> {
        z[..self.n]
            .iter()
            .map(|z| z / self.scaling.objective)
            .collect()
    }

    /// Model constraint values g from the scaled d_c g, in place.
    pub fn unscale_constraints(&self, g: &mut [f64]) {
        for (g, dc) in g.iter_mut().zip(&self.scaling.constraints) {
            *g /= dc;
        }
    }

    /// A component of the scaled problem's Lagrangian gradient (or of h) in the original
    /// problem's terms: x rows divide by d_f, slack rows scale by d_c,j / d_f.
    pub(crate) fn unscaled_dual_component(&self, i: usize, v: f64) -> f64 {
        let df = self.scaling.objective;
        if i < self.n {
            v / df
        } else {
            v * self.scaling.constraints[self.slack_rows[i - self.n]] / df
        }
    }

    /// The scaled problem's constraint multipliers ŷ_j = y_j d_f / d_c,j from the model's.
    pub(crate) fn scaled_multipliers(&self, y: &[f64]) -> Vec<f64> {
        let df = self.scaling.objective;
        y.iter()
            .zip(&self.scaling.constraints)
            .map(|(y, dc)| y * df / dc)
            .collect()
    }
}
