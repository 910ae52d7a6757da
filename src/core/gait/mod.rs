//! The walking study of `reference/seed-paper.md`: leg kinematics and statics of the three leg
//! geometries (Section III-C), the minimal biped and its gait optimisation (III-A, III-B).
//!
//! [`leg`] maps the virtual leg of the minimal biped — length ℓ and angle α of the massless
//! telescopic stance leg, eq (2) — to the two actuated joints of a serial, parallel five-bar or
//! symmetric five-bar leg (eqs 6–19), and the leg force to the joint torques by virtual work
//! (eqs 20–22). Everything is generic over [`crate::ad::Scalar`], so exact derivatives of torques
//! and joint speeds flow into the costs of eqs (4) and (5). [`biped`] gives eq (2) and the cost
//! integrands; [`problem`] and [`step`] state the step as an optimal-control
//! problem, transcribed by [`ocp`](crate::ocp)'s single shooting (the paper's) or multiple
//! shooting. The multi-start solve of a step is `stride::gait::solve`, next to the solver.

pub mod biped;
pub mod leg;
pub mod parametric;
pub mod problem;
pub mod profile;
pub mod start;
pub mod step;
pub mod trajectory;

pub use biped::{Biped, CostKind};
pub use leg::{DEFAULT_EPS_ACOS, Leg, LegError, LegKind, LegState, RadialStatics, VirtualLeg};
pub use problem::{GaitError, GaitProblem, Transcription};
pub use profile::GaitProfile;
pub use trajectory::NodeTrajectory;
