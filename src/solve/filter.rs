//! The filter of (θ, φ) pairs and the acceptance rule of the filter line search (Wächter &
//! Biegler 2006, Sec. 2.3, eqs. (18)–(23)), on numbers only: the interior-point method applies
//! it to the barrier problem (φ = φ_μ), the SQP method to the NLP itself (φ = f).

use crate::solve::Settings;

/// Objective values within this distance relative to the current one count as equal in the
/// acceptance tests (IPOPT's Compare_le: 10 ε).
pub(crate) const ROUNDING: f64 = 10.0 * f64::EPSILON;

/// A set of forbidden corners: a trial point is acceptable if it improves θ or φ against
/// every entry.
#[derive(Debug, Clone, Default)]
pub(crate) struct Filter {
    entries: Vec<(f64, f64)>,
}

impl Filter {
    /// Empties the filter (after a barrier update).
    pub fn clear(&mut self) {
        self.entries.clear();
    }

    /// Whether (θ, φ) lies outside every forbidden region (eq. (21)).
    pub fn accepts(&self, theta: f64, phi: f64) -> bool {
        self.entries.iter().all(|&(t, p)| theta < t || phi < p)
    }

    /// Adds the corner (θ, φ) (eq. (22)), dropping entries it dominates.
    pub fn add(&mut self, theta: f64, phi: f64) {
        self.entries.retain(|&(t, p)| t < theta || p < phi);
        self.entries.push((theta, phi));
    }
}

/// The current point's filter quantities: its infeasibility θ, its objective φ and the
/// directional derivative ∇φᵀd of the search direction.
pub(crate) struct Reference {
    pub theta: f64,
    pub phi: f64,
    pub slope: f64,
}

/// The filter with the infeasibility bounds θ_max and θ_min of its acceptance rule, and the
/// state of the filter reset heuristic ([`FilterRule::end_search`]).
#[derive(Debug, Clone)]
pub(crate) struct FilterRule {
    pub filter: Filter,
    theta_max: f64,
    theta_min: f64,
    /// A trial of the current line search was acceptable to the current point but not to
    /// the filter.
    rejected_by_filter: bool,
    /// Successive line searches with such a trial.
    successive_rejections: usize,
    /// Times the filter was emptied by the heuristic.
    resets: usize,
}

impl FilterRule {
    /// An empty filter with θ_max, θ_min from the infeasibility θ₀ of the start point.
    pub fn new(theta0: f64, s: &Settings) -> Self {
        Self {
            filter: Filter::default(),
            theta_max: s.theta_max_fact * theta0.max(1.0),
            theta_min: s.theta_min_fact * theta0.max(1.0),
            rejected_by_filter: false,
            successive_rejections: 0,
            resets: 0,
        }
    }

    /// Starts a line search's bookkeeping of filter rejections.
    pub fn begin_search(&mut self) {
        self.rejected_by_filter = false;
    }

    /// Ends a line search that accepted a step; empties the filter when the filter alone
    /// rejected a trial in each of the last `filter_reset_trigger` searches, at most
    /// `max_filter_resets` times a solve (IPOPT's reset heuristic). Near a solution the
    /// filter's corners from earlier iterates can lie within rounding of the optimum and
    /// then cut every later step to a sliver (rocket-400 under the SQP: 40 iterations with
    /// α between 10⁻¹ and 2·10⁻⁶ at θ ≈ 3·10⁻¹⁰, each trial acceptable to the current
    /// point). Returns whether the filter was emptied.
    pub fn end_search(&mut self, s: &Settings) -> bool {
        if !self.rejected_by_filter {
            self.successive_rejections = 0;
            return false;
        }
        self.successive_rejections += 1;
        if self.successive_rejections < s.filter_reset_trigger || self.resets >= s.max_filter_resets
        {
            return false;
        }
        self.filter.clear();
        self.resets += 1;
        self.successive_rejections = 0;
        true
    }

    /// α_min of eq. (23): below it the line search gives up. Never below machine epsilon:
    /// at θ = 0 eq. (23) gives 0, and a search whose trials never pass (a direction that is
    /// not one of descent, e.g. from finite-difference gradients) would otherwise halve α
    /// forever.
    pub fn alpha_min(&self, r: &Reference, s: &Settings) -> f64 {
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
        (s.alpha_min_frac * bound).max(f64::EPSILON)
    }

