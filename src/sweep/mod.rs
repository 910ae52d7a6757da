//! Design studies beyond the paper's grid (`stride sweep`): every combination of legs, ratios,
//! speeds, steps and costs, each case solved by the multi-start of [`crate::gait::solve_gait`]
//! and written as one JSON line with the fields of `stride solve --json`.
//!
//! A sweep is resumable: cases already in the output file are skipped, and a line cut off by an
//! interrupted run is removed before appending. `Shard` k/n runs the cases whose index is
//! k − 1 modulo n, so a scheduler (Slurm job arrays, GNU parallel) can spread a study over
//! machines; [`merge`] combines the shards' files. Cases run in parallel on the current rayon
//! pool, in batches whose lines are written in case order, so a file's content does not depend
//! on the thread count (apart from the `solve_seconds` timings).

mod grid;
mod results;

pub use grid::{Case, Shard, SweepSpec, parse_grid};
pub use results::{CaseKey, MergeSummary, ResultsError, ResultsFile, merge};

use crate::gait::{GaitOptions, GaitResult, solve_gait};
use rayon::prelude::*;

/// A sweep stopped before its end.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// The results file.
    #[error(transparent)]
    Results(#[from] ResultsError),
    /// A case could not be set up or solved.
    #[error("{0}")]
    Case(String),
}

/// How the cases of one run went.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SweepSummary {
    /// Cases in the whole product.
    pub total: usize,
    /// Cases of this shard.
    pub in_shard: usize,
    /// Cases of this shard found in the output already.
    pub skipped: usize,
    /// Cases solved now.
    pub solved: usize,
    /// Of those, cases whose best start did not converge (their lines are written too).
    pub failed: usize,
}

/// What the runner reports after each case.
pub struct Progress<'a> {
    /// Cases finished in this run (solved or skipped).
    pub done: usize,
    /// Cases of the shard.
    pub of: usize,
    /// The case.
    pub case: &'a Case,
    /// Its result; `None` when it was skipped.
    pub result: Option<&'a GaitResult>,
}

/// Solves the cases (from [`SweepSpec::cases`]) of `shard` that `out` does not hold yet and
/// appends their lines.
/// `batch` cases are solved at a time on the current rayon pool; `progress` is called after
/// every case in case order.
pub fn run_sweep(
    cases: &[Case],
    options: &GaitOptions,
    shard: Shard,
    out: &mut ResultsFile,
    batch: usize,
    progress: &mut dyn FnMut(&Progress<'_>),
) -> Result<SweepSummary, SweepError> {
    let mine: Vec<&Case> = cases.iter().filter(|c| shard.contains(c.index)).collect();
    let mut summary = SweepSummary {
        total: cases.len(),
        in_shard: mine.len(),
        ..SweepSummary::default()
    };
    let key = |c: &Case| CaseKey::of(&c.problem, options.transcription);
    // A case repeated in the lists (e.g. `--speeds 0.5,0.5`) is solved once.
    let mut seen = std::collections::HashSet::new();
    let (done, pending): (Vec<&Case>, Vec<&Case>) = mine
        .into_iter()
        .partition(|c| out.contains(&key(c)) || !seen.insert(key(c)));
    for case in done {
        summary.skipped += 1;
        progress(&Progress {
            done: summary.skipped,
            of: summary.in_shard,
            case,
            result: None,
        });
    }
    for chunk in pending.chunks(batch.max(1)) {
        let results: Vec<Result<GaitResult, String>> = chunk
            .par_iter()
            .map(|case| {
                solve_gait(&case.problem, options, &mut std::io::sink())
                    .map_err(|e| format!("case {}: {e}", case.index))
            })
            .collect();
        for (case, result) in chunk.iter().zip(results) {
            let result = result.map_err(SweepError::Case)?;
            let line = serde_json::to_string(&result)
                .map_err(|e| SweepError::Case(format!("case {}: {e}", case.index)))?;
            out.append(key(case), &line)?;
            summary.solved += 1;
            if !result.status.is_success() {
                summary.failed += 1;
            }
            progress(&Progress {
                done: summary.skipped + summary.solved,
                of: summary.in_shard,
                case,
                result: Some(&result),
            });
        }
    }
    Ok(summary)
}
