//! Barrier parameter updates. `monotone`: the Fiacco–McCormick rule of Wächter & Biegler (2006),
//! eq. (7). `adaptive`: Nocedal, Wächter & Waltz (2009), "Adaptive barrier update strategies for
//! nonlinear interior methods": in free mode every iteration sets μ = σ μ_avg with Mehrotra's
//! probing σ = (μ_aff/μ_avg)³ from an affine-scaling step on the same factorisation; the
//! KKT-error globalization falls back to fixed (monotone) mode when the optimality error stops
//! decreasing, and returns to free mode once the monotone phase has made progress.

use super::convergence::Errors;
use super::iterate::Iterate;
use super::problem::Problem;
use super::settings::Settings;
use super::solver::Solver;
use super::status::Status;
use crate::nlp::Nlp;
use std::collections::VecDeque;

/// State of the adaptive strategy.
#[derive(Debug, Clone)]
pub(crate) struct AdaptiveMu {
    free: bool,
    /// E₀ of the last free-mode iterates that made sufficient progress (newest last).
    references: VecDeque<f64>,
    /// E₀ when fixed mode was entered.
    fixed_entry_error: f64,
    /// Upper bound of μ: mu_max_fact × the initial average complementarity (at most mu_max).
    mu_max: f64,
}

impl AdaptiveMu {
    /// The strategy the settings ask for (`None` for monotone), at the start point `it`.
    pub fn from_settings<N: Nlp>(s: &Settings, p: &Problem<'_, N>, it: &Iterate) -> Option<Self> {
        let mu_max = average_complementarity(p, it)
            .map_or(s.mu_max, |avg| (s.mu_max_fact * avg).min(s.mu_max));
        (s.mu_strategy == "adaptive").then(|| Self {
            free: true,
            references: VecDeque::new(),
            fixed_entry_error: f64::INFINITY,
            mu_max,
        })
    }

    /// The KKT-error test: progress if E₀ ≤ κ · E_ref for one of the last `l_max` references
    /// (always while fewer are stored, and always for l_max = 0). Progress records E₀.
    fn sufficient_progress(&mut self, error: f64, s: &Settings) -> bool {
        let l_max = s.adaptive_mu_kkterror_red_iters;
        let kappa = s.adaptive_mu_kkterror_red_fact;
        let progress = l_max == 0
            || self.references.len() < l_max
            || self.references.iter().any(|&r| error <= kappa * r);
        if progress {
            self.references.push_back(error);
            while self.references.len() > l_max.max(1) {
                self.references.pop_front();
            }
        }
        progress
    }
}

/// Mean complementarity (w − w_L)ᵀz_L + (w_U − w)ᵀz_U over the finite bounds (`None` if none).
pub(crate) fn average_complementarity<N: Nlp>(p: &Problem<'_, N>, it: &Iterate) -> Option<f64> {
    let count = p.has_lower.len() + p.has_upper.len();
    let lower = p
        .has_lower
        .iter()
        .map(|&i| (it.w[i] - p.lower[i]) * it.zl[i]);
    let upper = p
        .has_upper
        .iter()
        .map(|&i| (p.upper[i] - it.w[i]) * it.zu[i]);
    (count > 0).then(|| lower.chain(upper).sum::<f64>() / count as f64)
}

impl<N: Nlp> Solver<'_, N> {
    /// Sets μ for this iteration and returns the factorised KKT diagonal Σ, ready for the
    /// Newton step.
    pub(crate) fn update_barrier_and_factor(&mut self, e0: &Errors) -> Result<Vec<f64>, Status> {
        let Some(mut adaptive) = self.adaptive.take() else {
            self.update_monotone();
            return self.factor_kkt();
        };
        let result = self.update_adaptive(&mut adaptive, e0);
        self.adaptive = Some(adaptive);
        result
    }

    fn update_adaptive(&mut self, a: &mut AdaptiveMu, e0: &Errors) -> Result<Vec<f64>, Status> {
        let s = self.s;
        let error = e0.overall();
        if a.free && !a.sufficient_progress(error, s) {
            a.free = false;
            a.fixed_entry_error = error;
            let avg = average_complementarity(&self.p, &self.it).unwrap_or(self.mu);
            self.set_mu(s.adaptive_mu_monotone_init_factor * avg, a);
        }
        if !a.free {
            let before = self.mu;
            self.update_monotone();
            let decreased = self.mu < before;
            if decreased && error <= s.adaptive_mu_kkterror_red_fact * a.fixed_entry_error {
                a.free = true;
                a.references.clear();
                a.references.push_back(error);
            } else {
                return self.factor_kkt();
            }
        }
        let sigma = self.factor_kkt()?;
        let mu = self.probe(&sigma)?;
        self.set_mu(mu, a);
        Ok(sigma)
    }

    /// μ within [mu_min, mu_max], τ to match, and a fresh filter (φ_μ changed).
    fn set_mu(&mut self, mu: f64, a: &AdaptiveMu) {
        let s = self.s;
        self.mu = mu.min(a.mu_max).max(s.mu_min);
        self.tau = s.tau_min.max(1.0 - self.mu);
        self.filter.clear();
    }

    /// Mehrotra's probing: the affine-scaling step (μ = 0) on the factorised system, the
    /// complementarity μ_aff after the largest steps to the boundary, and σ = (μ_aff/μ_avg)³.
    fn probe(&mut self, sigma: &[f64]) -> Result<f64, Status> {
        let s = self.s;
        let Some(avg) = average_complementarity(&self.p, &self.it) else {
            return Ok(s.mu_min);
        };
        let affine = self.newton_step(sigma, 0.0)?;
        let nw = self.p.nw();
        let (mut dzl, mut dzu) = (vec![0.0; nw], vec![0.0; nw]);
        self.p
            .bound_multiplier_steps(&self.it, &affine.dw, 0.0, &mut dzl, &mut dzu);
        let alpha_p = self.p.max_primal_step(&self.it.w, &affine.dw, 1.0);
        let alpha_d = self.p.max_dual_step(&self.it, &dzl, &dzu, 1.0);
        let mut moved = self.it.clone();
        for i in 0..nw {
            moved.w[i] += alpha_p * affine.dw[i];
            moved.zl[i] += alpha_d * dzl[i];
            moved.zu[i] += alpha_d * dzu[i];
        }
        let mu_aff = average_complementarity(&self.p, &moved).unwrap_or(0.0);
        let ratio = (mu_aff / avg).max(0.0);
        let sigma_probe = ratio.powi(3).clamp(s.sigma_min, s.sigma_max);
        Ok(sigma_probe * avg)
    }

    /// Monotone (Fiacco–McCormick) update, eq. (7): while the barrier problem is solved to
    /// κ_ε μ, decrease μ, reset the filter and update τ.
    pub(crate) fn update_monotone(&mut self) {
        let s = self.s;
        let floor = s.mu_min.max(s.tol / 10.0);
        loop {
            let solved = self.errors(self.mu).overall() <= s.barrier_tol_factor * self.mu;
            if !(solved || self.force_mu_decrease) || self.mu <= floor {
                break;
            }
            self.force_mu_decrease = false;
            let next = (s.mu_linear_decrease_factor * self.mu)
                .min(self.mu.powf(s.mu_superlinear_decrease_power));
            self.mu = next.max(floor);
            self.tau = s.tau_min.max(1.0 - self.mu);
            self.filter.clear();
        }
        self.force_mu_decrease = false;
    }
}
