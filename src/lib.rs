#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

// The models and their derivatives live in `stride-core` (`src/core/`), which compiles while faer
// does; their modules are re-exported here under their own names.
pub use stride_core::{ad, models, nlp, ocp, ode, variables};

pub mod algorithms;
pub mod ampl;
#[cfg(feature = "app")]
pub mod bench;
#[cfg(feature = "app")]
pub mod cli;
pub mod gait;
pub mod ipm;
pub mod linsol;
#[cfg(feature = "app")]
pub mod paper;
#[cfg(feature = "app")]
pub mod plot;
pub mod solve;
pub mod sqp;
#[cfg(feature = "app")]
pub mod sweep;

pub use stride_core::{Layout, LayoutError, Variables};
