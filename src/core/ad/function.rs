//! Functions written once, generic over the scalar, that the derivative drivers differentiate.
//!
//! Rust closures cannot be generic, so a function that is to be evaluated with `f64` and with
//! several dual types is a small type implementing one of these traits.

use super::{EvalResult, Scalar};

/// A scalar function `f: Rⁿ → R`, written once for every [`Scalar`].
///
/// ```
/// use stride::ad::{EvalResult, Scalar, ScalarFn};
/// struct Rosenbrock;
/// impl ScalarFn for Rosenbrock {
///     fn eval<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
///         let a = -x[0] + 1.0;
///         let b = x[1] - x[0] * x[0];
///         Ok(a * a + b * b * 100.0)
///     }
/// }
/// let (f, g) = stride::ad::gradient(&Rosenbrock, &[1.0, 1.0]).unwrap();
/// assert_eq!((f, g), (0.0, vec![0.0, 0.0]));
/// ```
pub trait ScalarFn {
    /// Evaluates `f(x)`.
    fn eval<D: Scalar>(&self, x: &[D]) -> EvalResult<D>;
}

/// A vector function `f: Rⁿ → Rᵐ`, written once for every [`Scalar`].
pub trait VectorFn {
    /// The most inputs the function is ever called with (default: no bound). The drivers
    /// compile the dual types of their width ladder only up to it, so a small function costs
    /// a fraction of the compile time; a call with more inputs is an evaluation error.
    const MAX_INPUTS: usize = usize::MAX;
    /// The fewest inputs the function is ever called with (default 0). With both bounds the
    /// drivers compile only the widths between them: a dense model of n variables, whose
    /// every element reads all n, gets one width per pass instead of the whole ladder below
    /// n. A call with fewer inputs is an evaluation error.
    const MIN_INPUTS: usize = 0;
    /// Number of outputs m.
    fn len_out(&self) -> usize;
    /// Evaluates `f(x)` into `out` (length [`len_out`](Self::len_out)).
    fn eval<D: Scalar>(&self, x: &[D], out: &mut [D]) -> EvalResult<()>;
}

/// A [`ScalarFn`] seen as a [`VectorFn`] with one output.
pub(crate) struct AsVector<'a, F>(pub &'a F);

impl<F: ScalarFn> VectorFn for AsVector<'_, F> {
    fn len_out(&self) -> usize {
        1
    }
    fn eval<D: Scalar>(&self, x: &[D], out: &mut [D]) -> EvalResult<()> {
        out[0] = self.0.eval(x)?;
        Ok(())
    }
}
