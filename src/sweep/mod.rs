//! Design studies beyond the paper's grid (`stride sweep`): every combination of legs, ratios,
//! speeds, steps and costs, each case solved by the multi-start of [`crate::gait::solve_gait`]
//! and written as one JSON line with the fields of `stride solve --json`.
//!
//! A sweep is resumable: cases already in the output file with the same settings are skipped
//! (failed ones too, unless `--retry-failed`), a case that cannot be solved is recorded as a
//! failure line and the sweep goes on, and a line cut off by an interrupted run is removed
//! before appending. The output is locked while a sweep writes it. `Shard` k/n runs the cases
//! whose index is k − 1 modulo n, so a scheduler (Slurm job arrays, GNU parallel) can spread a
//! study over machines; [`merge`] combines the shards' files. Cases run in parallel on the
//! current rayon pool, in batches whose lines are written in case order, so a file's content
//! does not depend on the thread count (apart from the `solve_seconds` timings).

mod grid;
mod results;

pub use grid::{Case, Shard, SweepSpec, parse_grid};
pub use results::{CaseKey, MergeSummary, Prefer, Recorded, ResultsError, ResultsFile, merge};

use crate::gait::{
    CostSensitivity, GaitOptions, GaitResult, StepParameter, cost_sensitivity, solve_gait,
};
use rayon::prelude::*;
use serde_json::Value;

/// A sweep stopped before its end, or could not start.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// The results file.
    #[error(transparent)]
    Results(#[from] ResultsError),
    /// The output holds cases solved with other settings.
    #[error("{0}")]
    ChangedSettings(String),
}

/// How a sweep treats the cases its output already holds.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Resume {
    /// Solve again the cases whose last line is a failure.
    pub retry_failed: bool,
    /// Solve again the cases held with other settings (without it they are an error).
    pub resolve_changed: bool,
}

/// What a sweep solves and how: the cases of the product (from [`SweepSpec::cases`]), the
/// options of each solve, the settings recorded with each line (`sweep_settings`: what
/// changes a result beyond the case key), and how held cases are treated.
pub struct SweepPlan<'a> {
    /// The cases of the whole product.
    pub cases: &'a [Case],
    /// The options of each case's solve.
    pub options: &'a GaitOptions,
    /// The settings recorded with each line and compared on resume.
    pub settings: Value,
    /// Which cases of this shard are solved again.
    pub resume: Resume,
    /// The cases this run owns.
    pub shard: Shard,
    /// Cases solved at a time on the current rayon pool.
    pub batch: usize,
    /// The step parameters whose sensitivity each solved case records (`"sensitivity"`, as
    /// `stride solve --json`; a sensitivity that cannot be computed as `"sensitivity_error"`).
    pub sensitivity: &'a [StepParameter],
}

/// A solved case: its result and, if asked, its optimal cost's sensitivity.
struct Solved {
    result: GaitResult,
    sensitivity: Option<Result<CostSensitivity, String>>,
}

/// How the cases of one run went.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SweepSummary {
    /// Cases in the whole product.
    pub total: usize,
    /// Cases of this shard.
    pub in_shard: usize,
    /// Cases of this shard found in the output already (and not solved again).
    pub skipped: usize,
    /// Of those, cases whose line records a failure.
    pub skipped_failed: usize,
    /// Cases solved now.
    pub solved: usize,
    /// Of those, cases that failed: an error, or a best start that did not converge (their
    /// lines are written too).
    pub failed: usize,
    /// A stop was requested ([`crate::solve::interrupt`]): the batch then running was
    /// dropped, and the cases after it were not started.
    pub interrupted: bool,
}

impl SweepSummary {
    /// Cases of this shard whose line now records a failure.
    pub fn failures(&self) -> usize {
        self.failed + self.skipped_failed
    }
}

