//! Parameter estimation at a solution: the weighted residuals of the measurements as a
//! function of the parameters (single shooting from the known initial state), their exact
//! Jacobian, and the Gauss–Newton covariance and standard errors.

use nalgebra::DMatrix;

use crate::ad::{EvalError, EvalResult, Scalar, VectorFn, jacobian};
use crate::ode::{Dop853, Options};

use super::error::OcpError;
use super::problem::{Horizon, Ocp};

/// The statistics of a least-squares fit at the parameters p̂.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    /// The weighted residuals r_kj = (y_j(t_k) − ŷ_kj)/σ_kj, measurement by measurement.
    pub residuals: Vec<f64>,
    /// ½‖r‖², the least-squares objective.
    pub misfit: f64,
    /// The Gauss–Newton covariance (JᵀJ)⁻¹ of the parameters, J = ∂r/∂p: with the
    /// measurements' σ the true standard deviations, the asymptotic covariance of p̂.
    pub covariance: DMatrix<f64>,
    /// The square roots of the covariance's diagonal.
    pub standard_errors: Vec<f64>,
}

/// The residual map p ↦ r(p): the states integrated by DOP853 at `tol` from the fixed initial
/// state through the measurement times.
struct Residuals<'a, P: Ocp> {
    problem: &'a P,
    x0: Vec<f64>,
    /// Measurement indices by increasing time.
    order: Vec<usize>,
    tol: f64,
    len: usize,
}

impl<P: Ocp> VectorFn for Residuals<'_, P> {
    fn len_out(&self) -> usize {
        self.len
    }
    fn eval<D: Scalar>(&self, p: &[D], out: &mut [D]) -> EvalResult<()> {
        let problem = self.problem;
        let measurements = problem.measurements();
        let nx = problem.num_states();
        let ny = problem.num_outputs();
        let times: Vec<D> = self
            .order
            .iter()
            .map(|&k| D::from(measurements[k].time))
            .collect();
        let mut y: Vec<D> = self.x0.iter().map(|&v| D::from(v)).collect();
        let mut output = vec![D::from(0.0); ny];
        let mut row = 0;
        let u: [D; 0] = [];
        Dop853::new(Options::with_tol(self.tol, self.tol))
            .integrate_to_times(
                |t, x: &[D], dx: &mut [D]| problem.dynamics(t, &x[..nx], &u, p, dx),
                D::from(problem.initial_time()),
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

/// The fit statistics of `problem` at the parameters `p` (a solution's, from
/// [`Layout::parameters`](super::Layout::parameters)), re-integrated by DOP853 at `tol`.
///
/// The problem must be a pure estimation problem: measurements, a fixed horizon, no controls
/// and a known initial state (equal initial bounds), so the residuals depend on p alone.
pub fn fit<P: Ocp>(problem: &P, p: &[f64], tol: f64) -> Result<Fit, OcpError> {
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
    if p.len() != problem.num_parameters() || p.is_empty() {
        return Err(invalid(
            problem,
            "one value per parameter (and at least one parameter)",
        ));
    }
    let b = problem.initial_state_bounds();
    if b.lower != b.upper {
        return Err(invalid(
            problem,
            "a known initial state (equal initial bounds)",
        ));
    }
    let mut order: Vec<usize> = (0..measurements.len()).collect();
    order.sort_by(|&a, &c| measurements[a].time.total_cmp(&measurements[c].time));
    let map = Residuals {
        problem,
        x0: b.lower,
        order,
        tol,
        len: measurements.len() * problem.num_outputs(),
    };
    let evaluation = |e: EvalError| OcpError::Problem {
        problem: problem.name(),
        message: e.to_string(),
    };
    let (r, j) = jacobian(&map, p).map_err(evaluation)?;
    let information = j.transpose() * &j;
    let covariance = information.try_inverse().ok_or_else(|| OcpError::Problem {
        problem: problem.name(),
        message: "the parameters are not identifiable from the data (JᵀJ is singular)".into(),
    })?;
    let standard_errors = (0..p.len()).map(|k| covariance[(k, k)].sqrt()).collect();
    let misfit = 0.5 * r.iter().map(|v| v * v).sum::<f64>();
    Ok(Fit {
        residuals: r,
        misfit,
        covariance,
        standard_errors,
    })
}
