//! First derivatives by finite differences of a problem's own functions, as a user of IPOPT or
//! SNOPT without derivatives runs: the gradient and the Jacobian from one difference pass over
//! F(x) = (c(x), f(x)), with steps kept inside the variable bounds (`stride::ad::fd`). There is
//! no Hessian; variants that use this pair it with a quasi-Newton one.

use crate::ad::fd::{Scheme, columns_within};
use crate::ad::{EvalError, EvalResult, SparsityPattern};
use crate::nlp::{Nlp, ProblemInfo};
use std::cell::RefCell;

/// A point and the gradient and Jacobian values (pattern order) differenced there.
struct Differenced {
    x: Vec<f64>,
    gradient: Vec<f64>,
    jacobian: Vec<f64>,
}

/// `inner` with finite-difference first derivatives (relative step `h`, scheme `scheme`).
pub struct FiniteDifferenceNlp<'a> {
    inner: &'a dyn Nlp,
    scheme: Scheme,
    h: f64,
    last: RefCell<Option<Differenced>>,
}

impl<'a> FiniteDifferenceNlp<'a> {
    /// Differences of `inner` with the scheme's default step.
    pub fn new(inner: &'a dyn Nlp, scheme: Scheme) -> Self {
        Self::with_step(inner, scheme, scheme.default_step())
    }

    /// Differences of `inner` with relative step `h` (the step of variable i is
    /// `h·max(1, |x_i|)`, [`crate::ad::fd::step`]).
    pub fn with_step(inner: &'a dyn Nlp, scheme: Scheme, h: f64) -> Self {
        Self {
            inner,
            scheme,
            h,
            last: RefCell::new(None),
        }
    }

    /// The gradient and Jacobian values at x, differenced once per point.
    fn derivatives(&self, x: &[f64]) -> EvalResult<()> {
        if self.last.borrow().as_ref().is_some_and(|d| d.x == x) {
            return Ok(());
        }
        let info = self.inner.info();
        let m = info.m();
        let stacked = |x: &[f64], out: &mut [f64]| -> EvalResult<()> {
            self.inner.constraints(x, &mut out[..m])?;
            out[m] = self.inner.objective(x)?;
            Ok(())
        };
        let bounds = &info.variable_bounds;
        let pattern = self.inner.jacobian_pattern();
        let mut gradient = vec![0.0; info.n()];
        let mut jacobian = vec![0.0; pattern.nnz()];
        let step = (self.h, self.scheme);
        let failed = columns_within(
            stacked,
            m + 1,
            x,
            step,
            (&bounds.lower, &bounds.upper),
            |c, d| {
                gradient[c] = d[m];
                // the pattern is sorted by column: column c's entries are one range
                let from = pattern.cols().partition_point(|&col| col < c);
                let to = pattern.cols().partition_point(|&col| col <= c);
                for p in from..to {
                    jacobian[p] = d[pattern.rows()[p]];
                }
            },
        )?;
        if let Some(failure) = failed.first() {
            return Err(EvalError::new(format!(
                "finite difference in variable {}: {}",
                failure.variable, failure.message
            )));
        }
        *self.last.borrow_mut() = Some(Differenced {
            x: x.to_vec(),
            gradient,
            jacobian,
        });
        Ok(())
    }
}

impl Nlp for FiniteDifferenceNlp<'_> {
    fn info(&self) -> &ProblemInfo {
        self.inner.info()
    }

    fn objective(&self, x: &[f64]) -> EvalResult<f64> {
        self.inner.objective(x)
    }

    fn gradient(&self, x: &[f64], g: &mut [f64]) -> EvalResult<()> {
        self.derivatives(x)?;
        let last = self.last.borrow();
        g.copy_from_slice(&last.as_ref().expect("set by derivatives").gradient);
        Ok(())
    }

    fn constraints(&self, x: &[f64], c: &mut [f64]) -> EvalResult<()> {
        self.inner.constraints(x, c)
    }

    fn jacobian_pattern(&self) -> &SparsityPattern {
        self.inner.jacobian_pattern()
    }

    fn jacobian(&self, x: &[f64], values: &mut [f64]) -> EvalResult<()> {
        self.derivatives(x)?;
        let last = self.last.borrow();
        values.copy_from_slice(&last.as_ref().expect("set by derivatives").jacobian);
        Ok(())
    }

    fn hessian_pattern(&self) -> &SparsityPattern {
        self.inner.hessian_pattern()
    }

    fn hessian(&self, _: &[f64], _: f64, _: &[f64], _: &mut [f64]) -> EvalResult<()> {
        Err(EvalError::new(
            "finite-difference derivatives give no Hessian: use a quasi-Newton one",
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::Hs071;
    use crate::nlp::ModelNlp;

    #[test]
    fn differences_match_the_exact_derivatives_of_hs071() {
        let exact = ModelNlp::exact(Hs071).unwrap();
        let x = [1.1, 4.9, 3.8, 1.4];
        let mut g = [0.0; 4];
        exact.gradient(&x, &mut g).unwrap();
        let mut j = vec![0.0; exact.jacobian_pattern().nnz()];
        exact.jacobian(&x, &mut j).unwrap();
        for (scheme, tol) in [(Scheme::Forward, 1e-6), (Scheme::Central, 1e-9)] {
            let fd = FiniteDifferenceNlp::new(&exact, scheme);
            let mut gf = [0.0; 4];
            fd.gradient(&x, &mut gf).unwrap();
            let mut jf = vec![0.0; j.len()];
            fd.jacobian(&x, &mut jf).unwrap();
            for (a, b) in g.iter().chain(&j).zip(gf.iter().chain(&jf)) {
                assert!(
                    (a - b).abs() <= tol * a.abs().max(1.0),
                    "{scheme:?}: {a} vs {b}"
                );
            }
        }
    }
}
