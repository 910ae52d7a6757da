//! `stride paper`: regenerates the paper's figures, results and report.

use super::{CliError, say, worker_threads};
use crate::gait::CostKind;
use crate::paper::fd_vs_ad::{self, FdVsAdOptions, FdVsAdProgress};
use crate::paper::sensitivity::{Parameter, full_variations};
use crate::paper::study::{Case, Progress, StudyOptions, Sweep, describe};
use crate::paper::{PaperError, PaperOptions, run};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `stride paper`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A coarse study for CI: V ∈ {0.5, 0.7, 0.9}, N = 20, one sensitivity run
    /// (with --fd-vs-ad: one problem, four variants).
    #[arg(long)]
    quick: bool,
    /// Run the FD-vs-AD study instead: derivative accuracy, cost and solves with exact and
    /// finite-difference derivatives, written to OUT/fd-vs-ad.md, OUT/results/fd_vs_ad.json
    /// and OUT/figures/fd_vs_ad_*.
    #[arg(long, conflicts_with_all = ["speeds", "nodes", "starts", "transcription", "solver", "mcot_designs_at_every_speed"])]
    fd_vs_ad: bool,
    /// Output folder.
    #[arg(long, default_value = "paper")]
    out: PathBuf,
    /// Speed grid, comma-separated (default 0.3,0.4,…,1.0; must contain 0.7).
    #[arg(long, value_delimiter = ',')]
    speeds: Option<Vec<f64>>,
    /// Force intervals N (default 40; 20 with --quick).
    #[arg(long)]
    nodes: Option<usize>,
    /// Cold starts per case (default 4).
    #[arg(long)]
    starts: Option<usize>,
    /// Transcription: multiple (default) or single shooting (the paper's).
    #[arg(long)]
    transcription: Option<String>,
    /// Worker threads (default: one per core).
    #[arg(long)]
    threads: Option<usize>,
    /// NLP solver of every case: ipm (default) or sqp (the paper's solver family).
    #[arg(long)]
    solver: Option<String>,
    /// Design MCOT's link ratio r* at every speed, as TCOT's is (default: at V = 0.7 only;
    /// MCOT's designs cost about ten times TCOT's).
    #[arg(long)]
    mcot_designs_at_every_speed: bool,
}

fn options(args: &Args) -> Result<PaperOptions, CliError> {
    let mut study = if args.quick {
        StudyOptions::quick()
    } else {
        StudyOptions::default()
    };
    if let Some(v) = &args.speeds {
        study.speeds = v.clone();
    }
    if let Some(n) = args.nodes {
        study.nodes = n;
    }
    if let Some(k) = args.starts {
        study.starts = k;
    }
    if let Some(t) = &args.transcription {
        study.transcription = t.parse().map_err(|message| CliError::Invalid {
            arg: "--transcription",
            message,
        })?;
    }
    study.mcot_designs_at_every_speed = args.mcot_designs_at_every_speed;
    if let Some(solver) = &args.solver {
        study.algorithm = solver.parse().map_err(|message| CliError::Invalid {
            arg: "--solver",
            message,
        })?;
    }
    study
        .validate()
        .map_err(|e| CliError::Failed(e.to_string()))?;
    let variations = if args.quick {
        vec![(CostKind::Tcot, Parameter::EpsAcos, 1e-6)]
    } else {
        full_variations()
    };
    Ok(PaperOptions {
        study,
        variations,
        out: args.out.clone(),
        command: command_line(),
    })
}

/// The command line as typed, quoted in the reports.
fn command_line() -> String {
    super::command_line()
}

