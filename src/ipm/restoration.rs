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

use super::callback::{Flow, PhaseKind, Snapshot};
use super::init::least_squares_multipliers;
use super::iterate::{Iterate, theta};
use super::problem::{EvalFailure, Problem};
use super::settings::Settings;
use super::solver::{Phase, Solver, evaluate};
use super::status::Status;
use super::warm_start::WarmStart;
use crate::ad::{EvalError, EvalResult, SparsityPattern};
use crate::nlp::{Bounds, Nlp, ProblemInfo};

/// The restoration problem over v = (w, p, n), built on the original problem's evaluations (so
/// they are counted and timed there).
pub(crate) struct RestorationNlp<'p, 'a, N> {
    p: &'p Problem<'a, N>,
    reference: Vec<f64>,
    /// ζ D_i² for each w_i.
    weights: Vec<f64>,
    rho: f64,
    info: ProblemInfo,
    jacobian: SparsityPattern,
    hessian: SparsityPattern,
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

impl<'p, 'a, N: Nlp> RestorationNlp<'p, 'a, N> {
    /// The restoration problem at `it` (with residual `h`) for the restoration phase's starting
    /// barrier parameter μ_R; returns it with its warm start.
    fn new(
        p: &'p Problem<'a, N>,
        it: &Iterate,
        h: &[f64],
        mu_r: f64,
        rho: f64,
    ) -> (Self, WarmStart) {
        let (nw, m, n) = (p.nw(), p.m, p.n);
        let zeta = mu_r.sqrt();
        let weights =
            it.w.iter()
                .map(|w| zeta * (1.0 / w.abs()).min(1.0).powi(2))
                .collect();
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
        let mut jacobian = p.jacobian_pattern().clone();
        jacobian.ncols = nw + 2 * m;
        for (k, &j) in p.slack_rows.iter().enumerate() {
            jacobian.rows.push(j);
            jacobian.cols.push(n + k);
        }
        for j in 0..m {
            jacobian.rows.extend([j, j]);
            jacobian.cols.extend([nw + j, nw + m + j]);
        }
        let mut hessian = p.hessian_pattern().clone();
        (hessian.nrows, hessian.ncols) = (nw + 2 * m, nw + 2 * m);
        hessian.rows.extend(0..nw);
        hessian.cols.extend(0..nw);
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
            reference: it.w.clone(),
            weights,
            rho,
            info,
            jacobian,
            hessian,
        };
        (resto, warm)
    }

    fn nw(&self) -> usize {
        self.reference.len()
    }
}

impl<N: Nlp> Nlp for RestorationNlp<'_, '_, N> {
    fn info(&self) -> &ProblemInfo {
        &self.info
    }

    fn objective(&self, v: &[f64]) -> EvalResult<f64> {
        let nw = self.nw();
        let proximity: f64 = (0..nw)
            .map(|i| self.weights[i] * (v[i] - self.reference[i]).powi(2))
            .sum();
        Ok(self.rho * v[nw..].iter().sum::<f64>() + 0.5 * proximity)
    }

    fn gradient(&self, v: &[f64], g: &mut [f64]) -> EvalResult<()> {
        let nw = self.nw();
        for i in 0..nw {
            g[i] = self.weights[i] * (v[i] - self.reference[i]);
        }
        g[nw..].fill(self.rho);
        Ok(())
    }

    fn constraints(&self, v: &[f64], c: &mut [f64]) -> EvalResult<()> {
        let (nw, m) = (self.nw(), self.p.m);
        self.p.residual(&v[..nw], c).map_err(eval_error)?;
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
        let (slacks, elastic) = rest.split_at_mut(self.p.slack_rows.len());
        slacks.fill(-1.0);
        for pair in elastic.chunks_exact_mut(2) {
            pair.copy_from_slice(&[-1.0, 1.0]);
        }
        Ok(())
    }

    fn hessian_pattern(&self) -> &SparsityPattern {
        &self.hessian
    }

    fn hessian(&self, v: &[f64], sigma: f64, lambda: &[f64], values: &mut [f64]) -> EvalResult<()> {
        let nnz = self.p.hessian_pattern().nnz();
        let (model, diagonal) = values.split_at_mut(nnz);
        self.p
            .hessian(&v[..self.nw()], 0.0, lambda, model)
            .map_err(eval_error)?;
        for (d, w) in diagonal.iter_mut().zip(&self.weights) {
            *d = sigma * w;
        }
        Ok(())
    }
}

/// Why the restoration phase stopped before its own convergence.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Exit {
    /// The original filter accepted an iterate.
    Accepted,
    /// The user's callback asked to stop.
    UserStop,
}

/// The settings of the inner solve: start at μ_R without pushes (the start is interior), no
/// second bound relaxation or scaling (the restoration problem is built on the scaled
/// problem), and the limits that remain.
fn restoration_settings(
    s: &Settings,
    mu_r: f64,
    iterations_left: usize,
    seconds_left: f64,
) -> Settings {
    Settings {
        mu_init: mu_r,
        bound_relax_factor: 0.0,
        nlp_scaling_method: "none".to_string(),
        obj_scaling_factor: 1.0,
        warm_start_bound_push: f64::MIN_POSITIVE,
        warm_start_bound_frac: f64::MIN_POSITIVE,
        warm_start_slack_bound_push: f64::MIN_POSITIVE,
        warm_start_slack_bound_frac: f64::MIN_POSITIVE,
        warm_start_mult_bound_push: f64::MIN_POSITIVE,
        max_iter: iterations_left,
        max_wall_time: seconds_left.max(0.0),
        ..s.clone()
    }
}

