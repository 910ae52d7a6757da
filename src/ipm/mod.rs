//! The interior-point NLP solver: IPOPT's filter line-search algorithm (Wächter & Biegler
//! 2006) on a symmetric indefinite KKT solver from [`crate::linsol`].
//!
//! ```
//! use stride::ipm::{Settings, Status, solve};
//! use stride::models::Hs071;
//! use stride::nlp::ModelNlp;
//! let nlp = ModelNlp::exact(Hs071).unwrap();
//! let settings = Settings { print_level: 0, ..Settings::default() };
//! let (solution, report) = solve(&nlp, &settings).unwrap();
//! assert_eq!(report.status, Status::Optimal);
//! assert!((solution.objective - 17.0140173).abs() < 1e-6);
//! ```

mod barrier;
mod callback;
mod convergence;
mod filter;
mod init;
mod iterate;
mod kkt;
mod lbfgs;
mod line_search;
mod log;
mod problem;
mod report;
mod restoration;
mod scaling;
mod settings;
mod solver;
mod status;
mod warm_start;

pub use callback::{Callback, Flow, PhaseKind, Snapshot};
pub use convergence::Errors;
pub use kkt::KktStats;
pub use problem::EvalCounts;
pub use report::{IterationRecord, Solution, SolveReport, Timings};
pub use scaling::Scaling;
pub(crate) use settings::with_origin;
pub use settings::{Settings, SettingsError};
pub use solver::{SolveControl, SolveError, solve, solve_controlled, solve_with_output};
pub use status::Status;
pub use warm_start::WarmStart;
