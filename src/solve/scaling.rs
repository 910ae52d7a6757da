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

use super::settings::{NlpScalingMethod, Settings};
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

    /// The factors `s.nlp_scaling_method` asks for, from the objective gradient `grad` and the
    /// Jacobian values `jac` (entry k in row `rows[k]` of m) at the start point; d_f times
    /// `obj_scaling_factor`.
    pub fn from_gradients(
        grad: &[f64],
        rows: &[usize],
        jac: &[f64],
        m: usize,
        s: &Settings,
    ) -> Self {
        let mut scaling = Self::identity(m);
        if s.nlp_scaling_method == NlpScalingMethod::GradientBased {
            let largest = grad.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            let (g_max, floor) = (s.nlp_scaling_max_gradient, s.nlp_scaling_min_value);
            scaling.objective = gradient_factor(largest, g_max, floor);
            let mut row_max = vec![0.0f64; m];
            for (&r, v) in rows.iter().zip(jac) {
                row_max[r] = row_max[r].max(v.abs());
            }
            for (d, largest) in scaling.constraints.iter_mut().zip(row_max) {
                *d = gradient_factor(largest, g_max, floor);
            }
        }
        scaling.objective *= s.obj_scaling_factor;
        scaling
    }

    /// Whether any factor differs from 1.
    pub fn is_active(&self) -> bool {
        self.objective != 1.0 || self.constraints.iter().any(|&d| d != 1.0)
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
