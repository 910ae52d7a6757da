//! Solver options from Python keyword arguments: IPOPT's names and values as text, applied
//! through [`Settings::set`] so that a misspelt name or a bad value raises
//! `stride.OptionError` with stride's message naming the option.

use crate::errors;
use pyo3::prelude::*;
use stride::solve::Settings;

/// `base` with every `(name, value)` pair applied in order, then validated as a whole.
pub fn apply(mut base: Settings, options: &[(String, String)]) -> PyResult<Settings> {
    for (name, value) in options {
        base.set(name.trim(), value.trim())
            .map_err(|e| errors::option(e.to_string()))?;
    }
    base.validate().map_err(|e| errors::option(e.to_string()))?;
    Ok(base)
}

/// Whether the user named option `name`.
pub fn given(options: &[(String, String)], name: &str) -> bool {
    options.iter().any(|(k, _)| k.trim() == name)
}
