//! stride's failures as Python exceptions. The classes are defined in Python
//! (`stride/errors.py`, so that `OptionError` can also be a `ValueError`); this module raises
//! them with stride's own message, which names the option, file and line at fault.

use pyo3::prelude::*;
use stride::solve::SolveError;

/// The Python exception class `stride.errors.<class>` with `message`.
pub fn raise(class: &str, message: impl Into<String>) -> PyErr {
    let message = message.into();
    Python::attach(|py| {
        let made = py
            .import("stride.errors")
            .and_then(|m| m.getattr(class))
            .and_then(|c| c.call1((message.clone(),)));
        match made {
            Ok(value) => PyErr::from_value(value),
            // The package's Python half is missing (the extension imported on its own).
            Err(_) => pyo3::exceptions::PyRuntimeError::new_err(message),
        }
    })
}

/// A bad option name or value (`stride.OptionError`, a `ValueError`).
pub fn option(message: impl Into<String>) -> PyErr {
    raise("OptionError", message)
}

/// A problem that cannot be read or set up: a malformed `.nl`, inconsistent dimensions or
/// bounds (`stride.ModelError`, a `ValueError`).
pub fn model(message: impl Into<String>) -> PyErr {
    raise("ModelError", message)
}

/// A solve that could not run to a status (`stride.SolveError`, a `RuntimeError`).
pub fn solve(message: impl Into<String>) -> PyErr {
    raise("SolveError", message)
}

/// The Python exception for a solver's setup failure.
pub fn from_solve(e: &SolveError) -> PyErr {
    match e {
        SolveError::Settings(_) => option(e.to_string()),
        SolveError::Problem(_) => model(e.to_string()),
        _ => solve(e.to_string()),
    }
}