/// How one case went.
pub enum Outcome<'a> {
    /// The output holds it already.
    Held(&'a Recorded),
    /// Solved now.
    Solved(&'a GaitResult),
    /// It could not be set up or solved: the message is recorded in its failure line.
    Error(&'a str),
}

/// What the runner reports after each case.
pub struct Progress<'a> {
    /// Cases finished in this run (solved or skipped).
    pub done: usize,
    /// Cases of the shard.
    pub of: usize,
    /// The case.
    pub case: &'a Case,
    /// How it went.
    pub outcome: Outcome<'a>,
}

/// Solves the cases of the plan's shard that `out` does not hold yet (or holds as failures,
/// with `retry_failed`), appending one line per case: the result, or a failure record when
/// the case cannot be solved — the sweep carries on with the other cases. Cases held with
/// other settings are an error before any work, unless `resolve_changed`. `progress` is
/// called after every case in case order.
pub fn run_sweep(
    plan: &SweepPlan<'_>,
    out: &mut ResultsFile,
    progress: &mut dyn FnMut(&Progress<'_>),
) -> Result<SweepSummary, SweepError> {
    let mine: Vec<&Case> = plan
        .cases
        .iter()
        .filter(|c| plan.shard.contains(c.index))
        .collect();
    let mut summary = SweepSummary {
        total: plan.cases.len(),
        in_shard: mine.len(),
        ..SweepSummary::default()
    };
    let key = |c: &Case| CaseKey::of(&c.problem, plan.options.transcription);
    check_settings(&mine, &key, plan, out)?;
    // A case repeated in the lists (e.g. `--speeds 0.5,0.5`) is solved once.
    let mut seen = std::collections::HashSet::new();
    let mut pending = Vec::new();
    for case in mine {
        if !seen.insert(key(case)) {
            continue;
        }
        match out.recorded(&key(case)) {
            Some(held) if !needs_solve(held, plan) => {
                summary.skipped += 1;
                summary.skipped_failed += usize::from(held.failed);
                progress(&Progress {
                    done: summary.skipped,
                    of: summary.in_shard,
                    case,
                    outcome: Outcome::Held(held),
                });
            }
            _ => pending.push(case),
        }
    }
    for chunk in pending.chunks(plan.batch.max(1)) {
        let results: Vec<Result<Solved, String>> = chunk
            .par_iter()
            .map(|case| solve_case(case, plan))
            .collect();
        if crate::solve::interrupt::stop_requested() {
            // Solves of this batch may have been cut short: none of its lines is written.
            summary.interrupted = true;
            break;
        }
        for (case, result) in chunk.iter().zip(results) {
            let line = result_line(&key(case), &result, plan);
            out.append(key(case), &line)?;
            summary.solved += 1;
            let succeeded = |s: &Solved| s.result.status.is_success();
            summary.failed += usize::from(!result.as_ref().is_ok_and(succeeded));
            let outcome = match &result {
                Ok(s) => Outcome::Solved(&s.result),
                Err(message) => Outcome::Error(message),
            };
            progress(&Progress {
                done: summary.skipped + summary.solved,
                of: summary.in_shard,
                case,
                outcome,
            });
        }
    }
    Ok(summary)
}

/// Solves one case, and its sensitivity if the plan asks for one and the solve succeeded.
fn solve_case(case: &Case, plan: &SweepPlan<'_>) -> Result<Solved, String> {
    let result =
        solve_gait(&case.problem, plan.options, &mut std::io::sink()).map_err(|e| e.to_string())?;
    let sensitivity = (!plan.sensitivity.is_empty() && result.status.is_success()).then(|| {
        cost_sensitivity(&case.problem, plan.options, &result, plan.sensitivity)
            .map_err(|e| e.to_string())
    });
    Ok(Solved {
        result,
        sensitivity,
    })
}

/// Whether a held case is solved again.
fn needs_solve(held: &Recorded, plan: &SweepPlan<'_>) -> bool {
    (held.failed && plan.resume.retry_failed) || held.settings != plan.settings
}

/// Cases of this shard that the output holds with other settings are an error, naming how
/// many and the first few, unless the plan solves them again.
fn check_settings(
    mine: &[&Case],
    key: &dyn Fn(&Case) -> CaseKey,
    plan: &SweepPlan<'_>,
    out: &ResultsFile,
) -> Result<(), SweepError> {
    if plan.resume.resolve_changed {
        return Ok(());
    }
    let mut seen = std::collections::HashSet::new();
    let changed: Vec<String> = mine
        .iter()
        .filter(|c| seen.insert(key(c)))
        .filter_map(|c| {
            let held = out.recorded(&key(c))?;
            (held.settings != plan.settings)
                .then(|| format!("  {}: solved with {}", key(c).describe(), held.settings))
        })
        .collect();
    if changed.is_empty() {
        return Ok(());
    }
    let shown = changed.len().min(5);
    Err(SweepError::ChangedSettings(format!(
        "{} holds {} of these cases solved with other settings than this run's {}; pass --resolve-changed to solve them again with these (their old lines stay, superseded), or give another --out:\n{}{}",
        out.path().display(),
        changed.len(),
        plan.settings,
        changed[..shown].join("\n"),
        if changed.len() > shown { "\n  ..." } else { "" }
    )))
}

/// The line of a solved case (its result) or of a case that could not be solved (the key
/// fields and the error), each with the run's settings.
fn result_line(key: &CaseKey, result: &Result<Solved, String>, plan: &SweepPlan<'_>) -> String {
    let mut fields = match result {
        Ok(s) => match serde_json::to_value(&s.result) {
            Ok(Value::Object(mut m)) => {
                match &s.sensitivity {
                    Some(Ok(d)) => m.insert("sensitivity".into(), d.to_json(plan.sensitivity)),
                    Some(Err(e)) => m.insert("sensitivity_error".into(), e.clone().into()),
                    None => None,
                };
                m
            }
            other => {
                let mut m = key.fields();
                m.insert(
                    "error".into(),
                    format!("result not serialisable: {other:?}").into(),
                );
                m
            }
        },
        Err(message) => {
            let mut m = key.fields();
            m.insert("error".into(), message.clone().into());
            m
        }
    };
    fields.insert("sweep_settings".into(), plan.settings.clone());
    Value::Object(fields).to_string()
}
