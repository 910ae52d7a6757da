//! Barrier parameter updates. `monotone`: the Fiacco–McCormick rule of Wächter & Biegler (2006),
//! eq. (7). `adaptive`: Nocedal, Wächter & Waltz (2009), "Adaptive barrier update strategies for
//! nonlinear interior methods": in free mode every iteration sets μ = σ μ_avg with Mehrotra's
//! probing σ = (μ_aff/μ_avg)³ from an affine-scaling step on the same factorisation; the
//! KKT-error globalization falls back to fixed (monotone) mode when the optimality error stops
//! decreasing, and returns to free mode once the monotone phase has made progress.

use super::iterate::Iterate;
use super::problem::Problem;
use crate::solve::{MuStrategy, Settings};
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
    pub fn from_settings(s: &Settings, p: &Problem<'_>, it: &Iterate) -> Option<Self> {
        let mu_max = average_complementarity(p, it)
            .map_or(s.mu_max, |avg| (s.mu_max_fact * avg).min(s.mu_max));
        (s.mu_strategy == MuStrategy::Adaptive).then(|| Self {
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
pub(crate) fn average_complementarity(p: &Problem<'_>, it: &Iterate) -> Option<f64> {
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

/// The barrier parameter μ, the fraction-to-the-boundary parameter τ = max(τ_min, 1 − μ), and
/// the state of the update strategy.
#[derive(Debug, Clone)]
pub(crate) struct Barrier {
    pub mu: f64,
    pub tau: f64,
    adaptive: Option<AdaptiveMu>,
    /// The last step could not change the iterate: decrease μ at the next update.
    force_decrease: bool,
}

/// What an update did: whether μ changed (so φ_μ did and the filter must be reset), and
/// whether μ is still to be set by [`Barrier::set_probed`] once the KKT matrix is factorised.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Update {
    pub changed: bool,
    pub probe: bool,
}

impl Barrier {
    /// μ₀ with the strategy the settings ask for (`adaptive` from its state at the start point).
    pub fn new(mu: f64, adaptive: Option<AdaptiveMu>, s: &Settings) -> Self {
        Self {
            mu,
            tau: s.tau_min.max(1.0 - mu),
            adaptive,
            force_decrease: false,
        }
    }

    /// Makes the next update decrease μ (the line search found a step too small to change
    /// the iterate).
    pub fn force_decrease(&mut self) {
        self.force_decrease = true;
    }

    /// The update before the KKT factorisation, from the iterate's NLP error `error` (E₀), its
    /// barrier error `barrier_error(μ)` (E_μ) and its average complementarity (computed only
    /// when the adaptive strategy leaves free mode).
    pub fn update(
        &mut self,
        error: f64,
        barrier_error: &dyn Fn(f64) -> f64,
        average_complementarity: &dyn Fn() -> Option<f64>,
        s: &Settings,
    ) -> Update {
        let Some(mut a) = self.adaptive.take() else {
            let changed = self.update_monotone(barrier_error, s);
            return Update {
                changed,
                probe: false,
            };
        };
        let update = self.update_adaptive(&mut a, error, barrier_error, average_complementarity, s);
        self.adaptive = Some(a);
        update
    }

    /// The adaptive strategy: leaves free mode when the KKT error stops decreasing (μ from the
    /// average complementarity), runs the monotone rule in fixed mode and returns to free mode
    /// once it made progress; in free mode μ comes from probing.
    fn update_adaptive(
        &mut self,
        a: &mut AdaptiveMu,
        error: f64,
        barrier_error: &dyn Fn(f64) -> f64,
        average_complementarity: &dyn Fn() -> Option<f64>,
        s: &Settings,
    ) -> Update {
        let mut changed = false;
        if a.free && !a.sufficient_progress(error, s) {
            a.free = false;
            a.fixed_entry_error = error;
            let avg = average_complementarity().unwrap_or(self.mu);
            self.set(s.adaptive_mu_monotone_init_factor * avg, a.mu_max, s);
            changed = true;
        }
        if !a.free {
            let before = self.mu;
            changed |= self.update_monotone(barrier_error, s);
            let decreased = self.mu < before;
            if !(decreased && error <= s.adaptive_mu_kkterror_red_fact * a.fixed_entry_error) {
                return Update {
                    changed,
                    probe: false,
                };
            }
            a.free = true;
            a.references.clear();
            a.references.push_back(error);
        }
        Update {
            changed,
            probe: true,
        }
    }

    /// Free mode: μ = σ μ_avg from Mehrotra's probing (see [`probing_mu`]).
    pub fn set_probed(&mut self, mu: f64, s: &Settings) {
        let mu_max = self.adaptive.as_ref().map_or(s.mu_max, |a| a.mu_max);
        self.set(mu, mu_max, s);
    }

    /// μ within [mu_min, mu_max] and τ to match.
    fn set(&mut self, mu: f64, mu_max: f64, s: &Settings) {
        self.mu = mu.min(mu_max).max(s.mu_min);
        self.tau = s.tau_min.max(1.0 - self.mu);
    }

    /// Monotone (Fiacco–McCormick) update, eq. (7): while the barrier problem is solved to
    /// κ_ε μ (or a decrease is forced), decrease μ and update τ. Returns whether μ changed.
    fn update_monotone(&mut self, barrier_error: &dyn Fn(f64) -> f64, s: &Settings) -> bool {
        let floor = s.mu_min.max(s.tol / 10.0);
        let mut changed = false;
        loop {
            let solved = barrier_error(self.mu) <= s.barrier_tol_factor * self.mu;
            if !(solved || self.force_decrease) || self.mu <= floor {
                break;
            }
            self.force_decrease = false;
            let next = (s.mu_linear_decrease_factor * self.mu)
                .min(self.mu.powf(s.mu_superlinear_decrease_power));
            self.mu = next.max(floor);
            self.tau = s.tau_min.max(1.0 - self.mu);
            changed = true;
        }
        self.force_decrease = false;
        changed
    }
}

/// Mehrotra's probing: from the affine-scaling step (μ = 0) `affine` = (Δw, Δz_L, Δz_U), the
/// complementarity μ_aff after the largest steps to the boundary, σ = (μ_aff/μ_avg)³ within
/// [sigma_min, sigma_max], and μ = σ μ_avg (mu_min without bounds).
pub(crate) fn probing_mu(
    p: &Problem<'_>,
    it: &Iterate,
    dw: &[f64],
    dzl: &[f64],
    dzu: &[f64],
    s: &Settings,
) -> f64 {
    let Some(avg) = average_complementarity(p, it) else {
        return s.mu_min;
    };
    let alpha_p = p.max_primal_step(&it.w, dw, 1.0);
    let alpha_d = p.max_dual_step(it, dzl, dzu, 1.0);
    let mut moved = it.clone();
    for i in 0..p.nw() {
        moved.w[i] += alpha_p * dw[i];
        moved.zl[i] += alpha_d * dzl[i];
        moved.zu[i] += alpha_d * dzu[i];
    }
    let mu_aff = average_complementarity(p, &moved).unwrap_or(0.0);
    let ratio = (mu_aff / avg).max(0.0);
    let sigma_probe = ratio.powi(3).clamp(s.sigma_min, s.sigma_max);
    sigma_probe * avg
}
