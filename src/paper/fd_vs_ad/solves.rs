//! What the derivatives do to a solve: the paper's NLPs solved from every start of the
//! multi-start by the IPM and the SQP with exact derivatives and the exact Hessian, exact
//! derivatives and a quasi-Newton Hessian, and forward or central differences with a
//! quasi-Newton Hessian — through `stride bench`'s runner, so every claim of success is
//! checked from the returned point with the problem's exact derivatives
//! ([`crate::bench::check`]).

use super::GaitCase;
use crate::bench::suite::{Suite, gait_problem};
use crate::bench::{BenchOptions, RunRecord, Variant, run_benchmark};
use crate::gait::GaitError;
use serde::Serialize;

/// The variant every optimum is compared against: the IPM with AD and the exact Hessian.
pub const REFERENCE_VARIANT: &str = "ipm";

/// The study's variants: presets of `stride bench` and one of its own (the SQP with forward
/// differences and BFGS).
pub const VARIANTS: &[&str] = &[
    "ipm",
    "ipm-lbfgs",
    "ipm-fd-forward",
    "ipm-fd-central",
    "sqp",
    "sqp-bfgs",
    "sqp-fd-forward:algorithm=sqp,derivatives=forward,hessian_approximation=bfgs",
    "sqp-fd-central",
];

/// A set of cases solved from `starts` starts by `variants` (specs of [`Variant::parse`]).
#[derive(Debug, Clone, Serialize)]
pub struct SolveBlock {
    /// The problems.
    pub cases: Vec<GaitCase>,
    /// Start guesses 0, …, starts − 1.
    pub starts: usize,
    /// The variants; the first must be [`REFERENCE_VARIANT`].
    pub variants: Vec<String>,
}

/// One solve of the study.
#[derive(Debug, Clone, Serialize)]
pub struct SolveRow {
    /// The problem.
    pub case: GaitCase,
    /// The start guess.
    pub start: usize,
    /// The variant's name.
    pub variant: String,
    /// The variant's options.
    pub definition: String,
    /// The solver's status.
    pub status: String,
    /// Claimed success.
    pub claimed: bool,
    /// Claimed and passed the KKT check.
    pub solved: bool,
    /// Iterations.
    pub iterations: usize,
    /// The checked KKT error: the largest of primal and dual infeasibility and
    /// complementarity (`stride bench`'s check).
    pub kkt_error: f64,
    /// Objective at the returned point.
    pub objective: f64,
    /// (objective − AD optimum) / |AD optimum|, against [`REFERENCE_VARIANT`] from the same
    /// start when it solved (NaN otherwise).
    pub optimum_gap: f64,
    /// Wall time, seconds.
    pub seconds: f64,
    /// Calls of the problem's f, ∇f, c, J and ∇²L (an FD gradient counts its values).
    pub evaluations: usize,
}

/// Runs every block; returns the rows and the bench records (for the profiles).
pub fn run(
    blocks: &[SolveBlock],
    options: &BenchOptions,
    progress: &(dyn Fn(&RunRecord) + Sync),
) -> Result<(Vec<SolveRow>, Vec<RunRecord>), GaitError> {
    let mut rows = Vec::new();
    let mut records = Vec::new();
    for block in blocks {
        for transcription in [
            crate::gait::Transcription::Single,
            crate::gait::Transcription::Multiple,
        ] {
            let cases: Vec<GaitCase> = block
                .cases
                .iter()
                .filter(|c| c.transcription == transcription)
                .copied()
                .collect();
            if cases.is_empty() {
                continue;
            }
            let mut problems = Vec::new();
            let mut keys = Vec::new();
            for case in &cases {
                for start in 0..block.starts {
                    let name = format!("{}-s{start}", case.name());
                    problems.push(gait_problem(name, case.problem()?, start));
                    keys.push((*case, start));
                }
            }
            let suite = Suite {
                name: "fd-vs-ad".into(),
                problems,
            };
            let variants = block
                .variants
                .iter()
                .map(|spec| {
                    let mut v = Variant::parse(spec).map_err(GaitError::Invalid)?;
                    v.transcription = transcription;
                    Ok(v)
                })
                .collect::<Result<Vec<_>, GaitError>>()?;
            let block_records =
                run_benchmark(&suite, &variants, options, progress).map_err(GaitError::Invalid)?;
            rows.extend(to_rows(&block_records, &keys, &variants));
            records.extend(block_records);
        }
    }
    Ok((rows, records))
}

/// The records (problem-major, as the runner returns them) as rows with their optimum gaps.
fn to_rows(
    records: &[RunRecord],
    keys: &[(GaitCase, usize)],
    variants: &[Variant],
) -> Vec<SolveRow> {
    records
        .chunks(variants.len())
        .zip(keys)
        .flat_map(|(runs, &(case, start))| {
            let reference = runs
                .iter()
                .find(|r| r.variant == REFERENCE_VARIANT && r.solved)
                .map(|r| r.objective);
            runs.iter().zip(variants).map(move |(r, v)| SolveRow {
                case,
                start,
                variant: r.variant.clone(),
                definition: v.describe(),
                status: r.status.clone(),
                claimed: r.claimed,
                solved: r.solved,
                iterations: r.iterations,
                kkt_error: r
                    .primal_infeasibility
                    .max(r.dual_infeasibility)
                    .max(r.complementarity),
                objective: r.objective,
                optimum_gap: reference.map_or(f64::NAN, |f| (r.objective - f) / f.abs()),
                seconds: r.seconds,
                evaluations: r.evaluations.total(),
            })
        })
        .collect()
}
