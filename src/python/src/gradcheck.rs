//! `stride.gradcheck`: the derivative checker of `stride gradcheck` on a built-in model, a
//! gait transcription or an `.nl` file; the report handed back as a dict.

use crate::{errors, interrupt};
use pyo3::prelude::*;
use stride::ad::fd::Scheme;
use stride::cli::CliError;
use stride::nlp::check::{CheckOptions, CheckPoint};

/// Checks `model` (a name of `stride gradcheck --model`, or an `.nl` path); returns the
/// report as JSON.
#[pyfunction]
#[pyo3(signature = (model, n, scheme, step, tol, at_start, radius, seed, second_order, sweep))]
#[allow(clippy::too_many_arguments)]
pub fn gradcheck(
    py: Python<'_>,
    model: String,
    n: usize,
    scheme: &str,
    step: Option<f64>,
    tol: f64,
    at_start: bool,
    radius: f64,
    seed: u64,
    second_order: bool,
    sweep: bool,
) -> PyResult<String> {
    let bad = |arg: &str, e: String| errors::option(format!("invalid value for {arg}: {e}"));
    let scheme = match scheme {
        "forward" => Scheme::Forward,
        "central" => Scheme::Central,
        other => return Err(bad("scheme", format!("'{other}' (forward, central)"))),
    };
    let positive = |arg: &str, v: f64| {
        if v > 0.0 && v < 1.0 {
            Ok(v)
        } else {
            Err(bad(arg, format!("{v} must be in (0, 1)")))
        }
    };
    let step_given = step.is_some();
    let step = positive("step", step.unwrap_or(scheme.default_step()))?;
    let tol = positive("tol", tol)?;
    if !(0.0..=10.0).contains(&radius) {
        return Err(bad("radius", format!("{radius} is outside [0, 10]")));
    }
    let point = if at_start {
        CheckPoint::Start
    } else {
        CheckPoint::Perturbed { radius, seed }
    };
    let options = CheckOptions {
        point,
        scheme,
        step,
        tol,
        second_order,
        sweep,
    };
    // SAFETY: the check touches no Python object.
    let report = unsafe {
        interrupt::detached(py, || {
            stride::cli::gradcheck_model(&model, n, &options, step_given)
        })
    }?;
    let report = report.map_err(|e| match e {
        CliError::Invalid { .. } => errors::option(e.to_string()),
        other => errors::model(other.to_string()),
    })?;
    serde_json::to_string(&report).map_err(|e| errors::solve(e.to_string()))
}
