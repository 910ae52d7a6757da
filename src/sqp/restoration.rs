//! The SQP method's feasibility restoration phase. Where the QP step cannot be computed or
//! the line search finds no acceptable point, the iteration minimises the constraint
//! violation near the point x_R where it stopped (the problem of the interior-point method's
//! phase, Wächter & Biegler 2006, eq. (30), on the NLP's own rows instead of its slack form):
//!
//! ```text
//! min  ρ Σ (p_i + n_i) + ζ/2 Σ D_j² (x_j − x_R,j)²
//! s.t. c_L ≤ c(x) − p + n ≤ c_U,   x_L ≤ x ≤ x_U,   p, n ≥ 0
//! ```
//!
//! with IPOPT's ρ = 1000 (`resto_penalty_parameter`), D_j = min(1, 1/|x_R,j|) and
//! ζ = √‖v(c(x_R))‖∞ for the violation v of the rows' bounds (the interior-point method's
//! ζ = √μ_R with μ_R = max(μ, ‖h‖∞)). Its linearisation is consistent at every
//! point (p and n absorb any violation), so the same SQP iteration solves it without the
//! elastic mode. The phase ends at the first iterate whose x the regular phase's filter,
//! augmented by (θ_R, f_R), accepts with θ ≤ κ_resto θ_R (Fletcher & Leyffer 2002 return
//! from their restoration phase the same way).

use crate::ad::{EvalResult, SparsityPattern};
use crate::nlp::{Bounds, Nlp, ProblemInfo};
use crate::solve::proximity::{MergedHessian, Proximity};
use std::cell::RefCell;

/// ρ, the weight of the violation against the proximity term (IPOPT's
/// `resto_penalty_parameter`).
const PENALTY: f64 = 1000.0;

/// The restoration problem over v = (x, p, n).
pub(super) struct FeasibilityNlp<'a> {
    nlp: &'a dyn Nlp,
    /// ζ/2 Σ D_j² (x_j − x_R,j)².
    proximity: Proximity,
    info: ProblemInfo,
    jacobian: SparsityPattern,
    hessian: MergedHessian,
    /// The last x at which c(x) was evaluated, and c(x): the return test reads the model's
    /// constraint values at a restoration iterate from here instead of evaluating them again.
    model_constraints: RefCell<(Vec<f64>, Vec<f64>)>,
}

impl<'a> FeasibilityNlp<'a> {
    /// The restoration problem at x_R with constraint values `c` there; its start is x_R with
    /// p and n the violation of each row's bounds (so that every row holds).
    pub fn new(nlp: &'a dyn Nlp, x_r: &[f64], c: &[f64]) -> Self {
        let model = nlp.info();
        let (n, m) = (model.n(), model.m());
        let cb = &model.constraint_bounds;
        let above: Vec<f64> = (0..m).map(|i| (c[i] - cb.upper[i]).max(0.0)).collect();
        let below: Vec<f64> = (0..m).map(|i| (cb.lower[i] - c[i]).max(0.0)).collect();
        let largest = above.iter().chain(&below).fold(0.0f64, |a, &v| a.max(v));
        let mut names = model.variable_names.clone();
        names.extend((0..m).map(|i| format!("p[{i}]")));
        names.extend((0..m).map(|i| format!("n[{i}]")));
        let vb = &model.variable_bounds;
        let info = ProblemInfo {
            name: format!("restoration of {}", model.name),
            variable_bounds: Bounds {
                lower: vb.lower.iter().copied().chain(vec![0.0; 2 * m]).collect(),
                upper: vb
                    .upper
                    .iter()
                    .copied()
                    .chain(vec![f64::INFINITY; 2 * m])
                    .collect(),
            },
            constraint_bounds: cb.clone(),
            start: x_r.iter().chain(&above).chain(&below).copied().collect(),
            variable_names: names,
            constraint_names: model.constraint_names.clone(),
        };
        // Columns: x (the model's), then p and n with one entry each in their row.
        let model_jacobian = nlp.jacobian_pattern();
        let (mut rows, mut cols) = (
            model_jacobian.rows().to_vec(),
            model_jacobian.cols().to_vec(),
        );
        rows.extend((0..m).chain(0..m));
        cols.extend(n..n + 2 * m);
        let jacobian = SparsityPattern::new(m, n + 2 * m, rows, cols)
            .expect("the model's columns, then one entry per p and n column");
        let hessian = MergedHessian::new(nlp.hessian_pattern(), n, n + 2 * m);
        Self {
            nlp,
            proximity: Proximity::new(x_r, largest.sqrt()),
            info,
            jacobian,
            hessian,
            model_constraints: RefCell::default(),
        }
    }

