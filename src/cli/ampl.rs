//! `stride ampl FILE.nl [key=value ...]` for people, and the AMPL calling convention
//! (`stride stub -AMPL [key=value ...]`, `stride -=`, `stride -v`), which does not fit clap's
//! subcommands and is recognised before clap parses the arguments.

use super::{CliError, emit};
use crate::ampl::driver::{Mode, run};
use crate::ampl::options::{ENV_VAR, list_options};
use std::process::ExitCode;

/// Arguments of `stride ampl`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The `.nl` file (text or binary), or its stub.
    file: String,
    /// Options as `key=value` (IPOPT's names, plus wantsol, objno, maxit, outlev); they
    /// override the `stride_options` environment variable.
    options: Vec<String>,
}

/// Runs `stride ampl`: exit 0 when optimal (or acceptable), 1 for another solver status, 2 for
/// bad input or options.
pub fn run_human(args: &Args) -> Result<ExitCode, CliError> {
    let env = std::env::var(ENV_VAR).ok();
    let outcome = run(
        &args.file,
        &args.options,
        env.as_deref(),
        Mode::Human,
        &mut std::io::stdout(),
    );
    Ok(ExitCode::from(outcome.exit))
}

/// Exit 0 when `written`, or when the reader closed the pipe; 2 with a message otherwise.
fn quietly(written: Result<(), CliError>) -> ExitCode {
    match written {
        Err(CliError::Output(e)) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            use std::io::Write;
            let _ = writeln!(std::io::stderr(), "stride: error: {}", CliError::Output(e));
            ExitCode::from(2)
        }
        _ => ExitCode::SUCCESS,
    }
}

/// Handles the AMPL calling conventions; `None` when `argv` is an ordinary command line.
pub fn intercept(argv: &[String]) -> Option<ExitCode> {
    match argv {
        [_, flag] if flag == "-=" => Some(quietly(emit(format_args!("{}", list_options())))),
        [_, flag] if flag == "-v" => Some(quietly(emit(format_args!(
            "stride {} (AMPL solver interface)\n",
            env!("CARGO_PKG_VERSION")
        )))),
        [_, stub, flag, rest @ ..] if flag == "-AMPL" => {
            let env = std::env::var(ENV_VAR).ok();
            let outcome = run(
                stub,
                rest,
                env.as_deref(),
                Mode::Ampl,
                &mut std::io::stdout(),
            );
            Some(ExitCode::from(outcome.exit))
        }
        _ => None,
    }
}
