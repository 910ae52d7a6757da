//! Derivative accuracy: forward and central differences against AD for the gradient and the
//! constraint Jacobian, over a sweep of FD steps, through DOP853 at several tolerances and
//! through fixed-step RK4.
//!
//! The differences are those the solvers' FD mode takes ([`FiniteDifferenceNlp`]): relative
//! step h, variable i stepped by h·max(1, |x_i|), inside the bounds. Errors are normwise:
//! ‖FD − AD‖_max / ‖AD‖_max over the gradient, and over the Jacobian's entries.
//!
//! Why an adaptive integrator matters: DOP853 chooses its steps from error estimates of the
//! values it integrates, so a perturbed input changes the step sequence, and the computed f(x)
//! is not the smooth function AD differentiates. Forward differences err by about
//! h s_i|∂²f/∂x_i²|/2 + 2ε_i/(h s_i), with ε_i the noise of f along x_i (measured,
//! [`crate::ad::noise`]); where the computed f also depends on x through the step sequence,
//! the difference quotients settle on a derivative AD does not have, and the theory does not
//! explain the sweep ([`AccuracyRun::explained`]). AD differentiates the discrete scheme on
//! the step sequence of the unperturbed solve: it has no step, and its error is the
//! integration error's, measured against a tighter reference integration. Fixed-step RK4
//! computes a smooth function of x (noise at rounding level), the control experiment.

use super::GaitCase;
use crate::ad::fd::Scheme;
use crate::ad::{EvalResult, noise};
use crate::bench::fd::FiniteDifferenceNlp;
use crate::gait::{GaitError, NodeTrajectory};
use crate::nlp::Nlp;
use crate::ocp::Integrator;
use serde::Serialize;

/// DOP853 tolerance of the reference derivatives AD errors are measured against.
pub const REFERENCE_TOL: f64 = 1e-13;
/// Spacings (relative, like an FD step) of the samples the noise of f is estimated from, tried
/// in turn.
pub const NOISE_SPACINGS: [f64; 3] = [1e-9, 1e-7, 1e-5];
/// Observed over predicted smallest forward gradient error for the theory to explain a sweep:
/// the model's rounding term is a bound (2ε_i/h), so the observed error lies at or below it,
/// and within a factor 3 above it for the noise estimate's own error.
pub const EXPLAINED_BAND: (f64, f64) = (0.2, 3.0);
/// Samples of f on the line the noise is estimated from.
const NOISE_SAMPLES: usize = 13;

/// Where the derivatives are compared.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Point {
    /// Start guess 0.
    Start,
    /// The AD optimum (IPM, exact Hessian, DOP853 at 1e-12) from start guess 0.
    Optimum,
}

/// How the step is integrated.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Integration {
    /// Adaptive DOP853 at this tolerance.
    Dop853 {
        /// Relative and absolute tolerance.
        tol: f64,
    },
    /// Classical RK4, fixed steps.
    Rk4 {
        /// Steps per interval.
        steps: usize,
    },
}

impl Integration {
    fn integrator(self) -> Integrator {
        match self {
            Self::Dop853 { tol } => Integrator::Dop853 { tol },
            Self::Rk4 { steps } => Integrator::Rk4 { steps },
        }
    }

    /// `DOP853 1e-6`, `RK4 ×8`.
    pub fn label(self) -> String {
        match self {
            Self::Dop853 { tol } => format!("DOP853 {tol:e}"),
            Self::Rk4 { steps } => format!("RK4 ×{steps}"),
        }
    }
}

/// Normwise relative errors of the gradient and of the Jacobian.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Errors {
    /// ‖Δ∇f‖_max / ‖∇f‖_max.
    pub gradient: f64,
    /// ‖ΔJ‖_max / ‖J‖_max.
    pub jacobian: f64,
}

/// FD errors at one step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StepErrors {
    /// Relative step h.
    pub h: f64,
    /// Forward differences (NaN where an evaluation failed).
    pub forward: Errors,
    /// Central differences.
    pub central: Errors,
    /// The forward gradient error theory predicts at h (see [`Theory`]).
    pub forward_gradient_theory: f64,
}

/// The forward-difference error model of the gradient, from independent measurements:
/// e(h) = max_i (h s_i |∂²f/∂x_i²| / 2 + 2 ε_i / (h s_i)) / ‖∇f‖_max, with s_i = max(1, |x_i|),
/// the curvature from the AD Hessian and ε_i the measured noise of f along x_i.
#[derive(Debug, Clone, Serialize)]
pub struct Theory {
    /// ε_i / |f| per variable (`None` where it could not be estimated; left out of e(h)).
    pub relative_noise: Vec<Option<f64>>,
    /// The largest ε_i / |f|.
    pub max_relative_noise: f64,
    /// The median ε_i / |f| of the variables where it was estimated.
    pub median_relative_noise: f64,
    /// s_i |∂²f/∂x_i²| / 2 / ‖∇f‖_max per variable: the truncation slopes.
    pub truncation: Vec<f64>,
}

