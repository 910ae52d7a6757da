//! The `stride` command line (clap): subcommands, argument validation, exit codes.
//!
//! Exit codes: 0 success; 1 the command ran but found a problem (e.g. a derivative check with
//! flagged entries); 2 bad usage or input (clap's convention), with a message naming the
//! argument at fault.

mod ampl;
mod bench;
mod gradcheck;
mod paper;
mod solve;
mod sweep;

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
}

/// Parses the command line, runs the command and maps the outcome to an exit code.
pub fn main() -> ExitCode {
    let argv: Vec<String> = std::env::args_os()
        .map(|a| a.to_string_lossy().into_owned())
        .collect();
    if let Some(code) = ampl::intercept(&argv) {
        return code;
    }
    let cli = match Cli::try_parse_from(&argv) {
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
    let outcome = match cli.command {
        Command::Gradcheck(args) => gradcheck::run(&args),
        Command::Solve(args) => solve::run(&args),
        Command::Paper(args) => paper::run_paper(&args),
        Command::Ampl(args) => ampl::run_human(&args),
        Command::Sweep(args) => sweep::run(&args),
        Command::Bench(args) => bench::run(&args),
    };
    match outcome {
        Ok(code) => code,
        Err(e) => {
            eprintln!("stride: error: {e}");
            ExitCode::from(2)
        }
    }
}
