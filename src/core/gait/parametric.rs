//! The step with its duration T = D/V, its length D and the leg's link ratio r as fixed
//! parameters of the optimal-control problem, so that the optimum's derivatives in them come
//! from the same AD as those in the states and forces (`stride::solve::sensitivity`): T is
//! the horizon parameter (the intervals are integrated in σ ∈ [0, 1] with dx/dσ = (T/N) f),
//! D enters the periodicity condition and r the cost integrand (through the link lengths of
//! the leg's kinematics, [`Biped::integrand_at_ratio`](super::biped::Biped::integrand_at_ratio)). The problem is otherwise
//! [`GaitProblem`]'s step, and at the parameters' values its optimum is that step's.
//!
//! The cost's factor 1/D ([`Ocp::running_cost_scale`]) stays a constant of the transcription:
//! the derivative of J* = I*/D in D is the parameter's sensitivity (at the constant factor)
//! minus J*/D, which `stride::gait::sensitivity` adds.

use super::problem::GaitProblem;
use super::step::periodicity;
use crate::ad::Scalar;
use crate::nlp::Bounds;
use crate::ocp::{Horizon, Ocp};

/// The parameter index of the duration T.
pub const DURATION: usize = 0;
/// The parameter index of the step length D.
pub const STEP: usize = 1;
/// The parameter index of the link ratio r.
pub const RATIO: usize = 2;

/// [`GaitProblem`]'s step with p = (T, D, r) as parameters fixed at (D/V, D, r).
#[derive(Debug, Clone)]
pub struct StepParameters(pub GaitProblem);

impl Ocp for StepParameters {
    /// The periodicity condition reads the first and last states and the parameters.
    const MAX_ELEMENT_VARS: usize = 11;
    fn name(&self) -> String {
        format!("{} (T, D, r parameters)", self.0.name())
    }
    fn num_states(&self) -> usize {
        self.0.num_states()
    }
    fn num_controls(&self) -> usize {
        self.0.num_controls()
    }
    fn num_parameters(&self) -> usize {
        3
    }
    fn horizon(&self) -> Horizon {
        Horizon::Parameter(DURATION)
    }
    fn dynamics<D: Scalar>(&self, t: D, x: &[D], u: &[D], p: &[D], dx: &mut [D]) {
        self.0.dynamics(t, x, u, p, dx);
    }
    fn running_cost<D: Scalar>(&self, _t: D, x: &[D], u: &[D], p: &[D]) -> D {
        self.0
            .biped
            .integrand_at_ratio([x[0], x[1], x[2], x[3]], u[0], p[RATIO])
    }
    fn running_cost_scale(&self) -> f64 {
        self.0.running_cost_scale()
    }
    fn num_path_constraints(&self) -> usize {
        self.0.num_path_constraints()
    }
    fn path_constraints<D: Scalar>(&self, t: D, x: &[D], u: &[D], p: &[D], c: &mut [D]) {
        self.0.path_constraints(t, x, u, p, c);
    }
    fn path_bounds(&self) -> Bounds {
        self.0.path_bounds()
    }
    fn num_boundary_constraints(&self) -> usize {
        self.0.num_boundary_constraints()
    }
    /// Periodicity one step length p_D further on.
    fn boundary_constraints<D: Scalar>(&self, x0: &[D], xf: &[D], p: &[D], b: &mut [D]) {
        periodicity(x0, xf, p[STEP], b);
    }
    fn state_bounds(&self) -> Bounds {
        self.0.state_bounds()
    }
    fn control_bounds(&self) -> Bounds {
        self.0.control_bounds()
    }
    fn parameter_bounds(&self) -> Bounds {
        let p = [self.0.duration(), self.0.step, self.0.biped.leg.ratio()];
        Bounds {
            lower: p.to_vec(),
            upper: p.to_vec(),
        }
    }
    fn state_names(&self) -> Vec<String> {
        self.0.state_names()
    }
    fn control_names(&self) -> Vec<String> {
        self.0.control_names()
    }
    fn parameter_names(&self) -> Vec<String> {
        vec!["duration".into(), "step".into(), "ratio".into()]
    }
}
