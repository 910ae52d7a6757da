//! The `f64` problem that solvers consume.

use super::Bounds;
use crate::ad::{EvalResult, SparsityPattern};
use serde::Serialize;

/// Dimensions, bounds, start point and names of an NLP.
#[derive(Debug, Clone, Serialize)]
pub struct ProblemInfo {
    /// Problem name.
    pub name: String,
    /// Variable bounds x_L, x_U.
    pub variable_bounds: Bounds,
    /// Constraint bounds g_L, g_U.
    pub constraint_bounds: Bounds,
    /// Start point x0.
    pub start: Vec<f64>,
    /// Variable names.
    pub variable_names: Vec<String>,
    /// Constraint names.
    pub constraint_names: Vec<String>,
}

impl ProblemInfo {
    /// Number of variables n.
    pub fn n(&self) -> usize {
        self.start.len()
    }

    /// Number of constraints m.
    pub fn m(&self) -> usize {
        self.constraint_bounds.len()
    }
}

/// An NLP in `f64` with fixed sparsity patterns: what the solvers (and the derivative checker)
/// consume. Every evaluation may fail with an [`EvalError`](crate::ad::EvalError).
pub trait Nlp {
    /// Dimensions, bounds, start point and names.
    fn info(&self) -> &ProblemInfo;
    /// Objective value f(x).
    fn objective(&self, x: &[f64]) -> EvalResult<f64>;
    /// Objective gradient ∇f(x) into `g` (length n).
    fn gradient(&self, x: &[f64], g: &mut [f64]) -> EvalResult<()>;
    /// Constraint values g(x) into `c` (length m).
    fn constraints(&self, x: &[f64], c: &mut [f64]) -> EvalResult<()>;
    /// Pattern of the constraint Jacobian (m × n).
    fn jacobian_pattern(&self) -> &SparsityPattern;
    /// Jacobian values at x, in pattern order.
    fn jacobian(&self, x: &[f64], values: &mut [f64]) -> EvalResult<()>;
    /// Pattern of the lower triangle of the Lagrangian Hessian (n × n).
    fn hessian_pattern(&self) -> &SparsityPattern;
    /// Lower-triangle values of ∇²(σ f + Σ λ_j g_j) at x, in pattern order.
    fn hessian(&self, x: &[f64], sigma: f64, lambda: &[f64], values: &mut [f64]) -> EvalResult<()>;
}

/// (g(x), f(x)) stacked: the constraint rows first, the objective last.
pub(super) fn stacked_values(nlp: &dyn Nlp, x: &[f64], out: &mut [f64]) -> EvalResult<()> {
    let m = nlp.info().m();
    nlp.constraints(x, &mut out[..m])?;
    out[m] = nlp.objective(x)?;
    Ok(())
}

/// Checks what a solver relies on before it evaluates or indexes anything: every length of the
/// [`ProblemInfo`] matches n and m, no bound pair is crossed or NaN, the start point is finite,
/// and both sparsity patterns have the problem's dimensions and (the Hessian) only
/// lower-triangle entries (range and order are [`SparsityPattern::new`]'s invariant).
pub fn validate(nlp: &dyn Nlp) -> Result<(), String> {
    let info = nlp.info();
    let (n, m) = (info.n(), info.m());
    let vb = &info.variable_bounds;
    let cb = &info.constraint_bounds;
    if vb.lower.len() != n || vb.upper.len() != n || info.variable_names.len() != n {
        return Err(format!(
            "variable bounds or names do not have length n = {n}"
        ));
    }
    if cb.upper.len() != m || info.constraint_names.len() != m {
        return Err(format!(
            "constraint bounds or names do not have length m = {m}"
        ));
    }
    check_bounds(vb, &info.variable_names, "variable")?;
    check_bounds(cb, &info.constraint_names, "constraint")?;
    if let Some(i) = info.start.iter().position(|v| !v.is_finite()) {
        return Err(format!(
            "start value of '{}' is {}",
            info.variable_names[i], info.start[i]
        ));
    }
    check_pattern(nlp.jacobian_pattern(), "Jacobian", m, n, false)?;
    check_pattern(nlp.hessian_pattern(), "Hessian", n, n, true)
}

fn check_bounds(bounds: &Bounds, names: &[String], what: &str) -> Result<(), String> {
    let (lo, hi) = (&bounds.lower, &bounds.upper);
    match (0..lo.len()).find(|&i| lo[i].is_nan() || hi[i].is_nan() || lo[i] > hi[i]) {
        Some(i) => Err(format!(
            "{what} '{}' has lower bound {} > upper bound {}",
            names[i], lo[i], hi[i]
        )),
        None => Ok(()),
    }
}

fn check_pattern(
    p: &SparsityPattern,
    what: &str,
    nrows: usize,
    ncols: usize,
    lower: bool,
) -> Result<(), String> {
    if (p.nrows(), p.ncols()) != (nrows, ncols) {
        return Err(format!(
            "the {what} pattern is {} x {}, expected {nrows} x {ncols}",
            p.nrows(),
            p.ncols()
        ));
    }
    match p.entries().enumerate().find(|&(_, (r, c))| lower && r < c) {
        Some((k, (r, c))) => Err(format!(
            "the {what} pattern's entry {k}, ({r}, {c}), is above the diagonal"
        )),
        None => Ok(()),
    }
}
