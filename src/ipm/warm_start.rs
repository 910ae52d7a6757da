//! Warm start from a primal-dual point (IPOPT's `warm_start_init_point`): x and the slacks are
//! pushed into their bounds by the `warm_start_*` pushes, the bound multipliers are kept (at
//! least `warm_start_mult_bound_push`), the constraint multipliers are kept (clipped to
//! `warm_start_mult_init_max`), and μ₀ is given or taken from the point's complementarity.

use super::barrier::average_complementarity;
use super::init::{push_into, pushed_start};
use super::iterate::Iterate;
use super::problem::{EvalFailure, Problem};
use super::report::Solution;
use super::settings::Settings;
use crate::nlp::Nlp;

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
    pub(crate) fn check(&self, names: &[String], m: usize) -> Result<(), String> {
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

/// The warm-started iterate and μ₀. Slack bound multipliers follow from λ (the slack column of
/// the Jacobian is −I, so z_L,s − z_U,s = −λ_j on inequality row j).
pub(crate) fn warm_point<N: Nlp>(
    p: &Problem<'_, N>,
    s: &Settings,
    warm: &WarmStart,
) -> Result<(Iterate, f64), EvalFailure> {
    let n = p.n;
    let mut w = pushed_start(p, &warm.x, s.warm_start_bound_push, s.warm_start_bound_frac);
    let mut g = vec![0.0; p.m];
    if !p.slack_rows.is_empty() {
        p.constraint_values(&w, &mut g)?;
    }
    for (k, &j) in p.slack_rows.iter().enumerate() {
        let i = n + k;
        w.push(push_into(
            g[j],
            p.lower[i],
            p.upper[i],
            s.warm_start_slack_bound_push,
            s.warm_start_slack_bound_frac,
        ));
    }
    let clip = s.warm_start_mult_init_max;
    let y: Vec<f64> = p
        .scaled_multipliers(&warm.lambda)
        .iter()
        .map(|v| v.clamp(-clip, clip))
        .collect();
    let floor = s.warm_start_mult_bound_push;
    let df = p.scaling.objective;
    let given = |z: &[f64], i: usize| z.get(i).map_or(0.0, |z| z * df);
    let lambda = |j: usize| y.get(j).copied().unwrap_or(0.0);
    let (mut zl, mut zu) = (vec![0.0; p.nw()], vec![0.0; p.nw()]);
    for &i in &p.has_lower {
        let z = if i < n {
            given(&warm.z_lower, i)
        } else {
            -lambda(p.slack_rows[i - n])
        };
        zl[i] = z.clamp(floor, clip);
    }
    for &i in &p.has_upper {
        let z = if i < n {
            given(&warm.z_upper, i)
        } else {
            lambda(p.slack_rows[i - n])
        };
        zu[i] = z.clamp(floor, clip);
    }
    let it = Iterate { w, y, zl, zu };
    let mu = warm.mu.unwrap_or_else(|| mean_complementarity(p, &it, s));
    Ok((it, mu))
}

/// The mean complementarity of the warm point, within [max(mu_min, tol/10), mu_init].
fn mean_complementarity<N: Nlp>(p: &Problem<'_, N>, it: &Iterate, s: &Settings) -> f64 {
    average_complementarity(p, it).map_or(s.mu_init, |mean| {
        mean.clamp(s.mu_min.max(s.tol / 10.0), s.mu_init)
    })
}
