//! `stride.gait.solve`: one walking step of the paper's biped, optimised by multi-start as
//! `stride solve` does (the same problem, the same settings: the same bits), with the node
//! trajectory and the step sampled in time handed back for NumPy; `stride.gait.design`: the
//! link ratio that minimises the optimal cost, as `stride design` finds it.

use crate::{errors, interrupt, options, output::PythonStdout};
use pyo3::prelude::*;
use serde::Serialize;
use stride::gait::design::{DesignOptions, design_ratio, ratio_interval};
use stride::gait::{
    CostKind, GaitError, GaitOptions, GaitProblem, GaitProfile, GaitResult, Leg, LegKind,
    StepParameter, Transcription, cost_sensitivity, gait_settings, solve_gait,
};

/// A result of `stride solve --json` and the time series the paper plots.
#[derive(Serialize)]
struct Solved<'a> {
    /// The fields of `stride solve --json`.
    result: &'a GaitResult,
    /// Time of each node, 0 … T = D/V.
    times: Vec<f64>,
    /// (X, Y, Ẋ, Ẏ) at each node.
    states: Vec<[f64; 4]>,
    /// Leg force F at each node.
    forces: Vec<f64>,
    /// The step sampled inside every interval (time, X, Y, F, ℓ, F ℓ̇, Γ₁, Γ₂, joint powers).
    profile: &'a GaitProfile,
    /// The best start's solver report.
    report: &'a stride::solve::SolveReport,
    /// dJ*/dp for the parameters asked for, by name (absent when none were).
    #[serde(skip_serializing_if = "Option::is_none")]
    sensitivity: Option<serde_json::Value>,
}

/// The problem and the solve options of the arguments, checked with the messages of
/// `stride solve` (naming the argument at fault).
#[allow(clippy::too_many_arguments)]
fn setup(
    leg: &str,
    ratio: f64,
    speed: f64,
    step: f64,
    cost: &str,
    nodes: usize,
    lmin: f64,
    transcription: &str,
    starts: usize,
    method: &str,
    options: &[(String, String)],
    print_level: usize,
) -> PyResult<(GaitProblem, GaitOptions)> {
    let bad = |arg: &str, e: String| errors::option(format!("invalid value for {arg}: {e}"));
    let kind: LegKind = leg
        .parse()
        .map_err(|e: stride::gait::LegError| bad("leg", e.to_string()))?;
    let leg = Leg::new(kind, ratio).map_err(|e| bad("ratio", e.to_string()))?;
    let cost: CostKind = cost.parse().map_err(|e: String| bad("cost", e))?;
    let transcription: Transcription = transcription
        .parse()
        .map_err(|e: String| bad("transcription", e))?;
    let mut problem = GaitProblem::paper(leg, cost);
    problem.speed = speed;
    problem.step = step;
    problem.nodes = nodes;
    problem.lmin = lmin;
    problem
        .validate()
        .map_err(|e| errors::model(e.to_string()))?;
    if starts == 0 {
        return Err(bad("starts", "must be at least 1".into()));
    }
    let mut base = stride::solve::Settings {
        print_level,
        ..gait_settings()
    };
    base.set("algorithm", method)
        .map_err(|e| bad("method", e.to_string()))?;
    let settings = options::apply(base, options)?;
    let options = GaitOptions {
        transcription,
        starts,
        settings,
        ..GaitOptions::default()
    };
    Ok((problem, options))
}