impl Theory {
    fn new(
        noise: &[Option<f64>],
        x: &[f64],
        curvature: &[f64],
        objective: f64,
        scale: f64,
    ) -> Self {
        let relative_noise: Vec<Option<f64>> = noise
            .iter()
            .map(|e| e.map(|e| e / objective.abs()))
            .collect();
        let mut known: Vec<f64> = relative_noise.iter().flatten().copied().collect();
        known.sort_by(f64::total_cmp);
        Self {
            max_relative_noise: known.last().copied().unwrap_or(f64::NAN),
            median_relative_noise: known.get(known.len() / 2).copied().unwrap_or(f64::NAN),
            relative_noise,
            truncation: x
                .iter()
                .zip(curvature)
                .map(|(xi, c)| 0.5 * xi.abs().max(1.0) * c.abs() / scale)
                .collect(),
        }
    }

    /// The predicted forward gradient error at relative step h; `objective` and `scale`
    /// (‖∇f‖_max) as given to [`Theory::new`].
    pub fn forward_gradient(&self, x: &[f64], objective: f64, scale: f64, h: f64) -> f64 {
        x.iter()
            .zip(&self.truncation)
            .zip(&self.relative_noise)
            .map(|((&xi, &t), e)| {
                let s = xi.abs().max(1.0);
                let noise = e.map_or(0.0, |e| e * objective.abs() / scale);
                t * h + 2.0 * noise / (h * s)
            })
            .fold(0.0, f64::max)
    }
}

/// The smallest error of one sweep and its step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Best {
    /// Step.
    pub h: f64,
    /// Error.
    pub error: f64,
}

/// One accuracy experiment: a problem, a point and an integration.
#[derive(Debug, Clone, Serialize)]
pub struct AccuracyRun {
    /// The problem.
    pub case: GaitCase,
    /// The point.
    pub point: Point,
    /// The integration.
    pub integration: Integration,
    /// `integration` as text.
    pub label: String,
    /// Variables.
    pub n: usize,
    /// Constraints.
    pub m: usize,
    /// f at the point.
    pub objective: f64,
    /// The sweep, largest step first.
    pub sweep: Vec<StepErrors>,
    /// AD's error against AD through DOP853 at [`REFERENCE_TOL`].
    pub ad_error: Errors,
    /// The forward-difference error model.
    pub theory: Theory,
    /// Smallest forward gradient error.
    pub best_forward_gradient: Best,
    /// Smallest central gradient error.
    pub best_central_gradient: Best,
    /// Smallest forward Jacobian error.
    pub best_forward_jacobian: Best,
    /// Smallest central Jacobian error.
    pub best_central_jacobian: Best,
    /// The smallest forward gradient error the theory predicts on the sweep's steps.
    pub predicted_best_forward_gradient: Best,
    /// The theory explains the sweep: the smallest forward gradient error lies within
    /// [`EXPLAINED_BAND`] of the predicted one. When it does not, truncation and noise do not
    /// account for the FD error: FD and AD differentiate different functions there.
    pub explained: bool,
}

/// First derivatives at a point.
struct Exact {
    gradient: Vec<f64>,
    jacobian: Vec<f64>,
}

fn exact(nlp: &dyn Nlp, x: &[f64]) -> EvalResult<Exact> {
    let mut gradient = vec![0.0; x.len()];
    nlp.gradient(x, &mut gradient)?;
    let mut jacobian = vec![0.0; nlp.jacobian_pattern().nnz()];
    nlp.jacobian(x, &mut jacobian)?;
    Ok(Exact { gradient, jacobian })
}

/// ‖a − b‖_max / ‖b‖_max.
fn relative(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let diff = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    if scale > 0.0 { diff / scale } else { diff }
}

fn errors(a: &Exact, b: &Exact) -> Errors {
    Errors {
        gradient: relative(&a.gradient, &b.gradient),
        jacobian: relative(&a.jacobian, &b.jacobian),
    }
}

/// FD errors of `scheme` at step h (NaN when an evaluation failed).
fn fd_errors(nlp: &dyn Nlp, x: &[f64], ad: &Exact, scheme: Scheme, h: f64) -> Errors {
    let fd = FiniteDifferenceNlp::with_step(nlp, scheme, h);
    match exact(&fd, x) {
        Ok(d) => errors(&d, ad),
        Err(_) => Errors {
            gradient: f64::NAN,
            jacobian: f64::NAN,
        },
    }
}

