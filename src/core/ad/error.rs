//! The error a model evaluation may return.

use thiserror::Error;

/// A model could not be evaluated at the requested point (a failed integration, a value outside
/// the model's domain, ...). Solvers treat it like a non-finite value: they cut the step back.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{0}")]
pub struct EvalError(pub String);

impl EvalError {
    /// An error with the given message.
    pub fn new(message: impl Into<String>) -> Self {
        Self(message.into())
    }
}

/// Result of a model evaluation.
pub type EvalResult<T> = Result<T, EvalError>;
