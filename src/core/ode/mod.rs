//! Explicit Runge–Kutta integrators generic over the dual scalar: DOP853 and fixed-step RK4.
//!
//! A model author writes the right-hand side once, as a closure over `(t, y, dy)` generic in
//! the scalar `D` ([`crate::ad::Scalar`]):
//!
//! ```
//! use stride::ode::{Dop853, Integrator, Options};
//! let mut ode = Dop853::<f64>::new(Options::with_tol(1e-12, 1e-12));
//! let k = 0.5;
//! let mut y = [1.0];
//! let stats = ode.integrate(|_t, y, dy| dy[0] = -y[0] * k, 0.0, 2.0, &mut y).unwrap();
//! assert!((y[0] - (-1.0f64).exp()).abs() < 1e-12);
//! assert_eq!(stats.nfev, 2 + 11 * stats.nstep + stats.naccept);
//! ```
//!
//! With `D = DualSVec64<N>` (seeded initial state, parameters captured by the closure, or a dual
//! end time) the tangents of the result are the exact derivatives of the discrete solution on
//! the step sequence the `f64` solve takes (see [`dop853`]).
//!
//! Failure is a value: the right-hand side returns nothing, and NaN/Inf written into `dy`
//! (real parts) is reported as [`OdeError::NonFinite`] — a model that cannot evaluate can
//! signal it by writing NaN. Tangent parts are not checked.

pub mod dense;
pub mod dop853;
pub mod error;
pub mod hinit;
pub mod options;
pub mod rk4;
pub mod stats;
pub mod tableau;

pub use dense::DenseOutput;
pub use dop853::{AcceptedStep, Dop853};
pub use error::OdeError;
pub use hinit::initial_step;
pub use options::Options;
pub use rk4::Rk4;
pub use stats::Stats;

use crate::ad::Scalar;

/// An integrator of `y' = f(t, y)` generic over the scalar, so benchmarks and models can swap
/// [`Dop853`] and [`Rk4`].
pub trait Integrator<D: Scalar> {
    /// Integrate from `t0` to `t1` (t1 < t0 integrates backwards), overwriting `y` (the state
    /// at t0) with the state at t1. `rhs(t, y, dy)` writes f(t, y) into `dy`.
    fn integrate<F>(&mut self, rhs: F, t0: D, t1: D, y: &mut [D]) -> Result<Stats, OdeError>
    where
        F: FnMut(D, &[D], &mut [D]);

    /// Integrate from `t0` through the ordered output times `times` (monotone in the direction
    /// of integration, the first not before t0) without restarting, calling
    /// `out(i, times[i], y(times[i]))` for each; `y` ends as the state at the last time.
    fn integrate_to_times<F, O>(
        &mut self,
        rhs: F,
        t0: D,
        times: &[D],
        y: &mut [D],
        out: O,
    ) -> Result<Stats, OdeError>
    where
        F: FnMut(D, &[D], &mut [D]),
        O: FnMut(usize, D, &[D]);
}

/// Output times must be finite and monotone (non-strictly) in the direction of integration.
pub(crate) fn check_times<D: Scalar>(t0: D, times: &[D]) -> Result<(), OdeError> {
    let Some(last) = times.last() else {
        return Ok(());
    };
    let dir = if last.re() >= t0.re() { 1.0 } else { -1.0 };
    let mut prev = t0.re();
    for (index, t) in times.iter().enumerate() {
        let tr = t.re();
        if !tr.is_finite() || (tr - prev) * dir < 0.0 {
            return Err(OdeError::OutputTimes {
                index,
                t: tr,
                t0: t0.re(),
            });
        }
        prev = tr;
    }
    Ok(())
}
