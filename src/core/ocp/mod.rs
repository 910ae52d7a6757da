//! Optimal control and parameter estimation for the user's own dynamics: an ODE inside an NLP.
//!
//! Write the problem once as an [`Ocp`] — states, controls, parameters, dynamics f(t, x, u, p),
//! running and terminal costs, path and boundary constraints, bounds, and measurements for a
//! least-squares fit — generic over the scalar. A [`Transcription`] turns it into an
//! [`nlp::Model`](crate::nlp::Model) with element structure, [`OcpModel`]:
//!
//! * **single shooting** ([`Method::SingleShooting`]): the initial state, the controls and
//!   the parameters are the variables; one pass along the grid integrates every interval, and
//!   [`CondensedNlp`] chains the intervals' exact derivatives into the dense ones of the NLP;
//! * **multiple shooting** ([`Method::MultipleShooting`]): node states are variables; each
//!   interval is integrated by DOP853 (adaptive, exact derivatives of the discrete scheme) or
//!   fixed-step RK4 together with its running cost, one element per interval, and continuity
//!   rows join the intervals;
//! * **direct collocation** ([`Method::Collocation`]): the states at the K Radau points of
//!   every interval are variables and the dynamics hold at those points (Radau IIA, order
//!   2K − 1; K = 1 is implicit Euler).
//!
//! The last two give [`ModelNlp`](crate::nlp::ModelNlp) small elements, so Jacobians and
//! Hessians are exact and sparse and cost O(N); [`OcpNlp`] picks the NLP each method needs.
//! The solution comes back as node [`Trajectory`]s and [`Costates`]: from the multipliers of
//! the dynamics, or for single shooting the adjoints of its pass ([`OcpNlp::costates`]).
//!
//! Controls are piecewise constant or piecewise linear on the grid ([`Controls`]). A free
//! final time is a parameter ([`Horizon::Parameter`]); the dynamics are then integrated in
//! each interval's own time σ ∈ [0, 1] with t = t_i + σ·T/N, so T is differentiated like any
//! other variable.
//!
//! [`OcpModel::new`] erases the problem ([`ErasedOcp`]): the transcriptions, integrators and
//! derivative drivers are compiled once, in stride, and the user's crate compiles only the
//! problem's own functions at the dual types they are called with — a second or so of build
//! time for a small problem. Take derivatives through [`OcpNlp`] (or [`GaussNewtonNlp`]);
//! `ModelNlp::exact(model)` works too but compiles the element drivers again in the crate
//! that writes it.

mod bounds;
mod check;
pub mod condensed;
mod elements;
pub mod erased;
pub mod error;
pub mod estimate;
pub mod gauss_newton;
pub mod guess;
pub mod layout;
pub mod model;
pub mod nlp;
pub mod problem;
pub mod radau;
mod single;
pub mod solution;
pub mod transcription;

pub use condensed::CondensedNlp;
pub use erased::ErasedOcp;
pub use error::OcpError;
pub use estimate::{Fit, fit};
pub use gauss_newton::GaussNewtonNlp;
pub use guess::Guess;
pub use layout::Layout;
pub use model::OcpModel;
pub use nlp::OcpNlp;
pub use problem::{Horizon, Measurement, Ocp};
pub use radau::Radau;
pub use solution::{Costates, Trajectory};
pub use transcription::{Controls, Integrator, Method, Transcription};
