//! The NLP in the interior-point form: primal w = (x, s) with slacks s for the inequality
//! rows, bounds w_L ≤ w ≤ w_U (variable bounds relaxed by `bound_relax_factor`), and equality constraints
//! h(w) = 0 with h_j = g_j(x) − g_L,j on equality rows and h_j = g_j(x) − s_k on inequality
//! rows (Wächter & Biegler 2006, Sec. 3.1), all scaled by [`Scaling`] (objective and
//! constraint values, their derivatives and the slack bounds). Evaluations are checked for
//! NaN/Inf (the framework counts and times them).

use crate::ad::{EvalError, SparsityPattern};
use crate::nlp::Nlp;
use crate::solve::Scaling;

/// A failed evaluation: which function, and why.
#[derive(Debug, Clone)]
pub(crate) struct EvalFailure {
    pub what: &'static str,
    pub reason: String,
}

impl EvalFailure {
    fn from_error(what: &'static str, e: EvalError) -> Self {
        Self { what, reason: e.0 }
    }
}

type Eval<T> = Result<T, EvalFailure>;

fn finite(what: &'static str, values: &[f64]) -> Eval<()> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(EvalFailure {
            what,
            reason: format!("entry {i} is {}", values[i]),
        }),
    }
}

/// The interior-point view of an [`Nlp`].
pub(crate) struct Problem<'a> {
    pub nlp: &'a dyn Nlp,
    /// Model variables.
    pub n: usize,
    /// Model constraints (= number of multipliers y).
    pub m: usize,
    /// For each slack, its model row.
    pub slack_rows: Vec<usize>,
    /// For each model row, its slack (inequality rows only).
    pub row_slack: Vec<Option<usize>>,
    /// Relaxed lower bounds of w (−∞ if none).
    pub lower: Vec<f64>,
    /// Relaxed upper bounds of w (+∞ if none).
    pub upper: Vec<f64>,
    /// Indices of w with a finite lower bound.
    pub has_lower: Vec<usize>,
    /// Indices of w with a finite upper bound.
    pub has_upper: Vec<usize>,
    /// The factors d_f, d_c of the scaled problem (identity until [`Problem::set_scaling`]).
    pub scaling: Scaling,
    g: std::cell::RefCell<Vec<f64>>,
}

fn relax(bound: f64, factor: f64, sign: f64) -> f64 {
    if bound.is_finite() {
        bound + sign * factor * bound.abs().max(1.0)
    } else {
        bound
    }
}

impl<'a> Problem<'a> {
    /// Builds the slack structure and relaxed bounds.
    pub fn new(nlp: &'a dyn Nlp, relax_factor: f64) -> Self {
        let info = nlp.info();
        let (n, m) = (info.n(), info.m());
        let (gl, gu) = (&info.constraint_bounds.lower, &info.constraint_bounds.upper);
        let slack_rows: Vec<usize> = (0..m).filter(|&j| gl[j] != gu[j]).collect();
        let mut row_slack = vec![None; m];
        for (k, &j) in slack_rows.iter().enumerate() {
            row_slack[j] = Some(k);
        }
        let xb = &info.variable_bounds;
        let lower_raw = xb
            .lower
            .iter()
            .copied()
            .chain(slack_rows.iter().map(|&j| gl[j]));
        let upper_raw = xb
            .upper
            .iter()
            .copied()
            .chain(slack_rows.iter().map(|&j| gu[j]));
        // Variable bounds are relaxed (the framework puts fixed variables back at their value,
        // and projects x with honor_original_bounds); slack bounds are not, so a solution
        // satisfies the original constraint bounds to the feasibility tolerance.
        let factor = |i: usize| if i < n { relax_factor } else { 0.0 };
        let lower: Vec<f64> = lower_raw
            .enumerate()
            .map(|(i, b)| relax(b, factor(i), -1.0))
            .collect();
        let upper: Vec<f64> = upper_raw
            .enumerate()
            .map(|(i, b)| relax(b, factor(i), 1.0))
            .collect();
        let has_lower = (0..lower.len()).filter(|&i| lower[i].is_finite()).collect();
        let has_upper = (0..upper.len()).filter(|&i| upper[i].is_finite()).collect();
        Self {
            nlp,
            n,
            m,
            slack_rows,
            row_slack,
            lower,
            upper,
            has_lower,
            has_upper,
            scaling: Scaling::identity(m),
            g: std::cell::RefCell::new(vec![0.0; m]),
        }
    }

    /// Scales the problem by `scaling` (on the unscaled problem): values, derivatives and
    /// the slack bounds d_c,j g_L,j ≤ s ≤ d_c,j g_U,j.
    pub fn set_scaling(&mut self, scaling: Scaling) {
        for (k, &j) in self.slack_rows.iter().enumerate() {
            let dc = scaling.constraints[j];
            self.lower[self.n + k] *= dc;
            self.upper[self.n + k] *= dc;
        }
        self.scaling = scaling;
    }

