//! Parameter estimation at a solution: the weighted residuals of the measurements as a
//! function of the estimated quantities — the parameters and the initial states that are not
//! fixed — by single shooting from the initial state, their exact Jacobian, and the
//! Gauss–Newton covariance and standard errors.

use nalgebra::DMatrix;

use crate::ad::{EvalError, EvalResult, Scalar, VectorFn, jacobian};
use crate::ode::{Dop853, Options};

use super::error::OcpError;
use super::model::OcpModel;
use super::problem::{Horizon, Measurement, Ocp};

/// The statistics of a least-squares fit at the estimates θ̂ = (free initial states, p̂).
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    /// The estimated quantities: the initial states with unequal bounds (by state name, as
    /// `x[0]`), then the parameters (by parameter name).
    pub names: Vec<String>,
    /// Their values at the solution, in the order of `names`.
    pub estimates: Vec<f64>,
    /// The weighted residuals r_kj = (y_j(t_k) − ŷ_kj)/σ_kj, measurement by measurement.
    pub residuals: Vec<f64>,
    /// ½‖r‖², the least-squares objective.
    pub misfit: f64,
    /// The Gauss–Newton covariance (JᵀJ)⁻¹ of the estimates, J = ∂r/∂θ: with the
    /// measurements' σ the true standard deviations, the asymptotic covariance of θ̂.
    pub covariance: DMatrix<f64>,
    /// The square roots of the covariance's diagonal, in the order of `names`.
    pub standard_errors: Vec<f64>,
}

/// The residual map θ ↦ r(θ), θ = (the free entries of the state at t₀, p): the states
/// integrated by DOP853 at `tol` from t₀ through the times of some of the measurements.
pub(super) struct Residuals<'a, P: Ocp> {
    pub problem: &'a P,
    /// The problem's measurements, read once by the caller.
    pub measurements: &'a [Measurement],
    pub t0: f64,
    /// The state at t₀ at the solution; the entries `free` are replaced by θ's first ones.
    pub x0: Vec<f64>,
    pub free: &'a [usize],
    /// The indices of the measurements fitted, by increasing time, none before t₀.
    pub order: &'a [usize],
    pub tol: f64,
}

impl<P: Ocp> VectorFn for Residuals<'_, P> {
    /// θ has at most n_x + n_p entries, no more than an interval element's inputs.
    const MAX_INPUTS: usize = P::MAX_ELEMENT_VARS;
    fn len_out(&self) -> usize {
        self.order.len() * self.problem.num_outputs()
    }
    fn eval<D: Scalar>(&self, theta: &[D], out: &mut [D]) -> EvalResult<()> {
        let problem = self.problem;
        let (x0, p) = theta.split_at(self.free.len());
        let measurements = self.measurements;
        let nx = problem.num_states();
        let ny = problem.num_outputs();
        let times: Vec<D> = self
            .order
            .iter()
            .map(|&k| D::from(measurements[k].time))
            .collect();
        let mut y: Vec<D> = self.x0.iter().map(|&v| D::from(v)).collect();
        for (&i, &v) in self.free.iter().zip(x0) {
            y[i] = v;
        }
        let mut output = vec![D::from(0.0); ny];
        let mut row = 0;
        let u: [D; 0] = [];
        Dop853::new(Options::with_tol(self.tol, self.tol))
            .integrate_to_times(
                |t, x: &[D], dx: &mut [D]| problem.dynamics(t, &x[..nx], &u, p, dx),
                D::from(self.t0),
                &times,
                &mut y,
                |j, t, x| {
                    let m = &measurements[self.order[j]];
                    problem.output(t, x, p, &mut output);
                    for ((o, v), s) in output.iter().zip(&m.values).zip(&m.std_dev) {
                        out[row] = (*o - *v) * (1.0 / s);
                        row += 1;
                    }
                },
            )
            .map_err(|e| EvalError::new(format!("the fit's re-integration: {e}")))?;
        Ok(())
    }
}

fn invalid<P: Ocp>(problem: &P, message: &str) -> OcpError {
    OcpError::Problem {
        problem: problem.name(),
        message: format!("the fit statistics need {message}"),
    }
}

/// The fit statistics of the solution `x` of `model` (its variable vector, any
/// transcription), re-integrated by single shooting with DOP853 at `tol`.
///
/// The problem must be an estimation problem: measurements, a fixed horizon and no controls,
/// so the residuals depend on the initial state and the parameters alone. The initial states
/// with equal bounds are known; the others are estimated with the parameters.
pub fn fit(model: &OcpModel, x: &[f64], tol: f64) -> Result<Fit, OcpError> {
    let problem = model.problem();
    let measurements = problem.measurements();
    if measurements.is_empty() {
        return Err(invalid(problem, "measurements"));
    }
    if problem.num_controls() > 0 {
        return Err(invalid(problem, "a problem without controls"));
    }
    if !matches!(problem.horizon(), Horizon::Fixed(_)) {
        return Err(invalid(problem, "a fixed horizon"));
    }
    let layout = model.layout();
    if x.len() != layout.num_variables() {
        return Err(invalid(
            problem,
            &format!(
                "the model's variable vector ({} values, got {})",
                layout.num_variables(),
                x.len()
            ),
        ));
    }
    let b = problem.initial_state_bounds();
    let free: Vec<usize> = (0..problem.num_states())
        .filter(|&i| b.lower[i] != b.upper[i])
        .collect();
    let x0 = x[layout.state(0)].to_vec();
    let p = &x[layout.parameters()];
    let state_names = problem.state_names();
    let names: Vec<String> = free
        .iter()
        .map(|&i| format!("{}[0]", state_names[i]))
        .chain(problem.parameter_names())
        .collect();
    if names.is_empty() {
        return Err(invalid(
            problem,
            "something to estimate (parameters or free initial states)",
        ));
    }
    let estimates: Vec<f64> = free
        .iter()
        .map(|&i| x0[i])
        .chain(p.iter().copied())
        .collect();
    let mut order: Vec<usize> = (0..measurements.len()).collect();
    order.sort_by(|&a, &c| measurements[a].time.total_cmp(&measurements[c].time));
    let map = Residuals {
        problem,
        measurements: &measurements,
        t0: problem.initial_time(),
        x0,
        free: &free,
        order: &order,
        tol,
    };
    let evaluation = |e: EvalError| OcpError::Problem {
        problem: problem.name(),
        message: e.to_string(),
    };
    let (r, j) = jacobian(&map, &estimates).map_err(evaluation)?;
    let information = j.transpose() * &j;
    let covariance = information.try_inverse().ok_or_else(|| OcpError::Problem {
        problem: problem.name(),
        message: "the estimates are not identifiable from the data (JᵀJ is singular)".into(),
    })?;
    let standard_errors = (0..estimates.len())
        .map(|k| covariance[(k, k)].sqrt())
        .collect();
    let misfit = 0.5 * r.iter().map(|v| v * v).sum::<f64>();
    Ok(Fit {
        names,
        estimates,
        residuals: r,
        misfit,
        covariance,
        standard_errors,
    })
}
