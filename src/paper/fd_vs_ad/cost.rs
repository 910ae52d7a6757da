//! The cost of derivatives: the wall time of one evaluation of f and c, one AD gradient, one
//! AD Jacobian, one AD Hessian of the Lagrangian (second order), and one FD pass (gradient
//! and Jacobian together, forward and central, as the solvers' FD mode takes it), for the
//! paper's NLP as N grows.
//!
//! Each time is the median of repeated calls that alternate between two nearby points, so no
//! call is served from the previous one's cache. Run it alone: other work on the machine
//! shows up in the medians.

use super::GaitCase;
use crate::ad::EvalResult;
use crate::ad::fd::Scheme;
use crate::bench::fd::FiniteDifferenceNlp;
use crate::gait::GaitError;
use crate::gait::start::guess;
use crate::nlp::Nlp;
use crate::ocp::Integrator;
use serde::Serialize;
use std::time::Instant;

/// Calls per measurement at least, and the time they should fill at least.
const MIN_CALLS: usize = 3;
const MIN_SECONDS: f64 = 0.2;

/// The median wall times of one case, seconds per call.
#[derive(Debug, Clone, Serialize)]
pub struct CostRow {
    /// The problem.
    pub case: GaitCase,
    /// Variables.
    pub n: usize,
    /// Constraints.
    pub m: usize,
    /// f(x) and c(x).
    pub values: f64,
    /// ∇f by AD.
    pub gradient: f64,
    /// The constraint Jacobian by AD.
    pub jacobian: f64,
    /// ∇²L by AD (second order).
    pub hessian: f64,
    /// ∇f and the Jacobian by forward differences (n + 1 values of f and c).
    pub fd_forward: f64,
    /// ∇f and the Jacobian by central differences (2n values).
    pub fd_central: f64,
}

/// The median time of `call` on the points `xs`, used in turn.
fn median_time(
    xs: &[Vec<f64>; 2],
    mut call: impl FnMut(&[f64]) -> EvalResult<()>,
) -> EvalResult<f64> {
    let mut times = Vec::new();
    let started = Instant::now();
    while times.len() < MIN_CALLS || started.elapsed().as_secs_f64() < MIN_SECONDS {
        let t = Instant::now();
        call(&xs[times.len() % 2])?;
        times.push(t.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    Ok(times[times.len() / 2])
}

/// Times the derivatives of `case` (DOP853 at the paper's 1e-12) at its start guess 0.
pub fn measure(case: &GaitCase) -> Result<CostRow, GaitError> {
    let problem = case.problem()?;
    let nlp = case.nlp(
        Integrator::Dop853 {
            tol: problem.biped.tol,
        },
        &guess(&problem, 0),
    )?;
    let info = nlp.info();
    let x0 = info.start.clone();
    let x1: Vec<f64> = x0.iter().map(|v| v + 1e-7 * v.abs().max(1.0)).collect();
    let xs = [x0, x1];
    let (n, m) = (info.n(), info.m());
    let mut g = vec![0.0; n];
    let mut c = vec![0.0; m];
    let mut j = vec![0.0; nlp.jacobian_pattern().nnz()];
    let mut h = vec![0.0; nlp.hessian_pattern().nnz()];
    let lambda = vec![1.0; m];
    let fd = |scheme: Scheme, g: &mut [f64], j: &mut [f64], x: &[f64]| {
        let fd = FiniteDifferenceNlp::new(&nlp, scheme);
        fd.gradient(x, g)?;
        fd.jacobian(x, j)
    };
    let timed = |r: EvalResult<f64>| {
        r.map_err(|source| GaitError::Evaluation {
            what: "a timed derivative",
            source,
        })
    };
    Ok(CostRow {
        case: *case,
        n,
        m,
        values: timed(median_time(&xs, |x| {
            nlp.objective(x)?;
            nlp.constraints(x, &mut c)
        }))?,
        gradient: timed(median_time(&xs, |x| nlp.gradient(x, &mut g)))?,
        jacobian: timed(median_time(&xs, |x| nlp.jacobian(x, &mut j)))?,
        hessian: timed(median_time(&xs, |x| nlp.hessian(x, 1.0, &lambda, &mut h)))?,
        fd_forward: timed(median_time(&xs, |x| fd(Scheme::Forward, &mut g, &mut j, x)))?,
        fd_central: timed(median_time(&xs, |x| fd(Scheme::Central, &mut g, &mut j, x)))?,
    })
}