impl<N: Nlp> Solver<'_, N> {
    /// Runs the restoration phase from the current iterate and returns the next phase.
    pub(crate) fn restoration_phase(&mut self) -> Phase {
        let s = self.s;
        let (nw, n) = (self.p.nw(), self.p.n);
        let theta_r = theta(&self.ev.h);
        let phi_r = self
            .p
            .barrier_objective(&self.it.w, self.ev.f, self.mu, s.kappa_d);
        let mu_r = self.ev.h.iter().fold(self.mu, |a, v| a.max(v.abs()));
        let (resto, warm) = RestorationNlp::new(
            &self.p,
            &self.it,
            &self.ev.h,
            mu_r,
            s.resto_penalty_parameter,
        );
        let settings = restoration_settings(
            s,
            mu_r,
            s.max_iter.saturating_sub(self.iter),
            s.max_wall_time - self.started.elapsed().as_secs_f64(),
        );
        let mut filter = self.filter.clone();
        filter.add(theta_r, phi_r);
        let (p, mu, offset) = (&self.p, self.mu, self.iter);
        let required = s.required_infeasibility_reduction * theta_r;
        let user = &mut self.callback;
        let mut exit = None;
        let mut check = |snap: &Snapshot<'_>| -> Flow {
            let w = &snap.x[..nw];
            let Some((f, h)) = p.objective(w).ok().zip(residual(p, w)) else {
                return Flow::Continue;
            };
            let th = theta(&h);
            if let Some(callback) = user.as_deref_mut() {
                let original = Snapshot {
                    phase: PhaseKind::Restoration,
                    x: &w[..n],
                    z_lower: &snap.z_lower[..n],
                    z_upper: &snap.z_upper[..n],
                    objective: p.unscaled_objective(f),
                    constraint_violation: p.constraint_violation(w, &h),
                    ..*snap
                };
                if callback(&original) == Flow::Stop {
                    exit = Some(Exit::UserStop);
                    return Flow::Stop;
                }
            }
            let phi = p.barrier_objective(w, f, mu, s.kappa_d);
            if snap.iteration > offset && th <= required && filter.accepts(th, phi) {
                exit = Some(Exit::Accepted);
                return Flow::Stop;
            }
            Flow::Continue
        };
        let mut inner = match Solver::new(&resto, &settings, &mut *self.out, Some(&warm)) {
            Ok(inner) => inner,
            Err(_) => return Phase::Done(Status::RestorationFailed),
        };
        inner.kind = PhaseKind::Restoration;
        inner.iter_offset = offset;
        inner.callback = Some(&mut check);
        let inner_status = inner.run_without_restoration();
        let resto_it = inner.it.clone();
        let (iterations, last) = (inner.iter, inner.last);
        self.kkt.absorb(&inner.kkt);
        self.history.append(&mut inner.history);
        drop(inner);
        self.iter += iterations;
        self.last = last;
        self.leave_restoration(exit, inner_status, resto_it, theta_r, phi_r)
    }

    /// Takes the restoration iterate's w and bound multipliers back into the regular phase, or
    /// ends the solve with the status the restoration outcome implies.
    fn leave_restoration(
        &mut self,
        exit: Option<Exit>,
        inner_status: Status,
        resto: Iterate,
        theta_r: f64,
        phi_r: f64,
    ) -> Phase {
        let nw = self.p.nw();
        let threshold = self.s.bound_mult_reset_threshold;
        let reset = |z: &[f64]| -> Vec<f64> {
            z[..nw]
                .iter()
                .map(|&v| if v > threshold { 1.0 } else { v })
                .collect()
        };
        let candidate = Iterate {
            w: resto.w[..nw].to_vec(),
            y: vec![0.0; self.p.m],
            zl: reset(&resto.zl),
            zu: reset(&resto.zu),
        };
        let Ok(ev) = evaluate(&self.p, &candidate.w) else {
            return Phase::Done(Status::RestorationFailed);
        };
        let status = match (exit, inner_status) {
            (Some(Exit::Accepted), _) => None,
            (Some(Exit::UserStop), _) => Some(Status::UserStop),
            (None, Status::Optimal | Status::Acceptable) => {
                let violation = self.p.constraint_violation(&candidate.w, &ev.h);
                Some(if violation > self.s.constr_viol_tol {
                    Status::LocalInfeasibility
                } else {
                    Status::RestorationFailed
                })
            }
            (None, Status::MaxIterations | Status::TimeLimit) => Some(inner_status),
            (None, _) => Some(Status::RestorationFailed),
        };
        // A failed phase keeps whichever point is less infeasible.
        if let Some(status) = status
            && theta(&ev.h) >= theta_r
        {
            return Phase::Done(status);
        }
        self.it = candidate;
        self.ev = ev;
        self.it.y = least_squares_multipliers(
            &self.p,
            &mut self.kkt,
            &self.it,
            &self.ev.grad,
            &self.ev.jac,
            self.s,
        );
        match status {
            Some(status) => Phase::Done(status),
            None => {
                self.filter.add(theta_r, phi_r);
                Phase::Regular
            }
        }
    }
}

/// h(w), or `None` if it cannot be evaluated.
fn residual<N: Nlp>(p: &Problem<'_, N>, w: &[f64]) -> Option<Vec<f64>> {
    let mut h = vec![0.0; p.m];
    p.residual(w, &mut h).ok().map(|_| h)
}

#[cfg(test)]
mod tests {
    use super::elastic_start;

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
