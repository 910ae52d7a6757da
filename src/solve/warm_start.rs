//! A primal-dual point to start a solve from (IPOPT's `warm_start_init_point`), checked by the
//! framework against the problem before any algorithm uses it.

use super::report::Solution;

/// A primal-dual point to start a solve from, in the model's variables.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct WarmStart {
    /// Variables x (length n).
    pub x: Vec<f64>,
    /// Constraint multipliers λ (length m, IPOPT's sign convention); empty: the least-squares
    /// estimate of a cold start.
    pub lambda: Vec<f64>,
    /// Multipliers of the lower variable bounds (length n); empty: `warm_start_mult_bound_push`.
    pub z_lower: Vec<f64>,
    /// Multipliers of the upper variable bounds (length n); empty: `warm_start_mult_bound_push`.
    pub z_upper: Vec<f64>,
    /// Initial barrier parameter of the scaled problem (as IPOPT's `mu_init`); `None`: the
    /// mean complementarity of the pushed point, kept within [`mu_min`, `mu_init`].
    pub mu: Option<f64>,
}

impl WarmStart {
    /// The primal-dual point of a previous solution.
    pub fn from_solution(solution: &Solution) -> Self {
        Self {
            x: solution.x.clone(),
            lambda: solution.lambda.clone(),
            z_lower: solution.z_lower.clone(),
            z_upper: solution.z_upper.clone(),
            mu: None,
        }
    }

    /// Lengths and finiteness against a problem with `names` variables and `m` constraints.
    pub fn check(&self, names: &[String], m: usize) -> Result<(), String> {
        let n = names.len();
        let lengths = [
            ("x", self.x.len(), n, false),
            ("lambda", self.lambda.len(), m, true),
            ("z_lower", self.z_lower.len(), n, true),
            ("z_upper", self.z_upper.len(), n, true),
        ];
        for (what, len, want, may_be_empty) in lengths {
            if len != want && !(may_be_empty && len == 0) {
                return Err(format!(
                    "warm start: {what} has length {len}, expected {want}"
                ));
            }
        }
        if let Some(i) = self.x.iter().position(|v| !v.is_finite()) {
            return Err(format!("warm start: x of '{}' is {}", names[i], self.x[i]));
        }
        let duals = self.lambda.iter().chain(&self.z_lower).chain(&self.z_upper);
        if duals.clone().any(|v| !v.is_finite()) {
            return Err("warm start: a multiplier is not finite".into());
        }
        if self.mu.is_some_and(|mu| !(mu > 0.0 && mu.is_finite())) {
            return Err(format!("warm start: mu = {:?} must be positive", self.mu));
        }
        Ok(())
    }
}
