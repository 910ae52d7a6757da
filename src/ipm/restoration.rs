//! The feasibility restoration phase (Wächter & Biegler 2006, Sec. 3.3). From the iterate w_R
//! where the line search failed, the same interior-point machinery solves
//!
//! ```text
//! min  ρ Σ (p_j + n_j) + ζ/2 Σ D_i² (w_i − w_R,i)²
//! s.t. h(w) − p + n = 0,   w_L ≤ w ≤ w_U,   p, n ≥ 0          (eq. (30))
//! ```
//!
//! with D_i = min(1, 1/|w_R,i|) and ζ = √μ_R, μ_R = max(μ, ‖h(w_R)‖∞) the restoration phase's
//! starting barrier parameter (IPOPT lets ζ follow the restoration μ down; we keep it fixed, so
//! the restoration problem is one fixed NLP). The phase
//! returns when the original filter, augmented by (θ_R, φ_R), accepts a restoration iterate with
//! θ ≤ κ_resto θ_R; if the restoration problem converges first, the point is a local minimiser
//! of the constraint violation: the problem is locally infeasible.

use super::iterate::{Iterate, theta};
use super::problem::{EvalFailure, Problem};
use crate::ad::{EvalError, EvalResult, SparsityPattern};
use crate::nlp::{Bounds, Nlp, ProblemInfo};
use crate::solve::filter::Filter;
use crate::solve::proximity::{MergedHessian, Proximity};
use crate::solve::{NlpScalingMethod, Settings, WarmStart};
use std::cell::RefCell;

/// The restoration problem over v = (w, p, n), built on the original problem's evaluations (so
/// they are counted and timed there).
pub(crate) struct RestorationNlp<'p, 'a> {
    p: &'p Problem<'a>,
    /// ζ/2 Σ D_i² (w_i − w_R,i)².
    proximity: Proximity,
    rho: f64,
    info: ProblemInfo,
    jacobian: SparsityPattern,
    hessian: MergedHessian,
    /// The last w at which h(w) was evaluated, and h(w): the exit test reads the original
    /// problem's residual at a restoration iterate from here instead of evaluating it again.
    residual: RefCell<(Vec<f64>, Vec<f64>)>,
}

fn eval_error(e: EvalFailure) -> EvalError {
    EvalError(format!("{}: {}", e.what, e.reason))
}

/// The elastic start of eq. (33): n = r + √(r² + μ c/(2ρ)) with r = (μ − ρ c)/(2ρ), p = c + n,
/// the minimiser of ρ (p + n) − μ ln p − μ ln n on p − n = c (so h − p + n = 0 holds).
fn elastic_start(c: f64, mu: f64, rho: f64) -> (f64, f64) {
    let r = (mu - rho * c) / (2.0 * rho);
    let n = r + (r * r + mu * c / (2.0 * rho)).sqrt();
    (c + n, n)
}

impl<'p, 'a> RestorationNlp<'p, 'a> {
    /// The restoration problem at `it` (with residual `h`) for the restoration phase's starting
    /// barrier parameter μ_R; returns it with its warm start.
    pub fn new(
        p: &'p Problem<'a>,
        it: &Iterate,
        h: &[f64],
        mu_r: f64,
        rho: f64,
    ) -> (Self, WarmStart) {
        let (nw, m, n) = (p.nw(), p.m, p.n);
        let (elastic_p, elastic_n): (Vec<f64>, Vec<f64>) =
            h.iter().map(|&c| elastic_start(c, mu_r, rho)).unzip();
        let start: Vec<f64> =
            it.w.iter()
                .chain(&elastic_p)
                .chain(&elastic_n)
                .copied()
                .collect();
        let model = p.nlp.info();
        let mut names = model.variable_names.clone();
        names.extend(p.slack_rows.iter().map(|j| format!("slack[{j}]")));
        names.extend((0..m).map(|j| format!("p[{j}]")));
        names.extend((0..m).map(|j| format!("n[{j}]")));
        let info = ProblemInfo {
            name: format!("restoration of {}", model.name),
            variable_bounds: Bounds {
                lower: p.lower.iter().copied().chain(vec![0.0; 2 * m]).collect(),
                upper: p
                    .upper
                    .iter()
                    .copied()
                    .chain(vec![f64::INFINITY; 2 * m])
                    .collect(),
            },
            constraint_bounds: Bounds::equal(m, 0.0),
            start: start.clone(),
            variable_names: names,
            constraint_names: model.constraint_names.clone(),
        };
        // Columns in order: x (the model's), the slacks, p, n; one entry per slack, p and n.
        let model_jacobian = p.jacobian_pattern();
        let (mut rows, mut cols) = (
            model_jacobian.rows().to_vec(),
            model_jacobian.cols().to_vec(),
        );
        rows.extend(p.slack_rows.iter().copied().chain(0..m).chain(0..m));
        cols.extend((n..n + p.slack_rows.len()).chain(nw..nw + 2 * m));
        let jacobian = SparsityPattern::new(model_jacobian.nrows(), nw + 2 * m, rows, cols)
            .expect("the model's columns, then one entry per slack, p and n column");
        let hessian = MergedHessian::new(p.hessian_pattern(), nw, nw + 2 * m);
        let z_of = |z: &[f64]| z.iter().map(|v| v.min(rho)).collect::<Vec<f64>>();
        let mut z_lower = z_of(&it.zl);
        z_lower.extend(elastic_p.iter().chain(&elastic_n).map(|v| mu_r / v));
        let mut z_upper = z_of(&it.zu);
        z_upper.extend(vec![0.0; 2 * m]);
        let warm = WarmStart {
            x: start,
            lambda: vec![0.0; m],
            z_lower,
            z_upper,
            mu: Some(mu_r),
        };
        let resto = Self {
            p,
            proximity: Proximity::new(&it.w, mu_r.sqrt()),
            rho,
            info,
            jacobian,
            hessian,
            residual: RefCell::default(),
        };
        (resto, warm)
    }

