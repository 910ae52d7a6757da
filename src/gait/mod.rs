//! The walking study of `reference/seed-paper.md`: the biped, its legs and the step as an
//! optimal-control problem (re-exported from `stride-core`, see its module documentation), and
//! [`solve`], the multi-start solve of a step, and [`sensitivity`], the derivatives of its
//! optimal cost in the speed, the step length and the leg ratio, and [`design`], the ratio
//! that minimises it.

pub use stride_core::gait::*;

pub mod design;
pub mod sensitivity;
pub mod solve;

pub use sensitivity::{CostSensitivity, StepParameter, cost_sensitivity, ratio_slope};
pub use solve::{
    GaitOptions, GaitResult, StartOutcome, best_of, gait_nlp, gait_settings, solve_continued,
    solve_gait, solve_gait_with, solve_guess, solve_start,
};
