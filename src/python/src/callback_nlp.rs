//! An [`Nlp`] whose functions are Python callables: what `stride.minimize` solves.
//!
//! The Python side (`stride/_minimize.py`) turns scipy-style arguments into plain callables
//! that take x as a list and return floats or flat lists: the objective, its gradient, the
//! stacked constraints g(x) (m values), their Jacobian (m × n, row-major) and the Lagrangian
//! Hessian ∇²(σ f + Σ λ_j g_j) (n × n, row-major). Derivatives are dense. A gradient or
//! Jacobian not given is differenced (forward or central, steps `h·max(1, |x_i|)` kept inside
//! the bounds, [`stride::ad::fd`]); without a Hessian the solver runs a quasi-Newton one.
//!
//! A Python exception inside a callable is kept, every later evaluation fails at once (so the
//! solver stops), and the exception is raised again when the solve returns.

use pyo3::prelude::*;
use std::sync::Mutex;
use stride::ad::fd::{Scheme, columns_within};
use stride::ad::{EvalError, EvalResult, SparsityPattern};
use stride::nlp::{Nlp, ProblemInfo};

/// The Python callables of a problem (`None`: differenced, or quasi-Newton for the Hessian).
pub struct Callables {
    /// f(x) -> float.
    pub objective: Py<PyAny>,
    /// ∇f(x) -> n floats.
    pub gradient: Option<Py<PyAny>>,
    /// g(x) -> m floats (required when m > 0).
    pub constraints: Option<Py<PyAny>>,
    /// ∂g/∂x -> m·n floats, row-major.
    pub jacobian: Option<Py<PyAny>>,
    /// (x, σ, λ) -> n·n floats, row-major.
    pub hessian: Option<Py<PyAny>>,
}

/// Evaluation counts of the user's functions.
#[derive(Debug, Default, Clone, Copy)]
pub struct Calls {
    /// Objective evaluations (differencing included).
    pub objective: usize,
    /// Gradient evaluations.
    pub gradient: usize,
    /// Constraint evaluations (differencing included).
    pub constraints: usize,
    /// Jacobian evaluations.
    pub jacobian: usize,
    /// Hessian evaluations.
    pub hessian: usize,
}

/// A problem of Python callables with dense derivative patterns.
pub struct CallbackNlp {
    info: ProblemInfo,
    f: Callables,
    scheme: Scheme,
    jacobian: SparsityPattern,
    hessian: SparsityPattern,
    error: Mutex<Option<PyErr>>,
    calls: Mutex<Calls>,
}

/// The dense pattern of an `m × n` matrix, column by column.
fn dense(m: usize, n: usize) -> Result<SparsityPattern, String> {
    let (mut rows, mut cols) = (Vec::with_capacity(m * n), Vec::with_capacity(m * n));
    for j in 0..n {
        for i in 0..m {
            rows.push(i);
            cols.push(j);
        }
    }
    SparsityPattern::new(m, n, rows, cols).map_err(|e| e.to_string())
}

/// The lower triangle of an `n × n` matrix, column by column.
fn lower(n: usize) -> Result<SparsityPattern, String> {
    let (mut rows, mut cols) = (Vec::new(), Vec::new());
    for j in 0..n {
        for i in j..n {
            rows.push(i);
            cols.push(j);
        }
    }
    SparsityPattern::new(n, n, rows, cols).map_err(|e| e.to_string())
}

impl CallbackNlp {
    /// The problem with `info` (dimensions, bounds, start) and the callables `f`.
    pub fn new(info: ProblemInfo, f: Callables, scheme: Scheme) -> Result<Self, String> {
        let (n, m) = (info.n(), info.m());
        if m > 0 && f.constraints.is_none() {
            return Err(format!("{m} constraint bounds but no constraint function"));
        }
        let hessian = if f.hessian.is_some() {
            lower(n)?
        } else {
            SparsityPattern::empty(n, n)
        };
        Ok(Self {
            jacobian: dense(m, n)?,
            hessian,
            info,
            f,
            scheme,
            error: Mutex::new(None),
            calls: Mutex::new(Calls::default()),
        })
    }

    /// The first exception a callable raised, if any (taken out).
    pub fn take_error(&self) -> Option<PyErr> {
        self.error.lock().ok().and_then(|mut e| e.take())
    }

    /// How often each function was called.
    pub fn calls(&self) -> Calls {
        self.calls.lock().map(|c| *c).unwrap_or_default()
    }

    fn count(&self, which: impl FnOnce(&mut Calls) -> &mut usize) {
        if let Ok(mut c) = self.calls.lock() {
            *which(&mut c) += 1;
        }
    }

