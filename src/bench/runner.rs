//! Runs every (problem, variant) pair of a benchmark: in parallel over the pairs on a pool of
//! `threads`, each run with its own wall-time limit, and a panic or an error in one run
//! recorded as that run's result. The records come back in (problem, variant) order whatever
//! the thread count, and every field but the wall time is the same for any `threads` (and for
//! any other set of runs beside it, which is what lets [`super::shard`] split a benchmark).
//!
//! A run is solved when its claim passes the KKT check and, where the problem publishes its
//! optimal value, agrees with it ([`super::check::agrees_with_published`]).

use super::check::{Checked, Published, agrees_with_published, check_claim};
use super::fd::FiniteDifferenceNlp;
use super::record::RunRecord;
use super::stats::median;
use super::suite::{BenchProblem, Suite};
use super::variant::{Derivatives, Variant};
use crate::ad::fd::Scheme;
use crate::algorithms::solve;
use crate::solve::{Counted, EvalCounts, Solution, SolveReport};
use rayon::prelude::*;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::time::Instant;

/// How to run a benchmark.
#[derive(Debug, Clone)]
pub struct BenchOptions {
    /// Solves per run; the wall time is their median (default 1).
    pub repeat: usize,
    /// Wall-time limit of one solve in seconds (`max_wall_time`; default 60).
    pub time_limit: f64,
    /// Worker threads (0: one per core).
    pub threads: usize,
}

impl Default for BenchOptions {
    fn default() -> Self {
        Self {
            repeat: 1,
            time_limit: 60.0,
            threads: 0,
        }
    }
}

/// Solves every problem of `suite` with every variant; `progress` is called after each run.
pub fn run_benchmark(
    suite: &Suite,
    variants: &[Variant],
    options: &BenchOptions,
    progress: &(dyn Fn(&RunRecord) + Sync),
) -> Result<Vec<RunRecord>, String> {
    let pairs: Vec<(&dyn BenchProblem, &Variant)> = suite
        .problems
        .iter()
        .flat_map(|p| variants.iter().map(move |v| (p.as_ref(), v)))
        .collect();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.threads)
        .build()
        .map_err(|e| e.to_string())?;
    Ok(pool.install(|| {
        pairs
            .par_iter()
            .map(|&(problem, variant)| {
                let record = run_one(problem, variant, options);
                progress(&record);
                record
            })
            .collect()
    }))
}

/// One (problem, variant) run, repeated `options.repeat` times.
pub fn run_one(problem: &dyn BenchProblem, variant: &Variant, options: &BenchOptions) -> RunRecord {
    let mut record = RunRecord {
        problem: problem.name(),
        variant: variant.name.clone(),
        n: 0,
        m: 0,
        status: "error".into(),
        claimed: false,
        solved: false,
        iterations: 0,
        evaluations: EvalCounts::default(),
        seconds: f64::NAN,
        objective: f64::NAN,
        published: problem.published().map(str::to_string),
        primal_infeasibility: f64::NAN,
        dual_infeasibility: f64::NAN,
        complementarity: f64::NAN,
        note: String::new(),
    };
    let mut times = Vec::new();
    for k in 0..options.repeat.max(1) {
        match catch_unwind(AssertUnwindSafe(|| attempt(problem, variant, options))) {
            Ok(Ok(run)) => {
                times.push(run.seconds);
                if k == 0 {
                    fill(&mut record, &run);
                }
            }
            Ok(Err(message)) => {
                record.note = message;
                return record;
            }
            Err(payload) => {
                record.status = "panic".into();
                record.note = panic_message(payload.as_ref());
                return record;
            }
        }
    }
    record.seconds = median(&mut times);
    record
}

/// One solve's outcome.
struct Attempt {
    n: usize,
    m: usize,
    solution: Solution,
    report: SolveReport,
    counts: EvalCounts,
    seconds: f64,
    checked: Result<Checked, String>,
    /// The objective against the published value, where there is one.
    published: Option<Result<Published, String>>,
}

fn attempt(
    problem: &dyn BenchProblem,
    variant: &Variant,
    options: &BenchOptions,
) -> Result<Attempt, String> {
    let mut settings = variant.settings(&problem.base_settings())?;
    settings.print_level = 0;
    settings.max_wall_time = settings.max_wall_time.min(options.time_limit);
    let nlp = problem.nlp(variant)?;
    let counted = Counted::new(nlp.as_ref());
    let started = Instant::now();
    let outcome = match variant.derivatives {
        Derivatives::Exact => solve(&counted, &settings),
        Derivatives::Forward => solve(
            &FiniteDifferenceNlp::new(&counted, Scheme::Forward),
            &settings,
        ),
        Derivatives::Central => solve(
            &FiniteDifferenceNlp::new(&counted, Scheme::Central),
            &settings,
        ),
    };
    let seconds = started.elapsed().as_secs_f64();
    let (solution, report) = outcome.map_err(|e| e.to_string())?;
    let checked = check_claim(nlp.as_ref(), &solution);
    let published = problem
        .published()
        .map(|printed| agrees_with_published(solution.objective, printed));
    let info = nlp.info();
    Ok(Attempt {
        n: info.n(),
        m: info.m(),
        solution,
        report,
        counts: counted.counts(),
        seconds,
        checked,
        published,
    })
}

fn fill(record: &mut RunRecord, run: &Attempt) {
    let status = run.solution.status;
    record.n = run.n;
    record.m = run.m;
    record.status = serde_json::to_value(status)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_else(|| format!("{status:?}"));
    record.claimed = status.is_success();
    record.iterations = run.report.iterations;
    record.evaluations = run.counts;
    record.objective = run.solution.objective;
    match &run.checked {
        Ok(checked) => {
            record.primal_infeasibility = checked.primal;
            record.dual_infeasibility = checked.dual;
            record.complementarity = checked.complementarity;
            record.solved = record.claimed && checked.passes();
            if record.claimed && !checked.passes() {
                record.note = checked.failure();
            }
        }
        Err(e) => record.note = e.clone(),
    }
    apply_published(record, run.published.as_ref());
}

/// A claim that passed the KKT check at an objective other than the published one is not
/// solved; the note says by how much it differs.
fn apply_published(record: &mut RunRecord, published: Option<&Result<Published, String>>) {
    match (published, &record.published) {
        (Some(Ok(published)), Some(printed)) if record.claimed && !published.agrees() => {
            let note = published.failure(record.objective, printed);
            record.solved = false;
            record.note = if record.note.is_empty() {
                note
            } else {
                format!("{}; {note}", record.note)
            };
        }
        (Some(Err(e)), _) => {
            record.solved = false;
            record.note = e.clone();
        }
        _ => {}
    }
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    let text = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic without a message".into());
    format!("panicked: {text}")
}
