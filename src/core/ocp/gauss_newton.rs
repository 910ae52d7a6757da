//! The Gauss–Newton Hessian for estimation problems: the Lagrangian Hessian replaced by
//! σ Σ_s J_sᵀJ_s, J_s the exact Jacobian of the weighted residuals r_s of segment s of the
//! trajectory over the variables they depend on.
//!
//! A segment is the whole horizon for single shooting (its residuals depend on the initial
//! state and p) and one interval for multiple shooting (on that interval's node state and p).
//! The curvature of the residuals themselves, of any running or terminal cost and of the
//! constraints is left out (the constrained Gauss–Newton method, Bock 1983): the Hessian is
//! positive semidefinite, costs one first-order pass per segment instead of a second-order one,
//! and is close to the exact one when the residuals are small at the solution.

use crate::ad::{EvalResult, SparsityPattern, jacobian};
use crate::nlp::{Model, Nlp, ProblemInfo};

use super::error::OcpError;
use super::estimate::Residuals;
use super::model::OcpModel;
use super::nlp::OcpNlp;
use super::problem::{Horizon, Ocp};
use super::transcription::{Integrator, Method};

/// An estimation problem's NLP ([`OcpNlp`]) with the Gauss–Newton Hessian.
///
/// Single or multiple shooting of a problem with measurements, a fixed horizon and no controls.
/// The residual Jacobians are taken through DOP853 at the transcription's tolerance (10⁻¹⁰
/// for RK4 transcriptions).
pub struct GaussNewtonNlp {
    nlp: OcpNlp,
    segments: Vec<Segment>,
    /// 0 … n_x − 1: every entry of a segment's start state is in θ.
    states: Vec<usize>,
    tol: f64,
}

/// The measurements of one segment and where its Jacobian goes.
struct Segment {
    t0: f64,
    /// Measurement indices by increasing time.
    order: Vec<usize>,
    /// The variables of θ = (state at t0, p), in order.
    variables: Vec<usize>,
    /// For each pair (a, b), b ≤ a, row by row, the Hessian entry of
    /// (variables[a], variables[b]) in the lower triangle.
    positions: Vec<usize>,
}

fn unsupported(model: &OcpModel, what: &str) -> OcpError {
    OcpError::Transcription(
        model.problem().name(),
        format!("the Gauss–Newton Hessian needs {what}"),
    )
}

impl GaussNewtonNlp {
    /// The NLP of `model` with the Gauss–Newton Hessian; errors name what the problem lacks.
    pub fn new(model: OcpModel) -> Result<Self, OcpError> {
        let problem = model.problem();
        if problem.measurements().is_empty() {
            return Err(unsupported(&model, "measurements"));
        }
        if problem.num_controls() > 0 {
            return Err(unsupported(&model, "a problem without controls"));
        }
        if !matches!(problem.horizon(), Horizon::Fixed(_)) {
            return Err(unsupported(&model, "a fixed horizon"));
        }
        let integrator = match model.transcription().method {
            Method::SingleShooting(i) | Method::MultipleShooting(i) => i,
            Method::Collocation { .. } => {
                return Err(unsupported(&model, "single or multiple shooting"));
            }
        };
        let tol = match integrator {
            Integrator::Dop853 { tol } => tol,
            Integrator::Rk4 { .. } => 1e-10,
        };
        let nlp = OcpNlp::new(model)?;
        let segments = segments(nlp.model(), nlp.hessian_pattern())?;
        let states = (0..nlp.model().problem().num_states()).collect();
        Ok(Self {
            nlp,
            segments,
            states,
            tol,
        })
    }

    /// The transcribed problem.
    pub fn model(&self) -> &OcpModel {
        self.nlp.model()
    }
}

/// The segments of `model`: the whole horizon for single shooting, else every interval with
/// measurements.
fn segments(model: &OcpModel, pattern: &SparsityPattern) -> Result<Vec<Segment>, OcpError> {
    let layout = model.layout();
    let grid = model.grid();
    let times = model.node_times(&model.start());
    let by_time = |mut order: Vec<usize>| {
        order.sort_by(|&a, &b| {
            grid.measurements[a]
                .time
                .total_cmp(&grid.measurements[b].time)
        });
        order
    };
    let mut segments = Vec::new();
    let nodes = if layout.node_states {
        (0..layout.intervals).collect()
    } else {
        vec![0]
    };
    for i in nodes {
        let order: Vec<usize> = if layout.node_states {
            grid.measured[i].iter().map(|&(_, k)| k).collect()
        } else {
            (0..grid.measurements.len()).collect()
        };
        if order.is_empty() {
            continue;
        }
        let variables: Vec<usize> = layout.state(i).chain(layout.parameters()).collect();
        let mut positions = Vec::new();
        for (a, &va) in variables.iter().enumerate() {
            for &vb in &variables[..=a] {
                let (r, c) = (va.max(vb), va.min(vb));
                let position = pattern.find(r, c).ok_or_else(|| {
                    unsupported(model, "a Hessian pattern that holds the residuals' blocks")
                })?;
                positions.push(position);
            }
        }
        segments.push(Segment {
            t0: times[i],
            order: by_time(order),
            variables,
            positions,
        });
    }
    Ok(segments)
}

impl Nlp for GaussNewtonNlp {
    fn info(&self) -> &ProblemInfo {
        self.nlp.info()
    }
    fn objective(&self, x: &[f64]) -> EvalResult<f64> {
        self.nlp.objective(x)
    }
    fn gradient(&self, x: &[f64], g: &mut [f64]) -> EvalResult<()> {
        self.nlp.gradient(x, g)
    }
    fn constraints(&self, x: &[f64], c: &mut [f64]) -> EvalResult<()> {
        self.nlp.constraints(x, c)
    }
    fn jacobian_pattern(&self) -> &SparsityPattern {
        self.nlp.jacobian_pattern()
    }
    fn jacobian(&self, x: &[f64], values: &mut [f64]) -> EvalResult<()> {
        self.nlp.jacobian(x, values)
    }
    fn hessian_pattern(&self) -> &SparsityPattern {
        self.nlp.hessian_pattern()
    }
    /// σ Σ_s J_sᵀJ_s; λ does not enter.
    fn hessian(
        &self,
        x: &[f64],
        sigma: f64,
        _lambda: &[f64],
        values: &mut [f64],
    ) -> EvalResult<()> {
        values.fill(0.0);
        let model = self.model();
        let nx = self.states.len();
        for segment in &self.segments {
            let theta: Vec<f64> = segment.variables.iter().map(|&j| x[j]).collect();
            let map = Residuals {
                problem: model.problem(),
                measurements: &model.grid().measurements,
                t0: segment.t0,
                x0: theta[..nx].to_vec(),
                free: &self.states,
                order: &segment.order,
                tol: self.tol,
            };
            let (_, j) = jacobian(&map, &theta)?;
            let mut position = segment.positions.iter();
            for a in 0..theta.len() {
                for b in 0..=a {
                    let entry = j.column(a).dot(&j.column(b));
                    values[*position.next().expect("one position per pair")] += sigma * entry;
                }
            }
        }
        Ok(())
    }
}
