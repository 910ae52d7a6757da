//! Multi-start and continuation for any NLP: cold solves from several start points, and a
//! sequence of problems along a parameter, each warm-started from the previous solution.

use rayon::prelude::*;

use super::solve_controlled;
use crate::ad::{EvalResult, SparsityPattern};
use crate::nlp::{Nlp, ProblemInfo};
use crate::solve::{Settings, Solution, SolveControl, SolveError, SolveReport, WarmStart};

/// An NLP seen from another start point: a cold start there.
pub struct FromStart<'a> {
    nlp: &'a dyn Nlp,
    info: ProblemInfo,
}

impl<'a> FromStart<'a> {
    /// `nlp` starting at `start` (length n).
    pub fn new(nlp: &'a dyn Nlp, start: Vec<f64>) -> Result<Self, SolveError> {
        if start.len() != nlp.info().n() {
            return Err(SolveError::Problem(format!(
                "a start point has {} entries, '{}' has {} variables",
                start.len(),
                nlp.info().name,
                nlp.info().n()
            )));
        }
        let mut info = nlp.info().clone();
        info.start = start;
        Ok(Self { nlp, info })
    }
}

impl Nlp for FromStart<'_> {
    fn info(&self) -> &ProblemInfo {
        &self.info
    }
    fn objective(&self, x: &[f64]) -> EvalResult<f64> {
        self.nlp.objective(x)
    }
    fn gradient(&self, x: &[f64], g: &mut [f64]) -> EvalResult<()> {
        self.nlp.gradient(x, g)
    }
    fn constraints(&self, x: &[f64], c: &mut [f64]) -> EvalResult<()> {
        self.nlp.constraints(x, c)
    }
    fn jacobian_pattern(&self) -> &SparsityPattern {
        self.nlp.jacobian_pattern()
    }
    fn jacobian(&self, x: &[f64], values: &mut [f64]) -> EvalResult<()> {
        self.nlp.jacobian(x, values)
    }
    fn hessian_pattern(&self) -> &SparsityPattern {
        self.nlp.hessian_pattern()
    }
    fn hessian(&self, x: &[f64], sigma: f64, lambda: &[f64], values: &mut [f64]) -> EvalResult<()> {
        self.nlp.hessian(x, sigma, lambda, values)
    }
}

/// One solve of a multi-start or a continuation.
pub type Run = Result<(Solution, SolveReport), SolveError>;

/// The solves of [`multi_start`], in the order of the starts, and the best of them.
#[derive(Debug)]
pub struct MultiStart {
    /// One result per start.
    pub runs: Vec<Run>,
    /// The successful run with the lowest objective (the first of equals), if any succeeded.
    pub best: Option<usize>,
}

/// Solves `nlp` from every start point, in parallel over the starts (each solve on its own
/// worker; the result does not depend on the number of threads). The runs' logs are
/// discarded: each run's [`SolveReport`] holds its iteration history. A start that cannot be
/// solved (a wrong length, an evaluation error there) is an `Err` run, not the end of the
/// multi-start.
pub fn multi_start(nlp: &(dyn Nlp + Sync), starts: &[Vec<f64>], settings: &Settings) -> MultiStart {
    let runs: Vec<Run> = starts
        .par_iter()
        .map(|start| {
            let from = FromStart::new(nlp, start.clone())?;
            quiet_solve(&from, settings, None)
        })
        .collect();
    let best = best_run(&runs);
    MultiStart { runs, best }
}

/// The successful run with the lowest objective, the first of equals.
fn best_run(runs: &[Run]) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (i, run) in runs.iter().enumerate() {
        if let Ok((solution, report)) = run
            && report.status.is_success()
            && best.is_none_or(|(_, f)| solution.objective < f)
        {
            best = Some((i, solution.objective));
        }
    }
    best.map(|(i, _)| i)
}

fn quiet_solve(nlp: &dyn Nlp, settings: &Settings, warm: Option<&WarmStart>) -> Run {
    let mut sink = std::io::sink();
    let control = SolveControl {
        out: Some(&mut sink),
        warm_start: warm,
        ..SolveControl::default()
    };
    solve_controlled(nlp, settings, control)
}

/// One step of a [`continuation`].
#[derive(Debug)]
pub struct ContinuationStep {
    /// The parameter value.
    pub value: f64,
    /// Whether the solve was warm-started from the previous step's solution.
    pub warm: bool,
    /// The solve.
    pub run: Run,
}

/// Solves the problems `build(v)` for the parameter values `values` in order, each
/// warm-started (primal and dual) from the previous step's solution when that step succeeded
/// and the dimensions agree, else from the problem's own start. A failed step does not end
/// the continuation: the next step starts cold. The logs are discarded.
pub fn continuation<N: Nlp>(
    values: &[f64],
    mut build: impl FnMut(f64) -> Result<N, SolveError>,
    settings: &Settings,
) -> Vec<ContinuationStep> {
    let mut steps: Vec<ContinuationStep> = Vec::with_capacity(values.len());
    let mut previous: Option<WarmStart> = None;
    for &value in values {
        let nlp = match build(value) {
            Ok(nlp) => nlp,
            Err(e) => {
                steps.push(ContinuationStep {
                    value,
                    warm: false,
                    run: Err(e),
                });
                previous = None;
                continue;
            }
        };
        let (n, m) = (nlp.info().n(), nlp.info().m());
        let warm = previous
            .take()
            .filter(|w| w.x.len() == n && w.lambda.len() == m);
        let run = quiet_solve(&nlp, settings, warm.as_ref());
        previous = match &run {
            Ok((s, report)) if report.status.is_success() => Some(WarmStart {
                x: s.x.clone(),
                lambda: s.lambda.clone(),
                z_lower: s.z_lower.clone(),
                z_upper: s.z_upper.clone(),
                mu: None,
            }),
            _ => None,
        };
        steps.push(ContinuationStep {
            value,
            warm: warm.is_some(),
            run,
        });
    }
    steps
}
