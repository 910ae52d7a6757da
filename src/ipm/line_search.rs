//! The backtracking filter line search with second-order corrections (Wächter & Biegler 2006,
//! Sec. 2.3–2.4 and Algorithm A, steps ).

use super::iterate::{Evaluated, theta};
use super::problem::Problem;
use super::solver::{Solver, StepInfo};
use crate::nlp::Nlp;

/// The Newton direction of one iteration.
pub(crate) struct Direction {
    pub dw: Vec<f64>,
    pub dy: Vec<f64>,
    /// −(∇φ_μ + Jᵀy): the first block of the right-hand side, reused by the corrections.
    pub barrier_rhs: Vec<f64>,
}

/// How the line search ended.
pub(crate) enum StepOutcome {
    Accepted,
    NeedsRestoration,
    EvaluationFailed,
}

/// The current point's filter quantities.
struct Reference {
    theta: f64,
    phi: f64,
    /// ∇φ_μᵀ Δw.
    slope: f64,
}

/// A trial point: w, its values and its (θ, φ).
struct Trial {
    w: Vec<f64>,
    ev_f: f64,
    h: Vec<f64>,
    theta: f64,
    phi: f64,
}

impl<N: Nlp> Problem<'_, N> {
    fn trial(&self, w: Vec<f64>, mu: f64, kappa_d: f64) -> Option<Trial> {
        let f = self.objective(&w).ok()?;
        let mut h = vec![0.0; self.m];
        self.residual(&w, &mut h).ok()?;
        let phi = self.barrier_objective(&w, f, mu, kappa_d);
        Some(Trial {
            theta: theta(&h),
            phi,
            w,
            ev_f: f,
            h,
        })
    }
}

fn step(w: &[f64], d: &[f64], alpha: f64) -> Vec<f64> {
    w.iter().zip(d).map(|(a, b)| a + alpha * b).collect()
}

