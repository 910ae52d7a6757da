//! The `stride` command inside the wheel: the console script `stride` (see `stride/_cli.py`)
//! hands its arguments to stride's own command line, run in this process, so that
//! `stride stub -AMPL`, `stride solve`, `stride paper`, ... behave exactly as the Rust binary
//! does: the same output, the same `.sol` files, the same exit codes, the same Ctrl-C handling.

use pyo3::prelude::*;
use std::io::Write;
use std::process::ExitCode;

/// The exit status an [`ExitCode`] stands for (the standard library compares them but does
/// not give the number back).
fn status(code: ExitCode) -> u8 {
    (0..=u8::MAX)
        .find(|&k| ExitCode::from(k) == code)
        .unwrap_or(1)
}

/// Runs stride's command line `argv` (program name first) and returns its exit status. The
/// command installs its own Ctrl-C handler (`solve`, `sweep`, `paper`), as in the binary:
/// meant for the console script, whose process is the command's.
#[pyfunction]
pub fn run_cli(py: Python<'_>, argv: Vec<String>) -> u8 {
    let code = py.detach(|| {
        let code = stride::cli::run(&argv);
        let _ = std::io::stdout().flush();
        let _ = std::io::stderr().flush();
        code
    });
    status(code)
}