    /// Is a trial with (θ, φ) at step α acceptable (eqs. (18)–(21)), φ compared up to its
    /// rounding error ([`ROUNDING`])? Returns whether it is
    /// an f-type step: the switching condition (19) and the Armijo condition (20) hold, so
    /// the filter is not augmented (Algorithm A, step A-7). A step accepted by sufficient
    /// decrease at θ > θ_min is f-type too when both hold, as in IPOPT.
    /// A trial acceptable to the current point that the filter rejects is recorded for the
    /// reset heuristic ([`Self::end_search`]).
    pub fn acceptable(
        &mut self,
        r: &Reference,
        theta: f64,
        phi: f64,
        alpha: f64,
        s: &Settings,
    ) -> Option<bool> {
        if theta.is_nan() || theta > self.theta_max || !phi.is_finite() {
            return None;
        }
        // IPOPT compares the barrier objectives with a slack of 10 ε relative to the current
        // one, so that rounding error near a stationary point does not reject every step.
        let phi = phi - ROUNDING * r.phi.abs();
        let switching =
            r.slope < 0.0 && alpha * (-r.slope).powf(s.s_phi) > s.delta * r.theta.powf(s.s_theta);
        let armijo = phi <= r.phi + s.eta_phi * alpha * r.slope;
        let f_type = if r.theta <= self.theta_min && switching {
            armijo.then_some(true)
        } else {
            let decrease =
                theta <= (1.0 - s.gamma_theta) * r.theta || phi <= r.phi - s.gamma_phi * r.theta;
            decrease.then_some(switching && armijo)
        };
        if f_type.is_some() && !self.filter.accepts(theta, phi) {
            self.rejected_by_filter = true;
            return None;
        }
        f_type
    }

    /// Adds the corner of an h-type step to the filter (eq. (22)).
    pub fn augment(&mut self, r: &Reference, f_type: bool, s: &Settings) {
        if !f_type {
            self.filter.add(
                (1.0 - s.gamma_theta) * r.theta,
                r.phi - s.gamma_phi * r.theta,
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_switching_armijo_step_far_from_feasibility_leaves_the_filter_unchanged() {
        // θ₀ = 1: θ_min = 1e-4. At θ = 0.5 > θ_min with a steep descent (∇φᵀd = −4, so the
        // switching condition 4^2.3 > 0.5^1.1 holds at α = 1) the trial is accepted by
        // sufficient decrease of θ; as the Armijo condition holds too, it is f-type and the
        // filter is not augmented (Algorithm A, step A-7).
        let s = Settings::default();
        let mut rule = FilterRule::new(1.0, &s);
        let r = Reference {
            theta: 0.5,
            phi: 10.0,
            slope: -4.0,
        };
        let f_type = rule.acceptable(&r, 0.1, 5.0, 1.0, &s);
        assert_eq!(f_type, Some(true));
        rule.augment(&r, true, &s);
        assert!(rule.filter.accepts(0.6, 11.0));
        // The same θ decrease with φ increasing fails Armijo: h-type, and the filter then
        // forbids the corner of the reference point.
        let f_type = rule.acceptable(&r, 0.1, 10.5, 1.0, &s);
        assert_eq!(f_type, Some(false));
        rule.augment(&r, false, &s);
        assert!(!rule.filter.accepts(0.6, 11.0));
    }

    /// A trial acceptable to the current point (θ falls by half) but dominated by a filter
    /// corner, in `filter_reset_trigger` successive searches, empties the filter; a search
    /// without such a rejection starts the count again; `max_filter_resets` bounds the resets.
    #[test]
    fn the_filter_is_emptied_after_successive_searches_it_alone_rejected() {
        let s = Settings {
            filter_reset_trigger: 3,
            max_filter_resets: 1,
            ..Settings::default()
        };
        let r = Reference {
            theta: 1.0,
            phi: 10.0,
            slope: 0.0,
        };
        let mut rule = FilterRule::new(1.0, &s);
        let blocked = |rule: &mut FilterRule| {
            rule.filter.add(0.1, 0.0);
            rule.begin_search();
            let verdict = rule.acceptable(&r, 0.5, 10.0, 1.0, &s);
            (verdict, rule.end_search(&s))
        };
        assert_eq!(blocked(&mut rule), (None, false));
        assert_eq!(blocked(&mut rule), (None, false));
        // A search whose trials the filter did not reject restarts the count.
        rule.begin_search();
        assert_eq!(rule.acceptable(&r, 2.0, 11.0, 1.0, &s), None);
        assert!(!rule.end_search(&s));
        assert_eq!(blocked(&mut rule), (None, false));
        assert_eq!(blocked(&mut rule), (None, false));
        assert_eq!(blocked(&mut rule), (None, true));
        assert!(rule.filter.accepts(0.5, 10.0));
        // The one reset allowed is spent.
        for _ in 0..3 {
            assert_eq!(blocked(&mut rule), (None, false));
        }
    }
}
