//! stride's models and their exact derivatives: everything that does not need a linear solver.
//!
//! Use it through the [`stride`](https://docs.rs/stride) crate, which re-exports every module
//! here under the same path (`stride::ad`, `stride::ocp`, ...) and adds the solvers. It is a
//! crate of its own for the build: it does not depend on faer, so cargo compiles it while faer
//! compiles, and the biped's derivative code is compiled here once, not in every crate that
//! solves it.
#![warn(missing_docs)]

// Lets `#[derive(Variables)]` (which names `::stride`) be used inside this crate too.
extern crate self as stride;

pub mod ad;
pub mod ampl;
pub mod gait;
pub mod models;
pub mod nlp;
pub mod ocp;
pub mod ode;
pub mod variables;

pub use stride_derive::Variables;
pub use variables::{Layout, LayoutError, Variables};
