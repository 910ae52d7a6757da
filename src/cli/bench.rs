//! `stride bench`: every problem of a suite solved by every variant, checked, summarised and
//! profiled (`stride::bench`); `--compare OLD NEW` for two earlier runs.

use super::{CliError, say, worker_threads};
use crate::bench::report::{Context, changes, write_all};
use crate::bench::{BenchOptions, RunRecord, Suite, Variant, run_benchmark};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Arguments of `stride bench`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The problems: hs, scalable, gait, or nl:DIR (every .nl file in DIR).
    #[arg(long, required_unless_present = "compare")]
    suite: Option<String>,
    /// Variants, comma-separated: presets (ipm, ipm-lbfgs, ipm-adaptive, ipm-dense,
    /// ipm-fd-forward, ipm-fd-central, ipm-single, sqp, sqp-bfgs, sqp-lbfgs, sqp-fd-central,
    /// sqp-single).
    #[arg(long, value_delimiter = ',', default_value = "ipm,sqp")]
    variants: Vec<String>,
    /// A further variant `name:key=value,key=value` with IPOPT's option names and
    /// `derivatives=exact|forward|central`, `transcription=single|multiple` (repeatable).
    #[arg(long)]
    variant: Vec<String>,
    /// Only the problems with these names (comma-separated).
    #[arg(long, value_delimiter = ',')]
    only: Option<Vec<String>>,
    /// Solves per run; the wall time is their median.
    #[arg(long, default_value_t = 1)]
    repeat: usize,
    /// Wall-time limit of each solve, seconds.
    #[arg(long, default_value_t = 60.0)]
    time_limit: f64,
    /// Worker threads (default: one per core).
    #[arg(long)]
    threads: Option<usize>,
    /// Output folder.
    #[arg(long, default_value = "bench-results")]
    out: PathBuf,
    /// Replace the results already in the output folder.
    #[arg(long)]
    overwrite: bool,
    /// Compare two earlier runs: OLD/runs.json NEW/runs.json.
    #[arg(long, num_args = 2, value_names = ["OLD", "NEW"])]
    compare: Option<Vec<PathBuf>>,
}

fn invalid(arg: &'static str) -> impl Fn(String) -> CliError {
    move |message| CliError::Invalid { arg, message }
}

/// Runs `stride bench`.
pub fn run(args: &Args) -> Result<ExitCode, CliError> {
    let command = std::iter::once("stride".to_string())
        .chain(std::env::args().skip(1))
        .collect::<Vec<_>>()
        .join(" ");
    check_out(&args.out, args.overwrite)?;
    if let Some(paths) = &args.compare {
        return compare(&paths[0], &paths[1], &args.out, &command);
    }
    if args.repeat == 0 {
        return Err(invalid("--repeat")("must be at least 1".into()));
    }
    if args.time_limit.is_nan() || args.time_limit <= 0.0 {
        return Err(invalid("--time-limit")(format!(
            "{:e} is not a positive number of seconds",
            args.time_limit
        )));
    }
    let threads = worker_threads(args.threads)?;
    let mut variants = Vec::new();
    for spec in args.variants.iter().chain(&args.variant) {
        let v = Variant::parse(spec).map_err(invalid("--variants"))?;
        if variants.iter().any(|w: &Variant| w.name == v.name) {
            return Err(invalid("--variants")(format!(
                "the name '{}' is used twice",
                v.name
            )));
        }
        variants.push(v);
    }
    let suite_name = args.suite.as_deref().unwrap_or_default();
    let mut suite = Suite::named(suite_name).map_err(invalid("--suite"))?;
    if let Some(only) = &args.only {
        for name in only {
            if !suite.problems.iter().any(|p| p.name() == *name) {
                return Err(invalid("--only")(format!(
                    "suite '{suite_name}' has no problem '{name}'"
                )));
            }
        }
        suite.problems.retain(|p| only.contains(&p.name()));
    }
    let options = BenchOptions {
        repeat: args.repeat,
        time_limit: args.time_limit,
        threads,
    };
    let total = (suite.problems.len() * variants.len()) as u64;
    let bar = std::io::stderr().is_terminal().then(|| {
        let bar = ProgressBar::new(total);
        if let Ok(style) =
            ProgressStyle::with_template("{bar:40} {pos}/{len} runs {msg} [{elapsed}]")
        {
            bar.set_style(style);
        }
        bar
    });
    let progress = |r: &RunRecord| {
        if let Some(bar) = &bar {
            bar.set_message(format!("{} {}", r.problem, r.variant));
            bar.inc(1);
        }
    };
    let records =
        run_benchmark(&suite, &variants, &options, &progress).map_err(CliError::Failed)?;
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    let definitions: Vec<(String, String)> = variants
        .iter()
        .map(|v| (v.name.clone(), v.describe()))
        .collect();
    let context = Context {
        command: &command,
        suite: suite_name,
        variants: &definitions,
        time_limit: args.time_limit,
        preface: "",
    };
    write_all(&args.out, &records, &context).map_err(CliError::Failed)?;
    print_counts(&records, &variants, &args.out)?;
    Ok(ExitCode::SUCCESS)
}

