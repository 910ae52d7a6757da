//! `stride.solve_nl`: an AMPL `.nl` file solved in-process, the solution handed back as
//! arrays. The problem, the options (IPOPT's names) and the signs of the multipliers are those
//! of `stride stub -AMPL`: the values equal the `.sol` file the command writes.

use crate::{errors, interrupt, options, output::PythonStdout};
use pyo3::prelude::*;
use serde::Serialize;
use stride::ampl::driver::stub_paths;
use stride::ampl::problem::AmplNlp;
use stride::ampl::reader::read_nl;
use stride::ampl::sol::solve_result;
use stride::nlp::Nlp;
use stride::solve::{Settings, SolveControl, SolveReport, Status};

/// What a `.nl` solve gives back to Python (arrays next to a JSON summary).
#[derive(Serialize)]
struct Summary<'a> {
    status: Status,
    success: bool,
    solve_result_num: i32,
    message: &'static str,
    objective: f64,
    iterations: usize,
    variable_names: &'a [String],
    constraint_names: &'a [String],
    report: &'a SolveReport,
}

/// Names from an AMPL `.col`/`.row` file next to the stub, or none.
fn read_names(path: &std::path::Path) -> Vec<String> {
    std::fs::read_to_string(path)
        .map(|t| t.lines().map(str::to_string).collect())
        .unwrap_or_default()
}

/// The arrays of a `.nl` solve: x, g(x), constraint duals, lower and upper bound duals (AMPL's
/// signs, as in the `.sol` file).
type Arrays = (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>);

/// Reads and solves `path` (a `.nl` file or its stub) with `options`; returns the summary as
/// JSON and the arrays.
#[pyfunction]
pub fn solve_nl(
    py: Python<'_>,
    path: String,
    options: Vec<(String, String)>,
) -> PyResult<(String, Arrays)> {
    let (nl_path, sol_path) = stub_paths(&path);
    let nl = read_nl(&nl_path).map_err(|e| errors::model(e.to_string()))?;
    let settings = options::apply(Settings::default(), &options)?;
    let mut nlp = AmplNlp::new(&nl, None).map_err(|e| errors::model(e.to_string()))?;
    let base = sol_path.with_extension("");
    // AMPL's .row file lists the constraints, then the objectives.
    let mut rows = read_names(&base.with_extension("row"));
    rows.truncate(nlp.info().m());
    nlp.set_names(read_names(&base.with_extension("col")), rows);
    // SAFETY: the solve touches no Python object but through `PythonStdout`, which attaches.
    let solved = unsafe {
        interrupt::detached(py, || {
            let mut log = PythonStdout::new();
            let control = SolveControl {
                out: Some(&mut log),
                ..SolveControl::default()
            };
            stride::algorithms::solve_controlled(&nlp, &settings, control)
        })
    }?;
    let (solution, report) = solved.map_err(|e| errors::from_solve(&e))?;
    let sign = nlp.sign();
    let (code, message) = solve_result(report.status);
    let summary = Summary {
        status: report.status,
        success: report.status.is_success(),
        solve_result_num: code,
        message,
        objective: sign * solution.objective,
        iterations: report.iterations,
        variable_names: &nlp.info().variable_names,
        constraint_names: &nlp.info().constraint_names,
        report: &report,
    };
    let json = serde_json::to_string(&summary).map_err(|e| errors::solve(e.to_string()))?;
    let duals = solution.lambda.iter().map(|l| -sign * l).collect();
    let z_lower = solution.z_lower.iter().map(|z| sign * z).collect();
    let z_upper = solution.z_upper.iter().map(|z| -sign * z).collect();
    Ok((
        json,
        (solution.x, solution.constraints, duals, z_lower, z_upper),
    ))
}
