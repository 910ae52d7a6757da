//! The `stride` command line (clap): subcommands, argument validation, exit codes.
//!
//! Exit codes: 0 success; 1 the command ran but found a problem (e.g. a derivative check with
//! flagged entries); 2 bad usage or input (clap's convention), with a message naming the
//! argument at fault.

mod ampl;
mod bench;
mod design;
mod gradcheck;
mod interrupt;
mod paper;
mod solve;
mod sweep;

pub use gradcheck::check as gradcheck_model;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// stride: gradient-exact optimisation.
#[derive(Debug, Parser)]
#[command(name = "stride", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Compare exact (AD) derivatives with finite differences, entry by entry, with an FD
    /// step sweep.
    Gradcheck(gradcheck::Args),
    /// Optimise one walking step of the paper's minimal biped (defaults: its headline case).
    Solve(solve::Args),
    /// Find the leg's link ratio r* that minimises the optimal cost, by Newton's method on
    /// dJ*/dr from the sensitivity of each optimum.
    Design(design::Args),
    /// Recompute the paper's study: figures, results and the report (default into paper/).
    Paper(paper::Args),
    /// Solve a design study (any product of legs, r, V, D, costs) into JSON lines; resumable,
    /// shardable (`--shard K/N`), and `--merge` combines shards.
    Sweep(sweep::Args),
    /// Benchmark solver variants on a suite (hs, scalable, gait, nl:DIR): checked results,
    /// shifted geometric means, performance and data profiles.
    Bench(bench::Args),
    /// Solve an AMPL `.nl` file (as written by AMPL, Pyomo or JuMP) and print the solution.
    Ampl(ampl::Args),
}

/// An error the command reports before exiting with status 2.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// An argument value is invalid.
    #[error("invalid value for {arg}: {message}")]
    Invalid {
        /// The argument, e.g. `--step`.
        arg: &'static str,
        /// What is wrong.
        message: String,
    },
    /// Anything else that stopped the command.
    #[error("{0}")]
    Failed(String),
    /// Standard output could not be written (a full disk); a closed pipe is not reported.
    #[error("cannot write to standard output: {0}")]
    Output(std::io::Error),
}

/// The worker count for `--threads`: 0 (rayon's one per core) when not given, an error for 0,
/// and at most the machine's parallelism, with a warning (thousands of threads on two cores
/// make no progress).
pub(crate) fn worker_threads(threads: Option<usize>) -> Result<usize, CliError> {
    let available = std::thread::available_parallelism().map_or(1, |n| n.get());
    match threads {
        None => Ok(0),
        Some(0) => Err(CliError::Invalid {
            arg: "--threads",
            message: "must be at least 1".into(),
        }),
        Some(t) if t > available => {
            use std::io::Write;
            let _ = writeln!(
                std::io::stderr(),
                "stride: warning: --threads {t} is more than the {available} this machine runs at once; using {available}"
            );
            Ok(available)
        }
        Some(t) => Ok(t),
    }
}

/// Writes to standard output and flushes, as `print!` does, but returns the failure.
pub(crate) fn emit(text: std::fmt::Arguments<'_>) -> Result<(), CliError> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    out.write_fmt(text)
        .and_then(|()| out.flush())
        .map_err(CliError::Output)
}

/// `println!` to standard output through [`emit`]: `say!("{x}")?`.
macro_rules! say {
    () => {
        $crate::cli::emit(format_args!("\n"))
    };
    ($($arg:tt)*) => {
        $crate::cli::emit(format_args!("{}\n", format_args!($($arg)*)))
    };
}
pub(crate) use say;

/// Parses the command line, runs the command and maps the outcome to an exit code.
pub fn main() -> ExitCode {
    let argv: Vec<String> = std::env::args_os()
        .map(|a| a.to_string_lossy().into_owned())
        .collect();
    run(&argv)
}

/// Runs the command line `argv` (program name first) as [`main`] does, for a program that
/// carries the `stride` command itself: the Python package's `stride` script runs it
/// in-process. Installs the Ctrl-C handler of `solve`, `sweep` and `paper` as the binary does.
pub fn run(argv: &[String]) -> ExitCode {
    let _ = ARGV.set(argv.to_vec());
    if let Some(code) = ampl::intercept(argv) {
        return code;
    }
    let cli = match Cli::try_parse_from(argv) {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() {
                ExitCode::from(2)
            } else {
                ExitCode::SUCCESS
            };
        }
    };
    if matches!(
        cli.command,
        Command::Solve(_) | Command::Design(_) | Command::Sweep(_) | Command::Paper(_)
    ) {
        interrupt::install();
    }
    let outcome = match cli.command {
        Command::Gradcheck(args) => gradcheck::run(&args),
        Command::Solve(args) => solve::run(&args),
        Command::Design(args) => design::run(&args),
        Command::Paper(args) => paper::run_paper(&args),
        Command::Ampl(args) => ampl::run_human(&args),
        Command::Sweep(args) => sweep::run(&args),
        Command::Bench(args) => bench::run(&args),
    };
    exit_code(outcome)
}

/// The command line [`run`] was given (the process's own when it was not called).
static ARGV: std::sync::OnceLock<Vec<String>> = std::sync::OnceLock::new();

/// The command line as a report quotes it: `stride` and the arguments [`run`] was given.
pub(crate) fn command_line() -> String {
    let args: Vec<String> = match ARGV.get() {
        Some(argv) => argv.iter().skip(1).cloned().collect(),
        None => std::env::args().skip(1).collect(),
    };
    std::iter::once("stride".to_string())
        .chain(args)
        .collect::<Vec<_>>()
        .join(" ")
}

/// The exit status of a command's outcome; an error is reported on stderr with status 2.
pub(crate) fn exit_code(outcome: Result<ExitCode, CliError>) -> ExitCode {
    match outcome {
        Ok(code) => code,
        // The reader went away (`stride solve | head`): end quietly, as Unix tools do.
        Err(CliError::Output(e)) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(e) => {
            use std::io::Write;
            let _ = writeln!(std::io::stderr(), "stride: error: {e}");
            ExitCode::from(2)
        }
    }
}
