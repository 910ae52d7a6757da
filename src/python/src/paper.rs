//! `stride.paper`: the paper's study (`stride paper`), its figures, results and report written
//! into `out`, the cases handed back.

use crate::{errors, interrupt};
use pyo3::prelude::*;
use serde::Serialize;
use stride::gait::CostKind;
use stride::paper::sensitivity::{Parameter, full_variations};
use stride::paper::study::{Case, StudyOptions};
use stride::paper::{PaperOptions, run};

/// What the study produced.
#[derive(Serialize)]
struct Ran<'a> {
    cases: &'a [Case],
    seconds: f64,
    solves: usize,
    files: Vec<String>,
}

/// Runs the study as `stride paper [--quick] --out OUT ...` does; returns the cases (the
/// content of `results/results.json`), the wall time, the solve count and the files as JSON.
#[pyfunction]
#[pyo3(signature = (out, quick, speeds, nodes, starts, transcription, threads, method, command))]
#[allow(clippy::too_many_arguments)]
pub fn paper(
    py: Python<'_>,
    out: String,
    quick: bool,
    speeds: Option<Vec<f64>>,
    nodes: Option<usize>,
    starts: Option<usize>,
    transcription: Option<String>,
    threads: Option<usize>,
    method: Option<String>,
    command: String,
) -> PyResult<String> {
    let bad = |arg: &str, e: String| errors::option(format!("invalid value for {arg}: {e}"));
    let mut study = if quick {
        StudyOptions::quick()
    } else {
        StudyOptions::default()
    };
    if let Some(v) = speeds {
        study.speeds = v;
    }
    if let Some(n) = nodes {
        study.nodes = n;
    }
    if let Some(k) = starts {
        study.starts = k;
    }
    if let Some(t) = transcription {
        study.transcription = t.parse().map_err(|e| bad("transcription", e))?;
    }
    if let Some(m) = method {
        study.algorithm = m.parse().map_err(|e| bad("method", e))?;
    }
    study
        .validate()
        .map_err(|e| errors::option(e.to_string()))?;
    let threads = match threads {
        Some(0) => return Err(bad("threads", "must be at least 1".into())),
        Some(t) => t,
        None => 0,
    };
    let variations = if quick {
        vec![(CostKind::Tcot, Parameter::EpsAcos, 1e-6)]
    } else {
        full_variations()
    };
    let options = PaperOptions {
        study,
        variations,
        out: out.into(),
        command,
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| errors::solve(e.to_string()))?;
    // SAFETY: the study touches no Python object.
    let outcome = unsafe { interrupt::detached(py, || pool.install(|| run(&options, &|_| {}))) }?;
    let ran = outcome.map_err(|e| errors::solve(e.to_string()))?;
    let summary = Ran {
        cases: &ran.cases,
        seconds: ran.seconds,
        solves: ran.solves,
        files: ran.files.iter().map(|f| f.display().to_string()).collect(),
    };
    serde_json::to_string(&summary).map_err(|e| errors::solve(e.to_string()))
}