    /// c(x) of the model, from the last constraint evaluation when it was at `x`.
    pub fn model_constraints_at(&self, x: &[f64]) -> EvalResult<Vec<f64>> {
        let cached = self.model_constraints.borrow();
        if cached.0 == x {
            return Ok(cached.1.clone());
        }
        drop(cached);
        let mut c = vec![0.0; self.info.m()];
        self.nlp.constraints(x, &mut c)?;
        Ok(c)
    }

    /// The number of the model's variables: x is `v[..n]`.
    pub fn n(&self) -> usize {
        self.proximity.len()
    }
}

impl Nlp for FeasibilityNlp<'_> {
    fn info(&self) -> &ProblemInfo {
        &self.info
    }

    fn objective(&self, v: &[f64]) -> EvalResult<f64> {
        Ok(PENALTY * v[self.n()..].iter().sum::<f64>() + self.proximity.value(v))
    }

    fn gradient(&self, v: &[f64], g: &mut [f64]) -> EvalResult<()> {
        self.proximity.gradient(v, g);
        g[self.n()..].fill(PENALTY);
        Ok(())
    }

    fn constraints(&self, v: &[f64], c: &mut [f64]) -> EvalResult<()> {
        let n = self.n();
        let m = c.len();
        self.nlp.constraints(&v[..n], c)?;
        let mut cached = self.model_constraints.borrow_mut();
        cached.0.clear();
        cached.0.extend_from_slice(&v[..n]);
        cached.1.clear();
        cached.1.extend_from_slice(c);
        drop(cached);
        for (i, ci) in c.iter_mut().enumerate() {
            *ci += v[n + m + i] - v[n + i];
        }
        Ok(())
    }

    fn jacobian_pattern(&self) -> &SparsityPattern {
        &self.jacobian
    }

    fn jacobian(&self, v: &[f64], values: &mut [f64]) -> EvalResult<()> {
        let m = self.info.m();
        let (model, rest) = values.split_at_mut(values.len() - 2 * m);
        self.nlp.jacobian(&v[..self.n()], model)?;
        let (p, n) = rest.split_at_mut(m);
        p.fill(-1.0);
        n.fill(1.0);
        Ok(())
    }

    fn hessian_pattern(&self) -> &SparsityPattern {
        &self.hessian.pattern
    }

    fn hessian(&self, v: &[f64], sigma: f64, lambda: &[f64], values: &mut [f64]) -> EvalResult<()> {
        let weights = &self.proximity.weights;
        self.hessian.evaluate(sigma, weights, values, |model| {
            self.nlp.hessian(&v[..self.n()], 0.0, lambda, model)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::Hs071;
    use crate::nlp::ModelNlp;

    #[test]
    fn the_restoration_problem_starts_feasible_and_its_derivatives_are_the_models() {
        let model = ModelNlp::exact(Hs071).unwrap();
        let x_r = [1.0, 5.0, 5.0, 1.0];
        let mut c = vec![0.0; 2];
        model.constraints(&x_r, &mut c).unwrap();
        let feasibility = FeasibilityNlp::new(&model, &x_r, &c);
        let v0 = feasibility.info().start.clone();
        // hs071: x₁x₂x₃x₄ ≥ 25 holds at x_R (25), Σx² = 40 reads 52: p₂ = 12.
        assert_eq!(&v0[4..], &[0.0, 12.0, 0.0, 0.0]);
        let mut cv = vec![0.0; 2];
        feasibility.constraints(&v0, &mut cv).unwrap();
        let cb = &feasibility.info().constraint_bounds;
        for (i, v) in cv.iter().enumerate() {
            assert!(*v >= cb.lower[i] - 1e-12 && *v <= cb.upper[i] + 1e-12);
        }
        assert_eq!(feasibility.objective(&v0).unwrap(), 12.0 * PENALTY);
        // The merged Hessian: the model's constraint part plus σ ζ D² on the diagonal.
        let lambda = [0.5, -2.0];
        let mut h = vec![0.0; feasibility.hessian_pattern().nnz()];
        feasibility.hessian(&v0, 1.0, &lambda, &mut h).unwrap();
        let mut model_h = vec![0.0; model.hessian_pattern().nnz()];
        model.hessian(&x_r, 0.0, &lambda, &mut model_h).unwrap();
        let zeta = 12f64.sqrt();
        let pattern = feasibility.hessian_pattern();
        for (k, (&r, &col)) in pattern.rows().iter().zip(pattern.cols()).enumerate() {
            let mp = model.hessian_pattern();
            let from_model: f64 = (0..mp.nnz())
                .filter(|&q| mp.rows()[q] == r && mp.cols()[q] == col)
                .map(|q| model_h[q])
                .sum();
            let diagonal = if r == col {
                zeta * (1.0 / x_r[r]).min(1.0).powi(2)
            } else {
                0.0
            };
            assert!(
                (h[k] - from_model - diagonal).abs() < 1e-12,
                "entry ({r}, {col})"
            );
        }
    }
}
