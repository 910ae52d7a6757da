//! Errors of the integrators: every failure is a value, never a panic.

use thiserror::Error;

/// Why an integration stopped before reaching its end time.
///
/// Times and step sizes are reported as the real parts (`f64`) of the dual values.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum OdeError {
    /// More than `max_steps` steps (accepted + rejected, Hairer's NSTEP) would be needed.
    #[error("more than max_steps = {max_steps} steps needed; stopped at t = {t:e} with h = {h:e}")]
    MaxSteps {
        /// The step limit ([`crate::ode::Options::max_steps`]).
        max_steps: usize,
        /// Time reached.
        t: f64,
        /// Step size that would have been tried next.
        h: f64,
    },
    /// The step size fell below the rounding level of t (`0.1 |h| <= |t| uround`, dop853.f).
    #[error("step size too small at t = {t:e}: h = {h:e} (0.1|h| <= |t|*uround)")]
    StepTooSmall {
        /// Time reached.
        t: f64,
        /// The step size that was too small.
        h: f64,
    },
    /// The right-hand side or the state became NaN or infinite (real parts).
    #[error(
        "non-finite value (NaN or Inf) in the right-hand side or state at t = {t:e} (h = {h:e})"
    )]
    NonFinite {
        /// Start time of the step (or the initial time) where it was detected.
        t: f64,
        /// The step size being tried (0 at the initial point).
        h: f64,
    },
    /// An option is out of range (see [`crate::ode::Options::validate`]).
    #[error("invalid ODE option `{name}` = {value:e}: {reason}")]
    InvalidOption {
        /// Option name, as the field of [`crate::ode::Options`].
        name: &'static str,
        /// The offending value.
        value: f64,
        /// What is required.
        reason: &'static str,
    },
    /// Output times must be finite and ordered in the direction of integration, starting at
    /// or after t0.
    #[error(
        "output time #{index} t = {t:e} is not finite or not ordered in the direction of integration from t0 = {t0:e}"
    )]
    OutputTimes {
        /// Index into the list of output times.
        index: usize,
        /// The offending time.
        t: f64,
        /// The initial time.
        t0: f64,
    },
    /// The state slice is empty.
    #[error("the state vector is empty")]
    EmptyState,
}