    fn nw(&self) -> usize {
        self.proximity.len()
    }

    /// h(w) of the original problem, from the last constraint evaluation when it was at `w`.
    fn residual_at(&self, w: &[f64]) -> Option<Vec<f64>> {
        let cached = self.residual.borrow();
        if cached.0 == w {
            return Some(cached.1.clone());
        }
        drop(cached);
        let mut h = vec![0.0; self.p.m];
        self.p.residual(w, &mut h).ok().map(|_| h)
    }
}

impl Nlp for RestorationNlp<'_, '_> {
    fn info(&self) -> &ProblemInfo {
        &self.info
    }

    fn objective(&self, v: &[f64]) -> EvalResult<f64> {
        let nw = self.nw();
        Ok(self.rho * v[nw..].iter().sum::<f64>() + self.proximity.value(v))
    }

    fn gradient(&self, v: &[f64], g: &mut [f64]) -> EvalResult<()> {
        self.proximity.gradient(v, g);
        g[self.nw()..].fill(self.rho);
        Ok(())
    }

    fn constraints(&self, v: &[f64], c: &mut [f64]) -> EvalResult<()> {
        let (nw, m) = (self.nw(), self.p.m);
        self.p.residual(&v[..nw], c).map_err(eval_error)?;
        let mut cached = self.residual.borrow_mut();
        cached.0.clear();
        cached.0.extend_from_slice(&v[..nw]);
        cached.1.clear();
        cached.1.extend_from_slice(c);
        for j in 0..m {
            c[j] += v[nw + m + j] - v[nw + j];
        }
        Ok(())
    }

    fn jacobian_pattern(&self) -> &SparsityPattern {
        &self.jacobian
    }

    fn jacobian(&self, v: &[f64], values: &mut [f64]) -> EvalResult<()> {
        let nnz = self.p.jacobian_pattern().nnz();
        let (model, rest) = values.split_at_mut(nnz);
        self.p
            .jacobian(&v[..self.nw()], model)
            .map_err(eval_error)?;
        let (slacks_and_p, n) = rest.split_at_mut(rest.len() - self.p.m);
        slacks_and_p.fill(-1.0);
        n.fill(1.0);
        Ok(())
    }

    fn hessian_pattern(&self) -> &SparsityPattern {
        &self.hessian.pattern
    }

    fn hessian(&self, v: &[f64], sigma: f64, lambda: &[f64], values: &mut [f64]) -> EvalResult<()> {
        let weights = &self.proximity.weights;
        self.hessian.evaluate(sigma, weights, values, |model| {
            self.p
                .hessian(&v[..self.nw()], 0.0, lambda, model)
                .map_err(eval_error)
        })
    }
}

/// The settings of the inner solve: start at μ_R without pushes (the start is interior), no
/// second bound relaxation or scaling (the restoration problem is built on the scaled
/// problem). The session's limits count the phase's iterations with the regular ones.
pub(crate) fn restoration_settings(s: &Settings, mu_r: f64) -> Settings {
    Settings {
        mu_init: mu_r,
        bound_relax_factor: 0.0,
        nlp_scaling_method: NlpScalingMethod::None,
        obj_scaling_factor: 1.0,
        warm_start_bound_push: f64::MIN_POSITIVE,
        warm_start_bound_frac: f64::MIN_POSITIVE,
        warm_start_slack_bound_push: f64::MIN_POSITIVE,
        warm_start_slack_bound_frac: f64::MIN_POSITIVE,
        warm_start_mult_bound_push: f64::MIN_POSITIVE,
        ..s.clone()
    }
}

/// The restoration phase's exit test (a termination hook of the inner machine): the original
/// filter, augmented by (θ_R, φ_R), must accept a restoration iterate with θ ≤ κ_resto θ_R.
pub(crate) struct ExitTest<'r, 'p, 'a> {
    resto: &'r RestorationNlp<'p, 'a>,
    filter: Filter,
    /// The regular phase's μ (φ is the regular phase's barrier objective).
    mu: f64,
    kappa_d: f64,
    /// κ_resto θ_R.
    required: f64,
    /// The iteration the phase started at (its start point is not a candidate).
    first: usize,
}

