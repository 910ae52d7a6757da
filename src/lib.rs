#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

// Lets `#[derive(Variables)]` (which names `::stride`) be used inside this crate too.
extern crate self as stride;

pub mod ad;
pub mod ampl;
#[cfg(feature = "app")]
pub mod cli;
pub mod gait;
pub mod ipm;
pub mod linsol;
pub mod models;
pub mod nlp;
pub mod ocp;
pub mod ode;
#[cfg(feature = "app")]
pub mod paper;
#[cfg(feature = "app")]
pub mod plot;
pub mod solve;
#[cfg(feature = "app")]
pub mod sweep;
pub mod variables;

pub use stride_derive::Variables;
pub use variables::{Layout, LayoutError, Variables};