/// Solves one step; returns the result, the node trajectory and the sampled step as JSON.
#[pyfunction]
#[pyo3(signature = (leg, ratio, speed, step, cost, nodes, lmin, transcription, starts, method, options, print_level, samples, sensitivity))]
#[allow(clippy::too_many_arguments)]
pub fn gait_solve(
    py: Python<'_>,
    leg: &str,
    ratio: f64,
    speed: f64,
    step: f64,
    cost: &str,
    nodes: usize,
    lmin: f64,
    transcription: &str,
    starts: usize,
    method: &str,
    options: Vec<(String, String)>,
    print_level: usize,
    samples: usize,
    sensitivity: &str,
) -> PyResult<String> {
    let (problem, options) = setup(
        leg,
        ratio,
        speed,
        step,
        cost,
        nodes,
        lmin,
        transcription,
        starts,
        method,
        &options,
        print_level,
    )?;
    if samples == 0 {
        return Err(errors::option(
            "invalid value for samples: must be at least 1",
        ));
    }
    let parameters = match sensitivity {
        "" => Vec::new(),
        list => StepParameter::parse_list(list)
            .map_err(|e| errors::option(format!("invalid value for sensitivity: {e}")))?,
    };
    // SAFETY: the solve touches no Python object but through `PythonStdout`, which attaches.
    let solved = unsafe {
        interrupt::detached(py, || {
            let mut log = PythonStdout::new();
            let result = solve_gait(&problem, &options, &mut log)?;
            let profile = GaitProfile::sample(&problem, &result.trajectory, samples)?;
            let sensitivity = match parameters.is_empty() {
                true => None,
                false => Some(
                    cost_sensitivity(&problem, &options, &result, &parameters)?
                        .to_json(&parameters),
                ),
            };
            Ok::<_, stride::gait::GaitError>((result, profile, sensitivity))
        })
    }?;
    let (result, profile, sensitivity) = solved.map_err(|e| errors::solve(e.to_string()))?;
    let t = &result.trajectory;
    let duration = problem.duration();
    let times = (0..t.x.len())
        .map(|i| duration * i as f64 / problem.nodes as f64)
        .collect();
    let states = (0..t.x.len()).map(|i| t.state(i)).collect();
    let out = Solved {
        result: &result,
        times,
        states,
        forces: t.force.clone(),
        profile: &profile,
        report: &result.report,
        sensitivity,
    };
    serde_json::to_string(&out).map_err(|e| errors::solve(e.to_string()))
}

/// Finds the ratio r* that minimises the optimal cost over `[ratio_min, ratio_max]` (each
/// `None`: [`ratio_interval`]'s end), starting at `ratio`; returns the design as `stride
/// design --json` prints it, the optimum at r* under `"result"`.
#[pyfunction]
#[pyo3(signature = (leg, ratio, speed, step, cost, nodes, lmin, transcription, starts, method, options, print_level, ratio_min, ratio_max, tolerance))]
#[allow(clippy::too_many_arguments)]
pub fn gait_design(
    py: Python<'_>,
    leg: &str,
    ratio: f64,
    speed: f64,
    step: f64,
    cost: &str,
    nodes: usize,
    lmin: f64,
    transcription: &str,
    starts: usize,
    method: &str,
    options: Vec<(String, String)>,
    print_level: usize,
    ratio_min: Option<f64>,
    ratio_max: Option<f64>,
    tolerance: f64,
) -> PyResult<String> {
    let (problem, options) = setup(
        leg,
        ratio,
        speed,
        step,
        cost,
        nodes,
        lmin,
        transcription,
        starts,
        method,
        &options,
        print_level,
    )?;
    let (lo, hi) = ratio_interval(&problem);
    let interval = (ratio_min.unwrap_or(lo), ratio_max.unwrap_or(hi));
    if !(interval.0 > 0.0 && interval.0 < interval.1) {
        return Err(errors::option(format!(
            "invalid value for ratio_min: need 0 < ratio_min < ratio_max, got [{}, {}]",
            interval.0, interval.1
        )));
    }
    let design = DesignOptions {
        interval: Some(interval),
        start: ratio,
        tolerance,
        ..DesignOptions::default()
    };
    // SAFETY: the search touches no Python object.
    let found = unsafe { interrupt::detached(py, || design_ratio(&problem, &options, &design)) }?
        .map_err(|e| match e {
        GaitError::Invalid(message) => errors::option(message),
        other => errors::solve(other.to_string()),
    })?;
    let failed = |e: serde_json::Error| errors::solve(e.to_string());
    let mut value = serde_json::to_value(&found).map_err(failed)?;
    if let Some(object) = value.as_object_mut() {
        object.insert(
            "result".into(),
            serde_json::to_value(&found.result).map_err(failed)?,
        );
    }
    serde_json::to_string(&value).map_err(failed)
}
