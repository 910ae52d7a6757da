//! Fixed variables (x_L = x_U) taken out of the problem, IPOPT's default
//! `fixed_variable_treatment=make_parameter`: the algorithm sees only the free variables, the
//! fixed ones are evaluated at exactly their value, and their bound multipliers are recovered
//! afterwards from the stationarity condition ∇f + Jᵀλ − z_L + z_U = 0 (eq. (4) of Wächter &
//! Biegler 2006 restricted to those components).

use super::callback::{Flow, Snapshot};
use super::report::Solution;
use super::warm_start::WarmStart;
use crate::ad::{EvalResult, SparsityPattern};
use crate::nlp::{Bounds, Nlp, ProblemInfo};
use std::cell::RefCell;

/// The problem over the free variables of `full`, the fixed ones held at their value.
pub(crate) struct WithoutFixed<'a> {
    full: &'a dyn Nlp,
    /// Index in the full problem of each free variable, ascending.
    free: Vec<usize>,
    info: ProblemInfo,
    jacobian_pattern: SparsityPattern,
    /// Position in the full Jacobian's values of each kept entry.
    jacobian_kept: Vec<usize>,
    hessian_pattern: SparsityPattern,
    hessian_kept: Vec<usize>,
    /// The full x: the fixed values, and the free ones of the latest evaluation.
    x: RefCell<Vec<f64>>,
    /// Full-length values the evaluations gather from.
    values: RefCell<Vec<f64>>,
}

impl<'a> WithoutFixed<'a> {
    /// The reduced problem, or `None` when no variable is fixed or every one is (then there is
    /// nothing to remove, or nothing left to solve for, and the problem is solved as it is with
    /// its fixed variables' bounds relaxed).
    pub fn new(full: &'a dyn Nlp) -> Option<Self> {
        let info = full.info();
        let bounds = &info.variable_bounds;
        let free: Vec<usize> = (0..info.n())
            .filter(|&i| bounds.lower[i] != bounds.upper[i])
            .collect();
        if free.len() == info.n() || free.is_empty() {
            return None;
        }
        let mut reduced_index = vec![None; info.n()];
        for (k, &i) in free.iter().enumerate() {
            reduced_index[i] = Some(k);
        }
        let (m, n_free) = (info.m(), free.len());
        let (jacobian_pattern, jacobian_kept) =
            keep(full.jacobian_pattern(), (m, n_free), |r, c| {
                Some((r, reduced_index[c]?))
            });
        let (hessian_pattern, hessian_kept) =
            keep(full.hessian_pattern(), (n_free, n_free), |r, c| {
                Some((reduced_index[r]?, reduced_index[c]?))
            });
        let pick = |v: &[f64]| free.iter().map(|&i| v[i]).collect::<Vec<_>>();
        let mut x = info.start.clone();
        for i in (0..info.n()).filter(|&i| reduced_index[i].is_none()) {
            x[i] = bounds.lower[i];
        }
        let reduced = ProblemInfo {
            name: info.name.clone(),
            variable_bounds: Bounds {
                lower: pick(&bounds.lower),
                upper: pick(&bounds.upper),
            },
            constraint_bounds: info.constraint_bounds.clone(),
            start: pick(&info.start),
            variable_names: free
                .iter()
                .map(|&i| info.variable_names[i].clone())
                .collect(),
            constraint_names: info.constraint_names.clone(),
        };
        let values = info
            .n()
            .max(full.jacobian_pattern().nnz())
            .max(full.hessian_pattern().nnz());
        Some(Self {
            full,
            free,
            info: reduced,
            jacobian_pattern,
            jacobian_kept,
            hessian_pattern,
            hessian_kept,
            x: RefCell::new(x),
            values: RefCell::new(vec![0.0; values]),
        })
    }

    /// A warm start of the full problem restricted to the free variables.
    pub fn reduce_warm_start(&self, warm: &WarmStart) -> WarmStart {
        let pick = |v: &[f64]| {
            if v.is_empty() {
                Vec::new()
            } else {
                self.free.iter().map(|&i| v[i]).collect()
            }
        };
        WarmStart {
            x: pick(&warm.x),
            lambda: warm.lambda.clone(),
            z_lower: pick(&warm.z_lower),
            z_upper: pick(&warm.z_upper),
            mu: warm.mu,
        }
    }

    /// `reduced` (of this problem's free variables) written into `full` (the full problem's
    /// length): free entries copied, fixed entries set to `fixed`.
    fn expand_into(&self, reduced: &[f64], fixed: &dyn Fn(usize) -> f64, full: &mut [f64]) {
        let mut next = self.free.iter().zip(reduced).peekable();
        for (i, slot) in full.iter_mut().enumerate() {
            *slot = match next.next_if(|&(&k, _)| k == i) {
                Some((_, &v)) => v,
                None => fixed(i),
            };
        }
    }

    /// The reduced problem's (x, z_L, z_U) in the full problem's variables: fixed variables
    /// at their value, their bound multipliers 0.
    fn expand_point(&self, x: &[f64], z_lower: &[f64], z_upper: &[f64]) -> [Vec<f64>; 3] {
        let bounds = &self.full.info().variable_bounds;
        let expand = |reduced: &[f64], fixed: &dyn Fn(usize) -> f64| {
            let mut full = vec![0.0; self.full.info().n()];
            self.expand_into(reduced, fixed, &mut full);
            full
        };
        [
            expand(x, &|i| bounds.lower[i]),
            expand(z_lower, &|_| 0.0),
            expand(z_upper, &|_| 0.0),
        ]
    }

