//! The solve behind `stride.minimize`: a [`CallbackNlp`] of the user's Python functions
//! through the IPM or the SQP (`method`), with a quasi-Newton Hessian when none is given.
//! The scipy-style argument handling (bounds, constraint dicts, `jac=True`, `args`) is in
//! `stride/_minimize.py`; this is the solve and what it returns.

use crate::callback_nlp::{Callables, CallbackNlp};
use crate::{errors, interrupt, options, output::PythonStdout};
use pyo3::prelude::*;
use serde::Serialize;
use stride::ad::fd::Scheme;
use stride::nlp::{Bounds, ProblemInfo};
use stride::solve::{Flow, Settings, Snapshot, SolveControl, SolveReport, Status};

/// The summary handed back next to the arrays.
#[derive(Serialize)]
struct Summary<'a> {
    status: Status,
    success: bool,
    objective: f64,
    iterations: usize,
    nfev: usize,
    njev: usize,
    nhev: usize,
    ncev: usize,
    ncjev: usize,
    hessian_approximation: String,
    report: &'a SolveReport,
}

/// The arrays of a solve: x, g(x), λ, z_L, z_U (stride's signs: ∇f + Jᵀλ − z_L + z_U = 0).
type Arrays = (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>);

/// Solves min f(x) s.t. `cl ≤ g(x) ≤ cu`, `xl ≤ x ≤ xu` from `x0` with the Python callables;
/// `fd` is `forward` or `central` (differenced derivatives), `method` `ipm` or `sqp`.
#[pyfunction]
#[pyo3(signature = (x0, xl, xu, cl, cu, fun, grad, cons, jac, hess, fd, method, options, print_level, callback))]
#[allow(clippy::too_many_arguments)]
pub fn minimize(
    py: Python<'_>,
    x0: Vec<f64>,
    xl: Vec<f64>,
    xu: Vec<f64>,
    cl: Vec<f64>,
    cu: Vec<f64>,
    fun: Py<PyAny>,
    grad: Option<Py<PyAny>>,
    cons: Option<Py<PyAny>>,
    jac: Option<Py<PyAny>>,
    hess: Option<Py<PyAny>>,
    fd: &str,
    method: &str,
    options: Vec<(String, String)>,
    print_level: usize,
    callback: Option<Py<PyAny>>,
) -> PyResult<(String, Arrays)> {
    let n = x0.len();
    let scheme = match fd {
        "forward" => Scheme::Forward,
        "central" => Scheme::Central,
        other => {
            return Err(errors::option(format!(
                "unknown finite-difference scheme '{other}' (forward, central)"
            )));
        }
    };
    let mut base = Settings {
        print_level,
        ..Settings::default()
    };
    base.set("algorithm", method)
        .map_err(|e| errors::option(format!("method: {e}")))?;
    let quasi_newton = hess.is_none();
    if quasi_newton && !options::given(&options, "hessian_approximation") {
        let approximation = if method == "sqp" && n <= 2000 {
            "bfgs"
        } else {
            "limited-memory"
        };
        base.set("hessian_approximation", approximation)
            .map_err(|e| errors::option(e.to_string()))?;
    }
    let settings = options::apply(base, &options)?;
    let info = ProblemInfo {
        name: "minimize".into(),
        variable_bounds: Bounds {
            lower: xl,
            upper: xu,
        },
        constraint_bounds: Bounds {
            lower: cl,
            upper: cu,
        },
        start: x0,
        variable_names: (0..n).map(|i| format!("x[{i}]")).collect(),
        constraint_names: Vec::new(),
    };
    let m = info.m();
    let mut info = info;
    info.constraint_names = (0..m).map(|j| format!("g[{j}]")).collect();
    let callables = Callables {
        objective: fun,
        gradient: grad,
        constraints: cons,
        jacobian: jac,
        hessian: hess,
    };
    let nlp = CallbackNlp::new(info, callables, scheme).map_err(errors::model)?;
    // SAFETY: the problem's callables, the callback and the log attach before they touch
    // Python.
    let (solved, callback_error) = unsafe {
        interrupt::detached(py, || {
            let mut log = PythonStdout::new();
            let mut raised: Option<PyErr> = None;
            let mut watch = |s: &Snapshot<'_>| -> Flow {
                let Some(callback) = &callback else {
                    return Flow::Continue;
                };
                Python::attach(|py| {
                    let answer = callback
                        .bind(py)
                        .call1((s.x.to_vec(), s.objective))
                        .and_then(|v| v.is_truthy());
                    match answer {
                        Ok(false) => Flow::Continue,
                        Ok(true) => Flow::Stop,
                        Err(e) => {
                            raised.get_or_insert(e);
                            Flow::Stop
                        }
                    }
                })
            };
            let control = SolveControl {
                out: Some(&mut log),
                callback: Some(&mut watch),
                ..SolveControl::default()
            };
            let solved = stride::algorithms::solve_controlled(&nlp, &settings, control);
            (solved, raised)
        })
    }?;
    if let Some(e) = nlp.take_error().or(callback_error) {
        return Err(e);
    }
    let (solution, report) = solved.map_err(|e| errors::from_solve(&e))?;
    let calls = nlp.calls();
    let summary = Summary {
        status: report.status,
        success: report.status.is_success(),
        objective: solution.objective,
        iterations: report.iterations,
        nfev: calls.objective,
        njev: calls.gradient,
        nhev: calls.hessian,
        ncev: calls.constraints,
        ncjev: calls.jacobian,
        hessian_approximation: settings.get("hessian_approximation").unwrap_or_default(),
        report: &report,
    };
    let json = serde_json::to_string(&summary).map_err(|e| errors::solve(e.to_string()))?;
    Ok((
        json,
        (
            solution.x,
            solution.constraints,
            solution.lambda,
            solution.z_lower,
            solution.z_upper,
        ),
    ))
}
