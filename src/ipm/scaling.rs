//! Gradient-based NLP scaling (Wächter & Biegler 2006, Sec. 3.8). The solver works on
//!
//! ```text
//! min d_f f(x)   s.t.   d_c,j g_j(x) ∈ d_c,j [g_L,j, g_U,j],   x_L ≤ x ≤ x_U
//! ```
//!
//! with d_f = min(1, g_max / ‖∇f(x₀)‖∞) and d_c,j = min(1, g_max / ‖∇g_j(x₀)‖∞), each floored at
//! `nlp_scaling_min_value`, g_max = `nlp_scaling_max_gradient`, and d_f multiplied by
//! `obj_scaling_factor`. Variables are not scaled. The scaled problem's multipliers map back as
//! y_j = ŷ_j d_c,j / d_f and z = ẑ / d_f (slack multipliers z_s = ẑ_s d_c,j / d_f); everything
//! the solver reports is in the original problem's terms.

use super::problem::{EvalFailure, Problem};
use super::settings::Settings;
use crate::nlp::Nlp;
use serde::Serialize;

/// The factors d_f and d_c.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Scaling {
    /// d_f, the objective's factor.
    pub objective: f64,
    /// d_c,j, one factor per model constraint.
    pub constraints: Vec<f64>,
}

/// min(1, g_max / ‖v‖∞), at least `floor` (1 for v = 0).
fn gradient_factor(largest: f64, max_gradient: f64, floor: f64) -> f64 {
    if largest > max_gradient {
        (max_gradient / largest).max(floor)
    } else {
        1.0
    }
}

impl Scaling {
    /// No scaling: d_f = 1, d_c = 1.
    pub fn identity(m: usize) -> Self {
        Self {
            objective: 1.0,
            constraints: vec![1.0; m],
        }
    }

    /// The factors of `s.nlp_scaling_method` from the gradients at x₀, evaluated through the
    /// (still unscaled) problem `p` so the evaluations are counted.
    pub(crate) fn from_settings<N: Nlp>(
        p: &Problem<'_, N>,
        x0: &[f64],
        s: &Settings,
    ) -> Result<Self, EvalFailure> {
        let mut scaling = Self::identity(p.m);
        if s.nlp_scaling_method == "gradient-based" {
            let mut w = x0.to_vec();
            w.resize(p.nw(), 0.0);
            let mut grad = vec![0.0; p.nw()];
            p.gradient(&w, &mut grad)?;
            let largest = grad.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            let (g_max, floor) = (s.nlp_scaling_max_gradient, s.nlp_scaling_min_value);
            scaling.objective = gradient_factor(largest, g_max, floor);
            if p.m > 0 {
                let pattern = p.jacobian_pattern();
                let mut jac = vec![0.0; pattern.nnz()];
                p.jacobian(&w, &mut jac)?;
                let mut row_max = vec![0.0f64; p.m];
                for (&r, v) in pattern.rows.iter().zip(&jac) {
                    row_max[r] = row_max[r].max(v.abs());
                }
                for (d, largest) in scaling.constraints.iter_mut().zip(row_max) {
                    *d = gradient_factor(largest, g_max, floor);
                }
            }
        }
        scaling.objective *= s.obj_scaling_factor;
        Ok(scaling)
    }

    /// Whether any factor differs from 1.
    pub fn is_active(&self) -> bool {
        self.objective != 1.0 || self.constraints.iter().any(|&d| d != 1.0)
    }
}

impl<N: Nlp> Problem<'_, N> {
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

#[cfg(test)]
mod tests {
    use super::gradient_factor;

    #[test]
    fn factor_caps_the_largest_gradient_with_a_floor() {
        assert_eq!(gradient_factor(0.0, 100.0, 1e-8), 1.0);
        assert_eq!(gradient_factor(100.0, 100.0, 1e-8), 1.0);
        assert_eq!(gradient_factor(400.0, 100.0, 1e-8), 0.25);
        assert_eq!(gradient_factor(1e12, 100.0, 1e-8), 1e-8);
    }
}
