//! The problem abstraction: a [`Model`] written once over the scalar, and the `f64` [`Nlp`]
//! that solvers consume, with exact (AD) or finite-difference derivatives ([`ModelNlp`]).
//!
//! Problem form: minimise f(x) subject to g_L ≤ g(x) ≤ g_U and x_L ≤ x ≤ x_U.

pub mod check;
mod erased;
mod model;
mod model_nlp;
mod problem;
pub mod step_study;

pub use check::{
    CheckOptions, CheckPoint, CheckProgress, CheckReport, check_derivatives,
    check_derivatives_observed,
};
pub use erased::ErasedModel;
pub use model::{Block, Bounds, Model, Structure};
pub use model_nlp::{DerivativeMode, ModelError, ModelNlp};
pub use problem::{Nlp, ProblemInfo, validate};