/// The output folder must be writable, and its results are not replaced without
/// `--overwrite`; both are checked before any work.
fn check_out(out: &Path, overwrite: bool) -> Result<(), CliError> {
    let bad = invalid("--out");
    std::fs::create_dir_all(out)
        .map_err(|e| bad(format!("cannot create {}: {e}", out.display())))?;
    if out.join("runs.json").exists() && !overwrite {
        return Err(bad(format!(
            "{} already holds results (runs.json); pass --overwrite to replace them",
            out.display()
        )));
    }
    let probe = out.join(".stride-bench-write-test");
    std::fs::write(&probe, b"")
        .map_err(|e| bad(format!("{} is not writable: {e}", out.display())))?;
    let _ = std::fs::remove_file(probe);
    Ok(())
}

fn read_runs(path: &Path) -> Result<Vec<RunRecord>, CliError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| invalid("--compare")(format!("cannot read {}: {e}", path.display())))?;
    serde_json::from_str(&text).map_err(|e| {
        invalid("--compare")(format!(
            "{} is not a runs.json of stride bench: {e}",
            path.display()
        ))
    })
}

fn compare(old: &Path, new: &Path, out: &Path, command: &str) -> Result<ExitCode, CliError> {
    let (before, after) = (read_runs(old)?, read_runs(new)?);
    let label = |records: &[RunRecord], tag: &str| -> Vec<RunRecord> {
        records
            .iter()
            .map(|r| RunRecord {
                variant: format!("{tag}:{}", r.variant),
                ..r.clone()
            })
            .collect()
    };
    let mut merged = label(&before, "old");
    merged.extend(label(&after, "new"));
    let definitions: Vec<(String, String)> = vec![
        ("old:*".into(), old.display().to_string()),
        ("new:*".into(), new.display().to_string()),
    ];
    let head = changes(&before, &after) + "\n";
    let context = Context {
        command,
        suite: "comparison",
        variants: &definitions,
        time_limit: f64::NAN,
        preface: &head,
    };
    write_all(out, &merged, &context).map_err(CliError::Failed)?;
    say!("{head}files in {}", out.display())?;
    Ok(ExitCode::SUCCESS)
}

fn print_counts(records: &[RunRecord], variants: &[Variant], out: &Path) -> Result<(), CliError> {
    for v in variants {
        let runs: Vec<&RunRecord> = records.iter().filter(|r| r.variant == v.name).collect();
        let solved = runs.iter().filter(|r| r.solved).count();
        let false_claims = runs.iter().filter(|r| r.claimed && !r.solved).count();
        say!(
            "{:<16} solved {solved:>4} of {:<4} false claims {false_claims}",
            v.name,
            runs.len()
        )?;
    }
    say!("files in {}", out.display())
}