impl<N: Nlp> Solver<'_, N> {
    /// α_min of eq. (23): below it the line search gives up and asks for restoration.
    fn alpha_min(&self, r: &Reference) -> f64 {
        let s = self.s;
        let bound = if r.slope < 0.0 {
            let base = s.gamma_theta.min(-s.gamma_phi * r.theta / r.slope);
            if r.theta <= self.theta_min {
                base.min(s.delta * r.theta.powf(s.s_theta) / (-r.slope).powf(s.s_phi))
            } else {
                base
            }
        } else {
            s.gamma_theta
        };
        s.alpha_min_frac * bound
    }

    /// Is the trial acceptable (eqs. (18)–(21))? Returns whether it is an f-type step.
    fn acceptable(&self, r: &Reference, t: &Trial, alpha: f64) -> Option<bool> {
        let s = self.s;
        if t.theta.is_nan()
            || t.theta > self.theta_max
            || !t.phi.is_finite()
            || !self.filter.accepts(t.theta, t.phi)
        {
            return None;
        }
        let switching =
            r.slope < 0.0 && alpha * (-r.slope).powf(s.s_phi) > s.delta * r.theta.powf(s.s_theta);
        if r.theta <= self.theta_min && switching {
            return (t.phi <= r.phi + s.eta_phi * alpha * r.slope).then_some(true);
        }
        let decrease =
            t.theta <= (1.0 - s.gamma_theta) * r.theta || t.phi <= r.phi - s.gamma_phi * r.theta;
        decrease.then_some(false)
    }

    /// Backtracks from the fraction-to-the-boundary step, trying second-order corrections
    /// after the first rejected trial, and accepts the first acceptable point.
    pub(crate) fn line_search(&mut self, d: &Direction) -> StepOutcome {
        let (mu, kd, tau) = (self.mu, self.s.kappa_d, self.tau);
        let phi = self.p.barrier_objective(&self.it.w, self.ev.f, mu, kd);
        let mut grad_phi = vec![0.0; self.p.nw()];
        self.p
            .barrier_gradient(&self.it.w, &self.ev.grad, mu, kd, &mut grad_phi);
        let slope: f64 = grad_phi.iter().zip(&d.dw).map(|(g, v)| g * v).sum();
        let r = Reference {
            theta: theta(&self.ev.h),
            phi,
            slope,
        };
        let alpha_max = self.p.max_primal_step(&self.it.w, &d.dw, tau);
        if self.is_tiny(&d.dw) {
            self.force_mu_decrease = true;
            if let Some(t) = self.p.trial(step(&self.it.w, &d.dw, alpha_max), mu, kd) {
                return self.accept(t, &d.dw, &d.dy, alpha_max, 't', 0);
            }
        }
        let mut alpha = alpha_max;
        let mut trials = 0;
        loop {
            if alpha < self.alpha_min(&r) {
                return StepOutcome::NeedsRestoration;
            }
            let Some(t) = self.p.trial(step(&self.it.w, &d.dw, alpha), mu, kd) else {
                alpha *= 0.5;
                trials += 1;
                continue;
            };
            if let Some(f_type) = self.acceptable(&r, &t, alpha) {
                self.augment_filter(&r, f_type);
                return self.accept(
                    t,
                    &d.dw,
                    &d.dy,
                    alpha,
                    if f_type { 'f' } else { 'h' },
                    trials,
                );
            }
            if trials == 0
                && t.theta >= r.theta
                && let Some(outcome) = self.second_order_correction(d, &r, &t, alpha)
            {
                return outcome;
            }
            alpha *= 0.5;
            trials += 1;
        }
    }

    /// Up to `max_soc` corrections c_soc ← α c_soc + h(w_soc) (Sec. 2.4).
    fn second_order_correction(
        &mut self,
        d: &Direction,
        r: &Reference,
        first: &Trial,
        alpha: f64,
    ) -> Option<StepOutcome> {
        let (nw, mu, kd, tau) = (self.p.nw(), self.mu, self.s.kappa_d, self.tau);
        let mut c_soc: Vec<f64> = self
            .ev
            .h
            .iter()
            .zip(&first.h)
            .map(|(h, ht)| alpha * h + ht)
            .collect();
        let mut theta_old = r.theta;
        for _ in 0..self.s.max_soc {
            let mut rhs: Vec<f64> = d
                .barrier_rhs
                .iter()
                .copied()
                .chain(c_soc.iter().map(|c| -c))
                .collect();
            self.kkt.solve(&mut rhs, self.s).ok()?;
            let dy = rhs.split_off(nw);
            let alpha_soc = self.p.max_primal_step(&self.it.w, &rhs, tau);
            let t = self.p.trial(step(&self.it.w, &rhs, alpha_soc), mu, kd)?;
            if let Some(f_type) = self.acceptable(r, &t, alpha) {
                self.augment_filter(r, f_type);
                return Some(self.accept(
                    t,
                    &rhs,
                    &dy,
                    alpha_soc,
                    if f_type { 'F' } else { 'H' },
                    0,
                ));
            }
            if t.theta > self.s.kappa_soc * theta_old {
                return None;
            }
            theta_old = t.theta;
            for (c, h) in c_soc.iter_mut().zip(&t.h) {
                *c = alpha_soc * *c + h;
            }
        }
        None
    }

    fn augment_filter(&mut self, r: &Reference, f_type: bool) {
        if !f_type {
            let s = self.s;
            self.filter.add(
                (1.0 - s.gamma_theta) * r.theta,
                r.phi - s.gamma_phi * r.theta,
            );
        }
    }

    /// Stores the L-BFGS pair s = x₊ − x, y = ∇ₓL(x₊, λ₊) − ∇ₓL(x, λ₊), if L-BFGS is on.
    fn update_quasi_newton(&mut self, old_w: &[f64], new: &Evaluated) {
        let Some(lbfgs) = self.lbfgs.as_mut() else {
            return;
        };
        let (n, nw) = (self.p.n, self.p.nw());
        let (mut jty_old, mut jty_new) = (vec![0.0; nw], vec![0.0; nw]);
        self.p
            .jacobian_transpose_times(&self.ev.jac, &self.it.y, &mut jty_old);
        self.p
            .jacobian_transpose_times(&new.jac, &self.it.y, &mut jty_new);
        let s = (0..n).map(|i| self.it.w[i] - old_w[i]).collect();
        let y = (0..n)
            .map(|i| (new.grad[i] + jty_new[i]) - (self.ev.grad[i] + jty_old[i]))
            .collect();
        lbfgs.update(s, y);
    }

    /// max_i |Δw_i| / (1 + |w_i|) below 10 ε: the step cannot change the iterate.
    fn is_tiny(&self, dw: &[f64]) -> bool {
        dw.iter()
            .zip(&self.it.w)
            .all(|(d, w)| d.abs() <= 10.0 * f64::EPSILON * (1.0 + w.abs()))
    }

    /// Takes the step: w ← trial, y ← y + α Δy, z ← z + α_z Δz with the safeguard; evaluates
    /// the derivatives at the new point.
    fn accept(
        &mut self,
        t: Trial,
        dw: &[f64],
        dy: &[f64],
        alpha: f64,
        tag: char,
        trials: usize,
    ) -> StepOutcome {
        let nw = self.p.nw();
        let (mut dzl, mut dzu) = (vec![0.0; nw], vec![0.0; nw]);
        self.p
            .bound_multiplier_steps(&self.it, dw, self.mu, &mut dzl, &mut dzu);
        let alpha_z = self.p.max_dual_step(&self.it, &dzl, &dzu, self.tau);
        for i in 0..nw {
            self.it.zl[i] += alpha_z * dzl[i];
            self.it.zu[i] += alpha_z * dzu[i];
        }
        for (y, d) in self.it.y.iter_mut().zip(dy) {
            *y += alpha * d;
        }
        let step_norm = dw.iter().fold(0.0f64, |a, v| a.max(v.abs())) * alpha;
        let old_w = std::mem::replace(&mut self.it.w, t.w);
        self.p
            .safeguard_bound_multipliers(&mut self.it, self.mu, self.s.kappa_sigma);
        let mut ev = Evaluated {
            f: t.ev_f,
            grad: vec![0.0; nw],
            h: t.h,
            jac: vec![0.0; self.ev.jac.len()],
        };
        if self.p.gradient(&self.it.w, &mut ev.grad).is_err()
            || self.p.jacobian(&self.it.w, &mut ev.jac).is_err()
        {
            return StepOutcome::EvaluationFailed;
        }
        self.update_quasi_newton(&old_w, &ev);
        self.ev = ev;
        self.last = StepInfo {
            alpha_pr: alpha,
            alpha_du: alpha_z,
            tag,
            trials: trials + 1,
            step_norm,
            regularization: self.kkt.delta_w,
        };
        StepOutcome::Accepted
    }
}
