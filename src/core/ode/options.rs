//! Options of the DOP853 integrator, with Hairer's defaults.

use super::error::OdeError;

/// Settings of [`crate::ode::Dop853`]. Defaults are those of Hairer's `dop853.f`
/// (WORK(2..6), IWORK(1)); construct with [`Options::default`] or [`Options::with_tol`] and
/// change fields directly.
///
/// The local error test is Hairer's: with `sk_i = atol + rtol max(|y0_i|, |y1_i|)` a step is
/// accepted when the combined 5th/3rd-order estimate satisfies `err <= 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Relative tolerance (default 1e-6).
    pub rtol: f64,
    /// Absolute tolerance (default 1e-6).
    pub atol: f64,
    /// Maximal number of attempted steps (default 100 000, as NMAX).
    pub max_steps: usize,
    /// Maximal step size; `None` means |t_end − t0| (Hairer's default HMAX = XEND − X).
    pub h_max: Option<f64>,
    /// Initial step size; `None` computes it with Hairer's HINIT heuristic.
    pub h_init: Option<f64>,
    /// Safety factor in the step-size prediction (default 0.9); must lie in (1e-4, 1).
    pub safety: f64,
    /// Lower bound of h_new / h (default 0.333).
    pub fac1: f64,
    /// Upper bound of h_new / h (default 6.0).
    pub fac2: f64,
    /// Lund stabilisation exponent β of the PI controller (default 0.0, at most 0.2).
    pub beta: f64,
    /// Compute the 7th-order dense output on every accepted step (3 extra evaluations per
    /// step); needed for interpolated output in
    /// [`crate::ode::Integrator::integrate_to_times`] (default false: step exactly onto the
    /// output times).
    pub dense: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            rtol: 1e-6,
            atol: 1e-6,
            max_steps: 100_000,
            h_max: None,
            h_init: None,
            safety: 0.9,
            fac1: 0.333,
            fac2: 6.0,
            beta: 0.0,
            dense: false,
        }
    }
}

impl Options {
    /// Hairer's defaults with the given relative and absolute tolerances.
    pub fn with_tol(rtol: f64, atol: f64) -> Self {
        Options {
            rtol,
            atol,
            ..Options::default()
        }
    }

    /// Check every field; the first violation is returned as [`OdeError::InvalidOption`].
    pub fn validate(&self) -> Result<(), OdeError> {
        let bad = |name, value, reason| {
            Err(OdeError::InvalidOption {
                name,
                value,
                reason,
            })
        };
        if !(self.rtol.is_finite() && self.rtol >= 0.0) {
            return bad("rtol", self.rtol, "must be finite and >= 0");
        }
        if !(self.atol.is_finite() && self.atol >= 0.0) {
            return bad("atol", self.atol, "must be finite and >= 0");
        }
        if self.rtol == 0.0 && self.atol == 0.0 {
            return bad("rtol", self.rtol, "rtol and atol cannot both be 0");
        }
        if self.max_steps == 0 {
            return bad("max_steps", 0.0, "must be >= 1");
        }
        if let Some(h) = self.h_max
            && !(h.is_finite() && h > 0.0)
        {
            return bad("h_max", h, "must be finite and > 0");
        }
        if let Some(h) = self.h_init
            && !(h.is_finite() && h > 0.0)
        {
            return bad(
                "h_init",
                h,
                "must be finite and > 0 (its sign is taken from t_end - t0)",
            );
        }
        if !(self.safety > 1e-4 && self.safety < 1.0) {
            return bad("safety", self.safety, "must lie in (1e-4, 1)");
        }
        if !(self.fac1 > 0.0 && self.fac1 <= 1.0) {
            return bad("fac1", self.fac1, "must lie in (0, 1]");
        }
        if !(self.fac2.is_finite() && self.fac2 >= 1.0) {
            return bad("fac2", self.fac2, "must be finite and >= 1");
        }
        if !(0.0..=0.2).contains(&self.beta) {
            return bad("beta", self.beta, "must lie in [0, 0.2]");
        }
        Ok(())
    }
}