/// The noise ε_i of f along each coordinate: 13 samples of f(x + t e_i) spaced δ·max(1, |x_i|)
/// apart, with δ = 1e-5, or 1e-7 and then 1e-9 when the smooth part does not cancel at the
/// wider spacing (`None` when no spacing gives an estimate, or f cannot be evaluated there).
fn coordinate_noise(nlp: &dyn Nlp, x: &[f64]) -> Vec<Option<f64>> {
    let centre = (NOISE_SAMPLES / 2) as f64;
    let along = |i: usize, spacing: f64| -> Option<f64> {
        let mut y = x.to_vec();
        let values: Option<Vec<f64>> = (0..NOISE_SAMPLES)
            .map(|k| {
                y[i] = x[i] + (k as f64 - centre) * spacing * x[i].abs().max(1.0);
                nlp.objective(&y).ok()
            })
            .collect();
        noise::noise_level(&values?)
    };
    (0..x.len())
        .map(|i| NOISE_SPACINGS.iter().find_map(|&d| along(i, d)))
        .collect()
}

/// The diagonal of ∇²f (AD, second order).
fn curvature(nlp: &dyn Nlp, x: &[f64]) -> EvalResult<Vec<f64>> {
    let pattern = nlp.hessian_pattern();
    let mut values = vec![0.0; pattern.nnz()];
    nlp.hessian(x, 1.0, &vec![0.0; nlp.info().m()], &mut values)?;
    let mut diagonal = vec![0.0; x.len()];
    for ((i, j), v) in pattern.entries().zip(values) {
        if i == j {
            diagonal[i] += v;
        }
    }
    Ok(diagonal)
}

fn best(sweep: &[StepErrors], pick: impl Fn(&StepErrors) -> f64) -> Best {
    sweep
        .iter()
        .map(|s| Best {
            h: s.h,
            error: pick(s),
        })
        .filter(|b| b.error.is_finite())
        .min_by(|a, b| a.error.total_cmp(&b.error))
        .unwrap_or(Best {
            h: f64::NAN,
            error: f64::NAN,
        })
}

fn evaluation(what: &'static str) -> impl FnOnce(crate::ad::EvalError) -> GaitError {
    move |source| GaitError::Evaluation { what, source }
}

/// The accuracy experiments of `case` at `point` (the node trajectory `nodes`), one per
/// integration, over the relative steps `steps`.
pub fn run_case(
    case: &GaitCase,
    point: Point,
    nodes: &NodeTrajectory<f64>,
    integrations: &[Integration],
    steps: &[f64],
) -> Result<Vec<AccuracyRun>, GaitError> {
    let reference_nlp = case.nlp(Integrator::Dop853 { tol: REFERENCE_TOL }, nodes)?;
    let x = reference_nlp.info().start.clone();
    let reference = exact(&reference_nlp, &x).map_err(evaluation("the reference derivatives"))?;
    integrations
        .iter()
        .map(|&integration| {
            let nlp = case.nlp(integration.integrator(), nodes)?;
            let ad = exact(&nlp, &x).map_err(evaluation("the AD derivatives"))?;
            let objective = nlp.objective(&x).map_err(evaluation("the objective"))?;
            let gradient_norm = ad.gradient.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let curvature = curvature(&nlp, &x).map_err(evaluation("the AD Hessian"))?;
            let noise = coordinate_noise(&nlp, &x);
            let theory = Theory::new(&noise, &x, &curvature, objective, gradient_norm);
            let sweep: Vec<StepErrors> = steps
                .iter()
                .map(|&h| StepErrors {
                    h,
                    forward: fd_errors(&nlp, &x, &ad, Scheme::Forward, h),
                    central: fd_errors(&nlp, &x, &ad, Scheme::Central, h),
                    forward_gradient_theory: theory.forward_gradient(
                        &x,
                        objective,
                        gradient_norm,
                        h,
                    ),
                })
                .collect();
            let predicted = best(&sweep, |s| s.forward_gradient_theory);
            let best_forward_gradient = best(&sweep, |s| s.forward.gradient);
            let ratio = best_forward_gradient.error / predicted.error;
            Ok(AccuracyRun {
                case: *case,
                point,
                integration,
                label: integration.label(),
                n: x.len(),
                m: nlp.info().m(),
                objective,
                ad_error: errors(&ad, &reference),
                theory,
                best_forward_gradient,
                explained: (EXPLAINED_BAND.0..=EXPLAINED_BAND.1).contains(&ratio),
                best_central_gradient: best(&sweep, |s| s.central.gradient),
                best_forward_jacobian: best(&sweep, |s| s.forward.jacobian),
                best_central_jacobian: best(&sweep, |s| s.central.jacobian),
                predicted_best_forward_gradient: predicted,
                sweep,
            })
        })
        .collect()
}
