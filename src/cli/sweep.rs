//! `stride sweep`: a design study over any product of legs, r, V, D and costs, as JSON lines;
//! resumable, shardable, and `--merge` to combine shards.

use super::solve::{sensitivity_parameters, settings_from};
use super::{CliError, worker_threads};
use crate::gait::{CostKind, GaitOptions, LegKind, StepParameter, Transcription};
use crate::solve::AlgorithmKind;
use crate::sweep::{
    Outcome, Prefer, Progress, ResultsFile, Resume, Shard, SweepPlan, SweepSpec, merge, parse_grid,
    run_sweep,
};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `stride sweep`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Results file (JSON lines, one case per line). A sweep appends to it and skips the cases
    /// it already holds; `--merge` creates it.
    #[arg(long)]
    out: PathBuf,
    /// Leg geometries, comma-separated (serial, parallel, parallel-as-printed, symmetric).
    #[arg(long, default_value = "serial")]
    legs: String,
    /// Leg ratios r: a list `1,2,4`, whose items may be ranges `start:stop:step`.
    #[arg(long, default_value = "2")]
    ratios: String,
    /// Speeds V: a list or a range (e.g. `0.3:1.0:0.1`).
    #[arg(long, default_value = "0.7")]
    speeds: String,
    /// Step lengths D: a list or a range.
    #[arg(long, default_value = "0.5")]
    steps: String,
    /// Costs, comma-separated (mcot, mcot-leg, tcot).
    #[arg(long, default_value = "tcot")]
    costs: String,
    /// Force intervals N.
    #[arg(long, default_value_t = 40)]
    nodes: usize,
    /// Minimum leg length L_min.
    #[arg(long, default_value_t = 0.8)]
    lmin: f64,
    /// Transcription: single or multiple shooting.
    #[arg(long, default_value = "multiple")]
    transcription: String,
    /// Initial guesses per case; the best optimum is kept.
    #[arg(long, default_value_t = 4)]
    starts: usize,
    /// An interior-point option, e.g. `--option mu_strategy=adaptive` (repeatable).
    #[arg(long = "option", value_name = "NAME=VALUE")]
    options: Vec<String>,
    /// Also record the derivatives of each optimal cost in these step parameters,
    /// comma-separated: ratio, speed, step (as `stride solve --sensitivity`; a "sensitivity" field
    /// per line).
    #[arg(long, value_name = "PARAMETERS")]
    sensitivity: Option<String>,
    /// Run only shard K of N (1-based): the cases whose index is K−1 modulo N.
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,
    /// Worker threads (default: one per core).
    #[arg(long)]
    threads: Option<usize>,
    /// Solve again the cases the results hold as failures (an error, or no converged start).
    #[arg(long)]
    retry_failed: bool,
    /// Solve again the cases the results hold with other `--starts` or `--option` values
    /// (without it they are an error); the new lines supersede the old ones.
    #[arg(long)]
    resolve_changed: bool,
    /// Merge the result files given as arguments into `--out` instead of solving.
    #[arg(long)]
    merge: bool,
    /// With `--merge`: which input wins when inputs hold different results for a case
    /// (`first` or `last` in argument order); without it such conflicts are an error listing them.
    #[arg(long, value_name = "first|last")]
    prefer: Option<String>,
    /// The files to merge (with `--merge`).
    inputs: Vec<PathBuf>,
}

fn invalid(arg: &'static str) -> impl Fn(String) -> CliError {
    move |message| CliError::Invalid { arg, message }
}