/// `stride paper --fd-vs-ad`: exit 0 when the study ran (its findings are in the report,
/// failed solves included).
fn run_fd_vs_ad(args: &Args) -> Result<ExitCode, CliError> {
    let mut options = if args.quick {
        FdVsAdOptions::quick(command_line())
    } else {
        FdVsAdOptions::full(command_line())
    };
    options.threads = worker_threads(args.threads)?;
    let (figures, results) = (args.out.join("figures"), args.out.join("results"));
    let created = crate::paper::prepare_folders(&[&args.out, &figures, &results])
        .map_err(|e| CliError::Failed(e.to_string()))?;
    let solves: usize = options
        .blocks
        .iter()
        .map(|b| b.cases.len() * b.starts * b.variants.len())
        .sum();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let progress = |p: FdVsAdProgress| {
        let line = match p {
            FdVsAdProgress::Part(part) => format!("fd-vs-ad: {part}"),
            FdVsAdProgress::Solve(r) => {
                let k = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                format!(
                    "[{k}/{solves}] {} {}: {} in {:.2} s",
                    r.problem, r.variant, r.status, r.seconds
                )
            }
        };
        let _ = writeln!(std::io::stderr(), "{line}");
    };
    let outcome = fd_vs_ad::run(&options, &progress);
    // Solves stopped by Ctrl-C end early with their own status: a report of them would mix
    // interrupted runs with finished ones, so none is written.
    if crate::solve::interrupt::stop_requested() {
        crate::paper::remove_created(&created);
        return Ok(super::interrupt::report(
            "no report was written (the folders this run created were removed)",
        ));
    }
    let (study, records) = outcome.map_err(|e| CliError::Failed(e.to_string()))?;
    let files = fd_vs_ad::report::write_all(&args.out, &study, &records)
        .map_err(|e| CliError::Failed(e.to_string()))?;
    say!(
        "stride paper --fd-vs-ad: {} accuracy runs, {} timings, {} solves in {:.1} s; {} files \
         in {}",
        study.accuracy.len(),
        study.cost.len(),
        study.solves.len(),
        study.seconds,
        files.len(),
        args.out.display()
    )?;
    Ok(ExitCode::SUCCESS)
}

/// Runs `stride paper`: exit 0 when every case's best start converged, 1 otherwise.
pub fn run_paper(args: &Args) -> Result<ExitCode, CliError> {
    if args.fd_vs_ad {
        return run_fd_vs_ad(args);
    }
    let options = options(args)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(worker_threads(args.threads)?)
        .build()
        .map_err(|e| CliError::Failed(e.to_string()))?;
    let (sweeps, solves) = (options.study.sweeps().len(), options.study.solves() as u64);
    let bar = if std::io::stderr().is_terminal() {
        let bar = ProgressBar::new(solves);
        if let Ok(style) =
            ProgressStyle::with_template("{bar:40} {pos}/{len} solves {msg} [{elapsed}]")
        {
            bar.set_style(style);
        }
        Some(bar)
    } else {
        None
    };
    let done = std::sync::atomic::AtomicUsize::new(0);
    let on_progress = |progress: Progress| match progress {
        Progress::Solve => {
            if let Some(bar) = &bar {
                bar.inc(1);
            }
        }
        Progress::Sweep(sweep, cases) => {
            let k = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            let line = sweep_line(sweep, cases);
            match &bar {
                Some(bar) => bar.set_message(line),
                None => {
                    let _ = writeln!(std::io::stderr(), "[{k}/{sweeps}] {line}");
                }
            }
        }
    };
    let outcome = pool.install(|| run(&options, &on_progress));
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    let outcome = match outcome {
        Err(PaperError::Interrupted) => {
            return Ok(super::interrupt::report(
                "no results were written (the folders this run created were removed)",
            ));
        }
        other => other.map_err(|e| CliError::Failed(e.to_string()))?,
    };
    let failed = outcome
        .cases
        .iter()
        .filter(|c| !c.result.status.is_success())
        .count();
    say!(
        "stride paper: {} cases, {} solves in {:.1} s; {} files in {} ({} cases failed)",
        outcome.cases.len(),
        outcome.solves,
        outcome.seconds,
        outcome.files.len(),
        options.out.display(),
        failed
    )?;
    Ok(if failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// `tcot serial r = 2: 8 speeds, best 0.00469 at V = 0.3`.
fn sweep_line(sweep: &Sweep, cases: &[Case]) -> String {
    let best = cases
        .iter()
        .min_by(|a, b| a.result.cost.total_cmp(&b.result.cost));
    format!(
        "{}: {} speeds, best {:.5} at V = {}",
        describe(sweep),
        cases.len(),
        best.map_or(f64::NAN, |c| c.result.cost),
        best.map_or(0.0, |c| c.result.speed),
    )
}
