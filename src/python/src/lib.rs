//! `stride._native`: the extension module of the Python package `stride`.
//!
//! The Python half (`python/stride/`) holds the user-facing API, its argument handling and its
//! documentation; this crate is the bridge to the Rust library, one concept per module:
//!
//! * [`cli`]: stride's command line run in-process (the wheel's `stride` command);
//! * [`nl`]: an AMPL `.nl` file solved in-process (`stride.solve_nl`);
//! * [`callback_nlp`] and [`minimize`]: an NLP of Python functions (`stride.minimize`);
//! * [`gait`]: the paper's walking step (`stride.gait.solve`); [`paper`]: the study;
//! * [`bench`]: the benchmark runner; [`gradcheck`]: the derivative checker;
//! * [`interrupt`]: solves with the GIL released and Ctrl-C as `KeyboardInterrupt`;
//! * [`output`]: the solver's log into `sys.stdout`; [`options`]: IPOPT-named options;
//!   [`errors`]: stride's failures as the package's exceptions.
//!
//! Results cross the boundary as JSON text (parsed by the Python half) next to plain float
//! vectors, so that the Rust side needs no NumPy headers and the wheel is one abi3 build.

mod bench;
mod callback_nlp;
mod cli;
mod errors;
mod gait;
mod gradcheck;
mod interrupt;
mod minimize;
mod nl;
mod options;
mod output;
mod paper;

use pyo3::prelude::*;

/// The extension module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(cli::run_cli, m)?)?;
    m.add_function(wrap_pyfunction!(nl::solve_nl, m)?)?;
    m.add_function(wrap_pyfunction!(minimize::minimize, m)?)?;
    m.add_function(wrap_pyfunction!(gait::gait_solve, m)?)?;
    m.add_function(wrap_pyfunction!(gait::gait_design, m)?)?;
    m.add_function(wrap_pyfunction!(paper::paper, m)?)?;
    m.add_function(wrap_pyfunction!(bench::bench, m)?)?;
    m.add_function(wrap_pyfunction!(gradcheck::gradcheck, m)?)?;
    Ok(())
}