fn list<T: std::str::FromStr>(arg: &'static str, text: &str) -> Result<Vec<T>, CliError>
where
    T::Err: std::fmt::Display,
{
    text.split(',')
        .map(|t| {
            t.trim()
                .parse::<T>()
                .map_err(|e| invalid(arg)(e.to_string()))
        })
        .collect()
}

fn spec(args: &Args) -> Result<SweepSpec, CliError> {
    Ok(SweepSpec {
        legs: list::<LegKind>("--legs", &args.legs)?,
        ratios: parse_grid(&args.ratios).map_err(invalid("--ratios"))?,
        speeds: parse_grid(&args.speeds).map_err(invalid("--speeds"))?,
        steps: parse_grid(&args.steps).map_err(invalid("--steps"))?,
        costs: list::<CostKind>("--costs", &args.costs)?,
        nodes: args.nodes,
        lmin: args.lmin,
    })
}

/// The settings recorded with each line: those that change a result beyond its case key
/// (and the sensitivities asked for, when there are any, so that a results file without them
/// is not taken for one with them).
fn sweep_settings(args: &Args, sensitivity: &[StepParameter]) -> serde_json::Value {
    let mut options: Vec<String> = args
        .options
        .iter()
        .map(|o| o.split_whitespace().collect::<String>())
        .collect();
    options.sort();
    let mut settings = serde_json::json!({ "starts": args.starts, "options": options });
    if !sensitivity.is_empty() {
        let names: Vec<&str> = sensitivity.iter().map(|p| p.name()).collect();
        settings["sensitivity"] = names.into();
    }
    settings
}

/// Runs `stride sweep`: exit 0 when every case of the shard converged, 1 when some failed
/// (solved now or held as failures).
pub fn run(args: &Args) -> Result<ExitCode, CliError> {
    if args.merge {
        return run_merge(args);
    }
    if !args.inputs.is_empty() {
        return Err(invalid("FILES")(
            "input files are only read with --merge".into(),
        ));
    }
    if args.prefer.is_some() {
        return Err(invalid("--prefer")("only used with --merge".into()));
    }
    let cases = spec(args)?
        .cases()
        .map_err(|e| CliError::Failed(e.to_string()))?;
    let shard = match &args.shard {
        Some(text) => text.parse::<Shard>().map_err(invalid("--shard"))?,
        None => Shard::ALL,
    };
    if args.starts == 0 {
        return Err(invalid("--starts")("must be at least 1".into()));
    }
    let transcription: Transcription = args
        .transcription
        .parse()
        .map_err(invalid("--transcription"))?;
    let options = GaitOptions {
        transcription,
        starts: args.starts,
        settings: settings_from(&args.options, 0, AlgorithmKind::Ipm)?,
        ..GaitOptions::default()
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(worker_threads(args.threads)?)
        .build()
        .map_err(|e| CliError::Failed(e.to_string()))?;
    let (mut file, cut) =
        ResultsFile::open(&args.out).map_err(|e| CliError::Failed(e.to_string()))?;
    if let Some(bytes) = cut {
        let _ = writeln!(
            std::io::stderr(),
            "stride sweep: removed a cut-off last line ({bytes} bytes) of {} left by an interrupted run",
            args.out.display()
        );
    }
    let sensitivity = sensitivity_parameters(args.sensitivity.as_deref())?;
    let plan = SweepPlan {
        cases: &cases,
        options: &options,
        settings: sweep_settings(args, &sensitivity),
        resume: Resume {
            retry_failed: args.retry_failed,
            resolve_changed: args.resolve_changed,
        },
        shard,
        batch: 2 * pool.current_num_threads(),
        sensitivity: &sensitivity,
    };
    let summary = pool
        .install(|| run_sweep(&plan, &mut file, &mut report))
        .map_err(|e| CliError::Failed(e.to_string()))?;
    let _ = writeln!(
        std::io::stderr(),
        "stride sweep: {} of {} cases in this shard; {} solved now ({} failed), {} were already in {} ({} of them failed){}",
        summary.in_shard,
        summary.total,
        summary.solved,
        summary.failed,
        summary.skipped,
        args.out.display(),
        summary.skipped_failed,
        if summary.skipped_failed > 0 && !args.retry_failed {
            "; --retry-failed solves those again"
        } else {
            ""
        }
    );
    if summary.interrupted {
        return Ok(super::interrupt::report(&format!(
            "the {} cases written are kept; the same command resumes the sweep",
            summary.solved
        )));
    }
    Ok(if summary.failures() == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// One progress line per case on stderr; a progress stream that cannot be written never
/// stops the sweep.
fn report(p: &Progress<'_>) {
    let c = &p.case.problem;
    let what = format!(
        "{} r = {} V = {} D = {} {}",
        c.leg_kind().name(),
        c.biped.leg.ratio(),
        c.speed,
        c.step,
        c.biped.cost.name()
    );
    let mut err = std::io::stderr();
    let _ = match p.outcome {
        Outcome::Held(held) if held.failed => writeln!(
            err,
            "[{}/{}] {what}: already in the results, failed ({})",
            p.done,
            p.of,
            held.outcome()
        ),
        Outcome::Held(_) => writeln!(err, "[{}/{}] {what}: already in the results", p.done, p.of),
        Outcome::Solved(r) => writeln!(
            err,
            "[{}/{}] {what}: cost {:.6e}, {:?}, {} iterations, {:.2} s",
            p.done, p.of, r.cost, r.status, r.iterations, r.solve_seconds
        ),
        Outcome::Error(message) => {
            writeln!(err, "[{}/{}] {what}: failed: {message}", p.done, p.of)
        }
    };
}

fn run_merge(args: &Args) -> Result<ExitCode, CliError> {
    if args.inputs.is_empty() {
        return Err(invalid("--merge")("give the result files to merge".into()));
    }
    let prefer = match args.prefer.as_deref() {
        None => Prefer::Neither,
        Some("first") => Prefer::First,
        Some("last") => Prefer::Last,
        Some(other) => {
            return Err(invalid("--prefer")(format!(
                "'{other}' is not first or last"
            )));
        }
    };
    let summary =
        merge(&args.inputs, &args.out, prefer).map_err(|e| CliError::Failed(e.to_string()))?;
    let _ = writeln!(
        std::io::stderr(),
        "stride sweep --merge: {} cases from {} files into {} ({} duplicate lines dropped, {} conflicts resolved by --prefer)",
        summary.cases,
        args.inputs.len(),
        args.out.display(),
        summary.duplicates,
        summary.conflicts
    );
    Ok(ExitCode::SUCCESS)
}