    /// Calls `callable` with `args` and converts its result with `convert`; a Python
    /// exception is kept and stops every later call.
    fn call<T>(
        &self,
        what: &str,
        callable: &Py<PyAny>,
        args: impl CallArgs,
        convert: impl FnOnce(&Bound<'_, PyAny>) -> PyResult<T>,
    ) -> EvalResult<T> {
        if self.error.lock().map(|e| e.is_some()).unwrap_or(true) {
            return Err(EvalError::new(format!(
                "{what}: stopped after an exception in a Python function"
            )));
        }
        Python::attach(|py| {
            let result = args.call(py, callable).and_then(|v| convert(&v));
            result.map_err(|e| {
                let message = format!("{what} raised {e}");
                if let Ok(mut slot) = self.error.lock() {
                    slot.get_or_insert(e);
                }
                EvalError::new(message)
            })
        })
    }

    fn scalar(&self, what: &str, callable: &Py<PyAny>, x: &[f64]) -> EvalResult<f64> {
        self.call(what, callable, (x.to_vec(),), |v| v.extract::<f64>())
    }

    fn values(
        &self,
        what: &str,
        callable: &Py<PyAny>,
        x: &[f64],
        len: usize,
    ) -> EvalResult<Vec<f64>> {
        let v = self.call(what, callable, (x.to_vec(),), |v| v.extract::<Vec<f64>>())?;
        if v.len() != len {
            let e = format!("{what} returned {} values, expected {len}", v.len());
            if let Ok(mut slot) = self.error.lock() {
                slot.get_or_insert(crate::errors::model(e.clone()));
            }
            return Err(EvalError::new(e));
        }
        Ok(v)
    }

    fn differenced(
        &self,
        m: usize,
        x: &[f64],
        mut f: impl FnMut(&[f64], &mut [f64]) -> EvalResult<()>,
        mut visit: impl FnMut(usize, &[f64]),
    ) -> EvalResult<()> {
        let b = &self.info.variable_bounds;
        let failed = columns_within(
            &mut f,
            m,
            x,
            (self.scheme.default_step(), self.scheme),
            (&b.lower, &b.upper),
            &mut visit,
        )?;
        match failed.first() {
            Some(failure) => Err(EvalError::new(format!(
                "finite difference in variable {}: {}",
                failure.variable, failure.message
            ))),
            None => Ok(()),
        }
    }
}

/// Argument tuples the callables take.
pub trait CallArgs {
    /// Calls `callable` with these arguments.
    fn call<'py>(self, py: Python<'py>, callable: &Py<PyAny>) -> PyResult<Bound<'py, PyAny>>;
}

impl CallArgs for (Vec<f64>,) {
    fn call<'py>(self, py: Python<'py>, callable: &Py<PyAny>) -> PyResult<Bound<'py, PyAny>> {
        callable.bind(py).call1(self)
    }
}

impl CallArgs for (Vec<f64>, f64, Vec<f64>) {
    fn call<'py>(self, py: Python<'py>, callable: &Py<PyAny>) -> PyResult<Bound<'py, PyAny>> {
        callable.bind(py).call1(self)
    }
}

impl Nlp for CallbackNlp {
    fn info(&self) -> &ProblemInfo {
        &self.info
    }

    fn objective(&self, x: &[f64]) -> EvalResult<f64> {
        self.count(|c| &mut c.objective);
        self.scalar("the objective", &self.f.objective, x)
    }

    fn gradient(&self, x: &[f64], g: &mut [f64]) -> EvalResult<()> {
        match &self.f.gradient {
            Some(grad) => {
                self.count(|c| &mut c.gradient);
                g.copy_from_slice(&self.values("the gradient (jac)", grad, x, x.len())?);
                Ok(())
            }
            None => self.differenced(
                1,
                x,
                |x, out| {
                    out[0] = self.objective(x)?;
                    Ok(())
                },
                |j, d| g[j] = d[0],
            ),
        }
    }

    fn constraints(&self, x: &[f64], c: &mut [f64]) -> EvalResult<()> {
        let Some(cons) = &self.f.constraints else {
            return Ok(());
        };
        self.count(|c| &mut c.constraints);
        c.copy_from_slice(&self.values("the constraints", cons, x, c.len())?);
        Ok(())
    }

    fn jacobian_pattern(&self) -> &SparsityPattern {
        &self.jacobian
    }

    fn jacobian(&self, x: &[f64], values: &mut [f64]) -> EvalResult<()> {
        let (n, m) = (self.info.n(), self.info.m());
        if m == 0 {
            return Ok(());
        }
        match &self.f.jacobian {
            Some(jac) => {
                self.count(|c| &mut c.jacobian);
                let row_major = self.values("the constraint Jacobian", jac, x, m * n)?;
                for j in 0..n {
                    for i in 0..m {
                        values[j * m + i] = row_major[i * n + j];
                    }
                }
                Ok(())
            }
            None => self.differenced(
                m,
                x,
                |x, out| self.constraints(x, out),
                |j, d| values[j * m..(j + 1) * m].copy_from_slice(d),
            ),
        }
    }

    fn hessian_pattern(&self) -> &SparsityPattern {
        &self.hessian
    }

    fn hessian(&self, x: &[f64], sigma: f64, lambda: &[f64], values: &mut [f64]) -> EvalResult<()> {
        let Some(hess) = &self.f.hessian else {
            return Err(EvalError::new(
                "no Hessian was given: the solver uses a quasi-Newton one",
            ));
        };
        self.count(|c| &mut c.hessian);
        let n = self.info.n();
        let h = self.call(
            "the Hessian (hess)",
            hess,
            (x.to_vec(), sigma, lambda.to_vec()),
            |v| v.extract::<Vec<f64>>(),
        )?;
        if h.len() != n * n {
            return Err(EvalError::new(format!(
                "the Hessian returned {} values, expected {}",
                h.len(),
                n * n
            )));
        }
        let mut p = 0;
        for j in 0..n {
            for i in j..n {
                values[p] = h[i * n + j];
                p += 1;
            }
        }
        Ok(())
    }
}