/// The original problem at a restoration iterate.
pub(crate) struct Original {
    /// w, the original problem's primal part of the iterate.
    pub nw: usize,
    /// The scaled objective d_f f(x).
    pub f: f64,
    /// h(w).
    pub h: Vec<f64>,
}

impl<'r, 'p, 'a> ExitTest<'r, 'p, 'a> {
    /// The test for the phase entered at iteration `first` with (θ_R, φ_R), with the regular
    /// phase's `filter` and μ.
    pub fn new(
        resto: &'r RestorationNlp<'p, 'a>,
        filter: &Filter,
        (theta_r, phi_r): (f64, f64),
        mu: f64,
        first: usize,
        s: &Settings,
    ) -> Self {
        let mut filter = filter.clone();
        filter.add(theta_r, phi_r);
        Self {
            resto,
            filter,
            mu,
            kappa_d: s.kappa_d,
            required: s.required_infeasibility_reduction * theta_r,
            first,
        }
    }

    /// The original problem at restoration iterate `v`, or `None` if f or h cannot be
    /// evaluated there.
    pub fn original(&self, v: &[f64]) -> Option<Original> {
        let p = self.resto.p;
        let w = &v[..p.nw()];
        let f = p.objective(w).ok()?;
        let h = self.resto.residual_at(w)?;
        Some(Original { nw: p.nw(), f, h })
    }

    /// The problem the restoration phase restores.
    pub fn problem(&self) -> &Problem<'a> {
        self.resto.p
    }

    /// Whether iterate `iteration` (at `v`, with `original` there) ends the phase.
    pub fn accepts(&self, iteration: usize, v: &[f64], original: &Original) -> bool {
        let w = &v[..original.nw];
        let th = theta(&original.h);
        let phi = self
            .resto
            .p
            .barrier_objective(w, original.f, self.mu, self.kappa_d);
        iteration > self.first && th <= self.required && self.filter.accepts(th, phi)
    }
}

/// After a restoration phase, bound multipliers above `bound_mult_reset_threshold` are reset
/// to 1.
pub(crate) fn reset_bound_multipliers(z: &[f64], nw: usize, s: &Settings) -> Vec<f64> {
    let threshold = s.bound_mult_reset_threshold;
    z[..nw]
        .iter()
        .map(|&v| if v > threshold { 1.0 } else { v })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::{Iterate, Nlp, Problem, RestorationNlp, elastic_start};
    use crate::nlp::ModelNlp;

    #[test]
    fn restoration_problem_has_sorted_patterns_and_merges_the_proximity_diagonal() {
        let nlp = ModelNlp::exact(crate::models::Hs071).unwrap();
        let p = Problem::new(&nlp, 1e-8);
        let nw = p.nw();
        assert_eq!(nw, 5, "HS071 has one inequality row, so one slack");
        let it = Iterate {
            w: vec![1.5, 4.0, 4.0, 1.5, 30.0],
            y: vec![0.0; p.m],
            zl: vec![1.0; nw],
            zu: vec![1.0; nw],
        };
        let (resto, _) = RestorationNlp::new(&p, &it, &[0.5, -0.25], 0.1, 1000.0);
        crate::nlp::validate(&resto).unwrap();
        let pattern = resto.hessian_pattern();
        let mut values = vec![0.0; pattern.nnz()];
        let v = resto.info().start.clone();
        resto.hessian(&v, 1.0, &[0.0, 0.0], &mut values).unwrap();
        let mut model = vec![0.0; nlp.hessian_pattern().nnz()];
        nlp.hessian(&v[..4], 0.0, &[0.0, 0.0], &mut model).unwrap();
        for i in 0..nw {
            let slot = pattern.find(i, i).expect("every w_i has its diagonal");
            let from_model = nlp.hessian_pattern().find(i, i).map_or(0.0, |k| model[k]);
            assert_eq!(
                values[slot],
                from_model + resto.proximity.weights[i],
                "diagonal {i}"
            );
        }
    }

    #[test]
    fn elastic_start_is_complementary_and_consistent() {
        for c in [-5.0, -1e-3, 0.0, 2e-4, 7.0] {
            let (p, n) = elastic_start(c, 0.1, 1000.0);
            assert!(p > 0.0 && n > 0.0, "c = {c}: p = {p}, n = {n}");
            assert!((p - n - c).abs() <= 1e-12 * (1.0 + c.abs()));
            // Stationarity of ρ(p + n) − μ ln p − μ ln n on p − n = c: ρ − μ/p = −(ρ − μ/n).
            assert!((2.0 * 1000.0 - 0.1 / p - 0.1 / n).abs() <= 1e-8 * 2000.0);
        }
    }
}
