//! The trait a user implements for an ODE-constrained problem: dynamics, costs, constraints and
//! bounds, each written once generic over the scalar.

use crate::ad::Scalar;
use crate::nlp::Bounds;

/// The length of the time horizon [t₀, t₀ + T].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Horizon {
    /// A fixed duration T > 0.
    Fixed(f64),
    /// A free duration: T is the static parameter with this index (its bounds are the
    /// parameter's bounds and must keep T > 0), as the biped's step time.
    Parameter(usize),
}

/// A measurement of the problem's outputs at one time, for least-squares estimation: the
/// objective gains ½ Σⱼ ((yⱼ(t) − valuesⱼ) / std_devⱼ)², with y = [`Ocp::output`].
#[derive(Debug, Clone, PartialEq)]
pub struct Measurement {
    /// The time t (inside the horizon; the horizon must be fixed).
    pub time: f64,
    /// The measured outputs (length [`Ocp::num_outputs`]).
    pub values: Vec<f64>,
    /// Their standard deviations (> 0).
    pub std_dev: Vec<f64>,
}

/// An optimal-control or estimation problem on one phase [t₀, t₀ + T]:
///
/// minimise  Φ(x(t_f), p) + ∫ L(t, x, u, p) dt + ½ Σ_k ‖(y(t_k) − ŷ_k)/σ_k‖²
/// subject to ẋ = f(t, x, u, p), c_L ≤ c(t_i, x_i, u_i, p) ≤ c_U at the grid nodes,
/// b_L ≤ b(x(t₀), x(t_f), p) ≤ b_U, and bounds on states, controls and parameters.
///
/// States x (n_x), controls u (n_u, parametrised on the transcription's grid) and static
/// parameters p (n_p). Every function is generic over [`Scalar`] so the transcriptions get
/// exact derivatives; none returns an error: a function that cannot evaluate writes NaN, which
/// the integrators and the solver report as a failed evaluation.
///
/// Turn a problem into an NLP with [`Transcription`](super::Transcription) and
/// [`OcpModel`](super::OcpModel).
pub trait Ocp: Sync {
    /// An upper bound on the variables of the transcription's largest element, which decides
    /// the dual-number types this problem's functions are compiled for
    /// ([`ErasedOcp`](super::ErasedOcp)): an interval has n_x + n_u + n_p inputs (2n_u for
    /// linear controls), a collocation interval (K + 1)·n_x plus those controls and n_p, the
    /// boundary 2n_x + n_p. The default compiles every type; a transcription whose elements
    /// exceed the bound is refused with an error.
    const MAX_ELEMENT_VARS: usize = usize::MAX;
    /// A short name for logs.
    fn name(&self) -> String {
        "ocp".into()
    }
    /// Number of states n_x.
    fn num_states(&self) -> usize;
    /// Number of controls n_u (default 0).
    fn num_controls(&self) -> usize {
        0
    }
    /// Number of static parameters n_p (default 0).
    fn num_parameters(&self) -> usize {
        0
    }
    /// The start time t₀ (default 0).
    fn initial_time(&self) -> f64 {
        0.0
    }
    /// The horizon's duration T.
    fn horizon(&self) -> Horizon;
    /// The dynamics f(t, x, u, p) into `dx`.
    fn dynamics<D: Scalar>(&self, t: D, x: &[D], u: &[D], p: &[D], dx: &mut [D]);
    /// The running cost L(t, x, u, p) (default 0).
    fn running_cost<D: Scalar>(&self, t: D, x: &[D], u: &[D], p: &[D]) -> D {
        let _ = (t, x, u, p);
        D::from(0.0)
    }
    /// A constant factor c the integrated running cost is multiplied by, c·∫L dt (default 1).
    /// A shooting interval integrates L with the state, so DOP853's absolute tolerance
    /// applies to ∫L: a cost defined as a constant times an integral (the biped's cost of
    /// transport is (1/D)∫…) is best integrated in its own units and scaled afterwards,
    /// rather than with the constant inside L.
    fn running_cost_scale(&self) -> f64 {
        1.0
    }
    /// The terminal (Mayer) cost Φ(x(t_f), p) (default 0) — the final time itself when the
    /// horizon is a parameter. It reads only the final state, so it adds no coupling of the
    /// first and last nodes to the Hessian; a cost on the initial state is a boundary
    /// constraint with a slack parameter, or a running cost.
    fn terminal_cost<D: Scalar>(&self, xf: &[D], p: &[D]) -> D {
        let _ = (xf, p);
        D::from(0.0)
    }
    /// Number of path constraints n_c, imposed at every grid node (default 0).
    fn num_path_constraints(&self) -> usize {
        0
    }
    /// The path constraints c(t, x, u, p) into `c`.
    fn path_constraints<D: Scalar>(&self, t: D, x: &[D], u: &[D], p: &[D], c: &mut [D]) {
        let _ = (t, x, u, p, c);
    }
    /// Bounds of the path constraints (default: c = 0).
    fn path_bounds(&self) -> Bounds {
        Bounds::equal(self.num_path_constraints(), 0.0)
    }
    /// Number of boundary constraints n_b (default 0).
    fn num_boundary_constraints(&self) -> usize {
        0
    }
    /// The boundary constraints b(x(t₀), x(t_f), p) into `b` — periodicity, say.
    fn boundary_constraints<D: Scalar>(&self, x0: &[D], xf: &[D], p: &[D], b: &mut [D]) {
        let _ = (x0, xf, p, b);
    }
    /// Bounds of the boundary constraints (default: b = 0).
    fn boundary_bounds(&self) -> Bounds {
        Bounds::equal(self.num_boundary_constraints(), 0.0)
    }
    /// Bounds of the states on the whole horizon (default: none).
    fn state_bounds(&self) -> Bounds {
        Bounds::free(self.num_states())
    }
    /// Bounds of the initial state (default: [`Ocp::state_bounds`]); equal bounds fix it.
    fn initial_state_bounds(&self) -> Bounds {
        self.state_bounds()
    }
    /// Bounds of the final state (default: [`Ocp::state_bounds`]).
    fn final_state_bounds(&self) -> Bounds {
        self.state_bounds()
    }
    /// Bounds of the controls (default: none).
    fn control_bounds(&self) -> Bounds {
        Bounds::free(self.num_controls())
    }
    /// Bounds of the parameters (default: none).
    fn parameter_bounds(&self) -> Bounds {
        Bounds::free(self.num_parameters())
    }
    /// The measurements of a least-squares objective (default: none).
    fn measurements(&self) -> Vec<Measurement> {
        Vec::new()
    }
    /// Number of measured outputs (default n_x: the states are measured).
    fn num_outputs(&self) -> usize {
        self.num_states()
    }
    /// The measured outputs y(t, x, p) into `y` (default y = x).
    fn output<D: Scalar>(&self, t: D, x: &[D], p: &[D], y: &mut [D]) {
        let _ = (t, p);
        y.copy_from_slice(x);
    }
    /// State names (default `x0`, `x1`, …).
    fn state_names(&self) -> Vec<String> {
        (0..self.num_states()).map(|i| format!("x{i}")).collect()
    }
    /// Control names (default `u0`, …).
    fn control_names(&self) -> Vec<String> {
        (0..self.num_controls()).map(|i| format!("u{i}")).collect()
    }
    /// Parameter names (default `p0`, …).
    fn parameter_names(&self) -> Vec<String> {
        (0..self.num_parameters())
            .map(|i| format!("p{i}"))
            .collect()
    }
}