    /// Length of w = n + number of slacks.
    pub fn nw(&self) -> usize {
        self.lower.len()
    }

    /// d_f f(x).
    pub fn objective(&self, w: &[f64]) -> Eval<f64> {
        let f = self
            .nlp
            .objective(&w[..self.n])
            .map_err(|e| EvalFailure::from_error("objective", e))?;
        finite("objective", &[f])?;
        Ok(self.scaling.objective * f)
    }

    /// d_f ∇_w f (zero on the slacks).
    pub fn gradient(&self, w: &[f64], grad: &mut [f64]) -> Eval<()> {
        grad.fill(0.0);
        let g = &mut grad[..self.n];
        self.nlp
            .gradient(&w[..self.n], g)
            .map_err(|e| EvalFailure::from_error("gradient", e))?;
        finite("objective gradient", g)?;
        g.iter_mut().for_each(|v| *v *= self.scaling.objective);
        Ok(())
    }

    /// d_c g(x) at w (scaled model constraint values).
    pub fn constraint_values(&self, w: &[f64], g: &mut [f64]) -> Eval<()> {
        self.nlp
            .constraints(&w[..self.n], g)
            .map_err(|e| EvalFailure::from_error("constraints", e))?;
        finite("constraints", g)?;
        for (g, dc) in g.iter_mut().zip(&self.scaling.constraints) {
            *g *= dc;
        }
        Ok(())
    }

    /// h(w): d_c,j (g_j − g_L,j) on equality rows, d_c,j g_j − s_k on inequality rows.
    pub fn residual(&self, w: &[f64], h: &mut [f64]) -> Eval<()> {
        let mut g = self.g.borrow_mut();
        self.constraint_values(w, &mut g)?;
        let gl = &self.nlp.info().constraint_bounds.lower;
        for j in 0..self.m {
            h[j] = match self.row_slack[j] {
                Some(k) => g[j] - w[self.n + k],
                None => g[j] - self.scaling.constraints[j] * gl[j],
            };
        }
        Ok(())
    }

    /// The model's Jacobian pattern (rows = model constraints, columns = x).
    pub fn jacobian_pattern(&self) -> &SparsityPattern {
        self.nlp.jacobian_pattern()
    }

    /// Scaled model Jacobian values d_c,j ∂g_j/∂x at w.
    pub fn jacobian(&self, w: &[f64], values: &mut [f64]) -> Eval<()> {
        self.nlp
            .jacobian(&w[..self.n], values)
            .map_err(|e| EvalFailure::from_error("Jacobian", e))?;
        finite("constraint Jacobian", values)?;
        let rows = self.jacobian_pattern().rows();
        for (v, &r) in values.iter_mut().zip(rows) {
            *v *= self.scaling.constraints[r];
        }
        Ok(())
    }

    /// The model's lower Hessian pattern.
    pub fn hessian_pattern(&self) -> &SparsityPattern {
        self.nlp.hessian_pattern()
    }

    /// Lower Hessian values of σ d_f f + Σ y_j d_c,j g_j at w.
    pub fn hessian(&self, w: &[f64], sigma: f64, y: &[f64], values: &mut [f64]) -> Eval<()> {
        let sigma = sigma * self.scaling.objective;
        let y: Vec<f64> = y
            .iter()
            .zip(&self.scaling.constraints)
            .map(|(y, dc)| y * dc)
            .collect();
        self.nlp
            .hessian(&w[..self.n], sigma, &y, values)
            .map_err(|e| EvalFailure::from_error("Hessian", e))?;
        finite("Lagrangian Hessian", values)
    }

    /// h + J Δw: the residual that the linearisation at w predicts after the step Δw (the
    /// slack columns are −I on the inequality rows).
    pub fn linearised_residual(&self, jac: &[f64], h: &[f64], dw: &[f64], out: &mut [f64]) {
        out.copy_from_slice(h);
        self.jacobian_pattern().add_times(jac, dw, out);
        for (k, &j) in self.slack_rows.iter().enumerate() {
            out[j] -= dw[self.n + k];
        }
    }

    /// Jᵀ y in w-space (the slack columns are −I on the inequality rows).
    pub fn jacobian_transpose_times(&self, jac: &[f64], y: &[f64], out: &mut [f64]) {
        out.fill(0.0);
        self.jacobian_pattern().add_transpose_times(jac, y, out);
        for (k, &j) in self.slack_rows.iter().enumerate() {
            out[self.n + k] -= y[j];
        }
    }
}
