//! The step of Section III-B as an optimal-control problem: the biped's stance (eq 2) with the
//! leg force as a piecewise-linear control, the cost of transport as the running cost, the
//! leg-length limits as path constraints and periodicity as boundary constraints. Its
//! transcriptions are [`ocp`](crate::ocp)'s single and multiple shooting.

use super::problem::{GaitError, GaitProblem, Transcription};
use super::start::guess;
use crate::ad::Scalar;
use crate::nlp::Bounds;
use crate::ocp::{self, Controls, Horizon, Integrator, Method, Ocp, OcpModel};

impl Ocp for GaitProblem {
    /// The largest element is the periodicity condition on the first and last states (4 + 4);
    /// an interval reads its start state and its two force nodes (6).
    const MAX_ELEMENT_VARS: usize = 8;
    fn name(&self) -> String {
        format!("gait-{}-{}", self.leg_kind().name(), self.biped.cost.name())
    }
    fn num_states(&self) -> usize {
        4
    }
    fn num_controls(&self) -> usize {
        1
    }
    fn horizon(&self) -> Horizon {
        Horizon::Fixed(self.duration())
    }
    fn dynamics<D: Scalar>(&self, _t: D, x: &[D], u: &[D], _p: &[D], dx: &mut [D]) {
        self.biped.dynamics(x, u[0], dx);
    }
    /// The integrand of eq (4) or (5).
    fn running_cost<D: Scalar>(&self, _t: D, x: &[D], u: &[D], _p: &[D]) -> D {
        self.biped.integrand([x[0], x[1], x[2], x[3]], u[0])
    }
    /// The cost of transport divides the integral by the step length D: applied after the
    /// integration, so DOP853's absolute tolerance sees ∫ in its own units (inside the
    /// integrand it made the single-shooting objective noisier; benches/README.md).
    fn running_cost_scale(&self) -> f64 {
        1.0 / self.step
    }
    fn num_path_constraints(&self) -> usize {
        1
    }
    /// The leg length √(X² + Y²) (foot at the origin).
    fn path_constraints<D: Scalar>(&self, _t: D, x: &[D], _u: &[D], _p: &[D], c: &mut [D]) {
        c[0] = (x[0] * x[0] + x[1] * x[1]).sqrt();
    }
    fn path_bounds(&self) -> Bounds {
        Bounds::uniform(1, self.lmin, self.lmax)
    }
    fn num_boundary_constraints(&self) -> usize {
        4
    }
    fn boundary_constraints<D: Scalar>(&self, x0: &[D], xf: &[D], _p: &[D], b: &mut [D]) {
        periodicity(x0, xf, D::from(self.step), b);
    }
    /// X ∈ [−1, 1], Y ∈ [0.1, 1], |Ẋ|, |Ẏ| ≤ 10: a box the gaits stay well inside.
    fn state_bounds(&self) -> Bounds {
        Bounds {
            lower: vec![-1.0, 0.1, -10.0, -10.0],
            upper: vec![1.0, 1.0, 10.0, 10.0],
        }
    }
    fn control_bounds(&self) -> Bounds {
        Bounds::uniform(1, 0.0, self.fmax)
    }
    fn state_names(&self) -> Vec<String> {
        ["x", "y", "vx", "vy"].map(String::from).to_vec()
    }
    fn control_names(&self) -> Vec<String> {
        vec!["force".into()]
    }
}

/// Periodicity: the step ends where the next begins, one step length `step` further on.
pub(super) fn periodicity<D: Scalar>(x0: &[D], xf: &[D], step: D, b: &mut [D]) {
    b[0] = xf[0] - x0[0] - step;
    for r in 1..4 {
        b[r] = xf[r] - x0[r];
    }
}

impl GaitProblem {
    /// The transcription `kind` of the step: N intervals, the force linear in each, DOP853
    /// at the biped's tolerance from grid point to grid point.
    pub fn transcription(&self, kind: Transcription) -> ocp::Transcription {
        let integrator = Integrator::Dop853 {
            tol: self.biped.tol,
        };
        self.transcription_with(kind, integrator)
    }

    /// The transcription `kind` with another integrator from grid point to grid point (e.g.
    /// fixed-step RK4, whose values are smooth functions of the variables).
    pub fn transcription_with(
        &self,
        kind: Transcription,
        integrator: Integrator,
    ) -> ocp::Transcription {
        ocp::Transcription {
            method: match kind {
                Transcription::Single => Method::SingleShooting(integrator),
                Transcription::Multiple => Method::MultipleShooting(integrator),
            },
            intervals: self.nodes,
            controls: Controls::Linear,
        }
    }

    /// The step transcribed by `kind` (validated), starting from guess 0 of
    /// [`super::start`].
    pub fn model(&self, kind: Transcription) -> Result<OcpModel, GaitError> {
        self.model_with(self.transcription(kind))
    }

    /// The step transcribed by `transcription` (validated), starting from guess 0.
    pub fn model_with(&self, transcription: ocp::Transcription) -> Result<OcpModel, GaitError> {
        self.validate()?;
        let model = OcpModel::new(self.clone(), transcription)?;
        let start = guess(self, 0).pack(&model)?;
        Ok(model.with_start(start)?)
    }
}