    /// `callback`'s answer to the snapshot `s` of the reduced problem expanded to the full one
    /// (see [`Self::expand_point`]).
    pub fn expanded(&self, s: &Snapshot<'_>, callback: &mut super::Callback<'_>) -> Flow {
        let [x, z_lower, z_upper] = self.expand_point(s.x, s.z_lower, s.z_upper);
        callback(&Snapshot {
            x: &x,
            z_lower: &z_lower,
            z_upper: &z_upper,
            ..*s
        })
    }

    /// The solution of the full problem from the reduced one's: x with the fixed values, and
    /// the fixed variables' bound multipliers from r = ∇f + Jᵀλ (z_L − z_U = r, each ≥ 0);
    /// with `duals` false (`make_parameter_nodual`) they are 0. Multipliers stay 0 when the
    /// derivatives cannot be evaluated at the point.
    pub fn expand_solution(&self, reduced: Solution, duals: bool) -> Solution {
        let bounds = &self.full.info().variable_bounds;
        let [x, mut z_lower, mut z_upper] =
            self.expand_point(&reduced.x, &reduced.z_lower, &reduced.z_upper);
        if duals && let Ok(r) = self.lagrangian_gradient(&x, &reduced.lambda) {
            for i in (0..x.len()).filter(|&i| bounds.lower[i] == bounds.upper[i]) {
                z_lower[i] = r[i].max(0.0);
                z_upper[i] = (-r[i]).max(0.0);
            }
        }
        Solution {
            x,
            z_lower,
            z_upper,
            ..reduced
        }
    }

    /// ∇f(x) + J(x)ᵀλ of the full problem.
    fn lagrangian_gradient(&self, x: &[f64], lambda: &[f64]) -> EvalResult<Vec<f64>> {
        let mut r = vec![0.0; x.len()];
        self.full.gradient(x, &mut r)?;
        let pattern = self.full.jacobian_pattern();
        let mut values = vec![0.0; pattern.nnz()];
        self.full.jacobian(x, &mut values)?;
        pattern.add_transpose_times(&values, lambda, &mut r);
        Ok(r)
    }

    /// Runs `eval` on the full problem at `x` expanded with the fixed values, and gathers
    /// the `kept` entries of the full values it writes into `out`.
    fn gather(
        &self,
        x: &[f64],
        kept: impl Iterator<Item = usize>,
        out: &mut [f64],
        eval: impl FnOnce(&[f64], &mut [f64]) -> EvalResult<()>,
    ) -> EvalResult<()> {
        let mut values = self.values.borrow_mut();
        self.at(x, |x| eval(x, &mut values))?;
        for (v, k) in out.iter_mut().zip(kept) {
            *v = values[k];
        }
        Ok(())
    }

    /// Runs `eval` on the full problem at `x` expanded with the fixed values.
    fn at<T>(&self, x: &[f64], eval: impl FnOnce(&[f64]) -> T) -> T {
        let mut full_x = self.x.borrow_mut();
        for (&i, &v) in self.free.iter().zip(x) {
            full_x[i] = v;
        }
        eval(&full_x)
    }
}

/// The entries of `pattern` that `map` keeps, renumbered by it into a `shape` pattern, and the
/// position of each in `pattern`. `map` renumbers monotonically, so the column-then-row order
/// is kept.
fn keep(
    pattern: &SparsityPattern,
    (nrows, ncols): (usize, usize),
    map: impl Fn(usize, usize) -> Option<(usize, usize)>,
) -> (SparsityPattern, Vec<usize>) {
    let mut rows = Vec::new();
    let mut cols = Vec::new();
    let mut kept = Vec::new();
    for (k, (r, c)) in pattern.entries().enumerate() {
        if let Some((r, c)) = map(r, c) {
            rows.push(r);
            cols.push(c);
            kept.push(k);
        }
    }
    let reduced = SparsityPattern::new(nrows, ncols, rows, cols)
        .expect("a monotone renumbering keeps the pattern sorted and in range");
    (reduced, kept)
}

impl Nlp for WithoutFixed<'_> {
    fn info(&self) -> &ProblemInfo {
        &self.info
    }

    fn objective(&self, x: &[f64]) -> EvalResult<f64> {
        self.at(x, |x| self.full.objective(x))
    }

    fn gradient(&self, x: &[f64], g: &mut [f64]) -> EvalResult<()> {
        let free = self.free.iter().copied();
        self.gather(x, free, g, |x, v| self.full.gradient(x, &mut v[..x.len()]))
    }

    fn constraints(&self, x: &[f64], c: &mut [f64]) -> EvalResult<()> {
        self.at(x, |x| self.full.constraints(x, c))
    }

    fn jacobian_pattern(&self) -> &SparsityPattern {
        &self.jacobian_pattern
    }

    fn jacobian(&self, x: &[f64], values: &mut [f64]) -> EvalResult<()> {
        let kept = self.jacobian_kept.iter().copied();
        let nnz = self.full.jacobian_pattern().nnz();
        self.gather(x, kept, values, |x, v| self.full.jacobian(x, &mut v[..nnz]))
    }

    fn hessian_pattern(&self) -> &SparsityPattern {
        &self.hessian_pattern
    }

    fn hessian(&self, x: &[f64], sigma: f64, lambda: &[f64], values: &mut [f64]) -> EvalResult<()> {
        let kept = self.hessian_kept.iter().copied();
        let nnz = self.full.hessian_pattern().nnz();
        self.gather(x, kept, values, |x, v| {
            self.full.hessian(x, sigma, lambda, &mut v[..nnz])
        })
    }
}
