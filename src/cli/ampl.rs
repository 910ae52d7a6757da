//! `stride ampl FILE.nl [key=value ...]` for people, and the AMPL calling convention
//! (`stride stub -AMPL [key=value ...]`, `stride -=`, `stride -v`), which does not fit clap's
//! subcommands and is recognised before clap parses the arguments.

use super::{CliError, emit, exit_code};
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

fn printed(written: Result<(), CliError>) -> ExitCode {
    exit_code(written.map(|()| ExitCode::SUCCESS))
}

/// Handles the AMPL calling conventions; `None` when `argv` is an ordinary command line.
pub fn intercept(argv: &[String]) -> Option<ExitCode> {
    match argv {
        [_, flag] if flag == "-=" => Some(printed(emit(format_args!("{}", list_options())))),
        [_, flag] if flag == "-v" => Some(printed(emit(format_args!(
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
