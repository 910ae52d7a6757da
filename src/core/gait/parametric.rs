//! The step with its duration T = D/V, its length D and (if asked for) the leg's link ratio r
//! as fixed parameters of the optimal-control problem, so that the optimum's derivatives in
//! them come from the same AD as those in the states and forces (`stride::solve::sensitivity`):
//! T is the horizon parameter (the intervals are integrated in σ ∈ [0, 1] with
//! dx/dσ = (T/N) f), D enters the periodicity condition and r the cost integrand (through the
//! link lengths of the leg's kinematics, [`Biped::integrand_at_ratio`]). The problem is
//! otherwise [`GaitProblem`]'s step, and at the parameters' values its optimum is that step's.
//!
//! [`Biped::integrand_at_ratio`]: super::biped::Biped::integrand_at_ratio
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

/// [`GaitProblem`]'s step with p = (T, D) or (T, D, r) as parameters fixed at their values.
///
/// The ratio is a parameter only when asked for: with it the cost's leg maps are of (X, Y, r)
/// instead of (X, Y), which makes each evaluation of the running cost several times dearer.
#[derive(Debug, Clone)]
pub struct StepParameters {
    /// The step.
    pub problem: GaitProblem,
    /// Whether r is the third parameter.
    pub ratio: bool,
}

impl Ocp for StepParameters {
    /// The periodicity condition reads the first and last states and the parameters.
    const MAX_ELEMENT_VARS: usize = 11;
    fn name(&self) -> String {
        format!("{} (T, D, r parameters)", self.problem.name())
    }
    fn num_states(&self) -> usize {
        self.problem.num_states()
    }
    fn num_controls(&self) -> usize {
        self.problem.num_controls()
    }
    fn num_parameters(&self) -> usize {
        2 + usize::from(self.ratio)
    }
    fn horizon(&self) -> Horizon {
        Horizon::Parameter(DURATION)
    }
    fn dynamics<D: Scalar>(&self, t: D, x: &[D], u: &[D], p: &[D], dx: &mut [D]) {
        self.problem.dynamics(t, x, u, p, dx);
    }
    fn running_cost<D: Scalar>(&self, t: D, x: &[D], u: &[D], p: &[D]) -> D {
        if self.ratio {
            let biped = &self.problem.biped;
            biped.integrand_at_ratio([x[0], x[1], x[2], x[3]], u[0], p[RATIO])
        } else {
            self.problem.running_cost(t, x, u, p)
        }
    }
    fn running_cost_scale(&self) -> f64 {
        self.problem.running_cost_scale()
    }
    fn num_path_constraints(&self) -> usize {
        self.problem.num_path_constraints()
    }
    fn path_constraints<D: Scalar>(&self, t: D, x: &[D], u: &[D], p: &[D], c: &mut [D]) {
        self.problem.path_constraints(t, x, u, p, c);
    }
    fn path_bounds(&self) -> Bounds {
        self.problem.path_bounds()
    }
    fn num_boundary_constraints(&self) -> usize {
        self.problem.num_boundary_constraints()
    }
    /// Periodicity one step length p_D further on.
    fn boundary_constraints<D: Scalar>(&self, x0: &[D], xf: &[D], p: &[D], b: &mut [D]) {
        periodicity(x0, xf, p[STEP], b);
    }
    fn state_bounds(&self) -> Bounds {
        self.problem.state_bounds()
    }
    fn control_bounds(&self) -> Bounds {
        self.problem.control_bounds()
    }
    fn parameter_bounds(&self) -> Bounds {
        let p = self.values();
        Bounds {
            lower: p.clone(),
            upper: p,
        }
    }
    fn state_names(&self) -> Vec<String> {
        self.problem.state_names()
    }
    fn control_names(&self) -> Vec<String> {
        self.problem.control_names()
    }
    fn parameter_names(&self) -> Vec<String> {
        let names = ["duration", "step", "ratio"];
        names[..self.num_parameters()]
            .iter()
            .map(|&n| n.into())
            .collect()
    }
}

impl StepParameters {
    /// The parameters' values: T = D/V, D and, if it is one, r.
    pub fn values(&self) -> Vec<f64> {
        let p = &self.problem;
        let all = [p.duration(), p.step, p.biped.leg.ratio()];
        all[..self.num_parameters()].to_vec()
    }
}
