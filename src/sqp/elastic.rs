//! The elastic QP (SNOPT's elastic mode; Gill, Murray & Saunders, SIAM Review 47, 2005,
//! Sec. 6.3), taken when the linearised constraints are inconsistent with the bounds:
//!
//! minimise ½ dᵀB d + gᵀd + w Σᵢ (pᵢ + qᵢ)
//! subject to c_L ≤ c + J d + p − q ≤ c_U,  x_L ≤ x + d ≤ x_U,  p, q ≥ 0.
//!
//! It always has a solution (d = 0 with p, q taking up c's violation is feasible), and for w
//! large it minimises the linearised ℓ1 violation ‖v(c + J d)‖₁ first: the step is that of
//! the ℓ1 penalty function f + w‖v(c)‖₁, and its multipliers satisfy |λ| ≤ w. The QP is a
//! [`QpSubproblem`] on the extended variables (d, p, q), built once when first needed.

use super::qp::{QpData, QpFailure, QpShape, QpSolution, QpSubproblem};
use crate::linsol::Ordering;
use crate::nlp::Bounds;

/// The elastic QP of one NLP.
pub(super) struct ElasticQp {
    n: usize,
    m: usize,
    qp: QpSubproblem,
    jacobian: Vec<f64>,
    diagonal: Vec<f64>,
    gradient: Vec<f64>,
    x: Vec<f64>,
}

/// An elastic step: the QP's solution on d and the linearised violation Σ (p + q) it leaves.
pub(super) struct ElasticStep {
    pub solution: QpSolution,
    pub violation: f64,
}

impl ElasticQp {
    /// The elastic QP of `shape` (`tolerance` and `ordering` as for [`QpSubproblem::new`])
    /// with elastic variables on its first `m` rows (the NLP's; rows beyond them are kept
    /// exact).
    pub fn new(
        shape: &QpShape<'_>,
        m: usize,
        tolerance: f64,
        ordering: Ordering,
    ) -> Result<Self, QpFailure> {
        let n = shape.n;
        let (jr, jc) = shape.jacobian;
        let rows: Vec<usize> = jr.iter().copied().chain(0..m).chain(0..m).collect();
        let cols: Vec<usize> = jc.iter().copied().chain(n..n + 2 * m).collect();
        let xb = shape.variable_bounds;
        let variable_bounds = Bounds {
            lower: xb.lower.iter().copied().chain(vec![0.0; 2 * m]).collect(),
            upper: xb
                .upper
                .iter()
                .copied()
                .chain(vec![f64::INFINITY; 2 * m])
                .collect(),
        };
        let extended = QpShape {
            n: n + 2 * m,
            hessian: shape.hessian,
            jacobian: (&rows, &cols),
            constraint_bounds: shape.constraint_bounds,
            variable_bounds: &variable_bounds,
        };
        let qp = QpSubproblem::new(&extended, tolerance, ordering)?;
        let jacobian = vec![0.0; jr.len()]
            .into_iter()
            .chain(vec![1.0; m])
            .chain(vec![-1.0; m])
            .collect();
        Ok(Self {
            n,
            m,
            qp,
            jacobian,
            diagonal: vec![0.0; n + 2 * m],
            gradient: vec![0.0; n + 2 * m],
            x: vec![0.0; n + 2 * m],
        })
    }

    /// Limits each later solve to `seconds` of wall time.
    pub fn set_time_limit(&mut self, seconds: f64) -> Result<(), QpFailure> {
        self.qp.set_time_limit(seconds)
    }

    /// Solves the elastic QP of `data` with weight `weight` on the elastic variables.
    pub fn solve(&mut self, data: &QpData<'_>, weight: f64) -> Result<ElasticStep, QpFailure> {
        let (n, m) = (self.n, self.m);
        let nnz = data.jacobian.len();
        if nnz + 2 * m != self.jacobian.len() || data.x.len() != n {
            return Err(QpFailure::Data(
                "the elastic QP's data do not fit its shape".into(),
            ));
        }
        self.jacobian[..nnz].copy_from_slice(data.jacobian);
        self.diagonal[..n].copy_from_slice(data.diagonal);
        self.gradient[..n].copy_from_slice(data.gradient);
        self.gradient[n..].fill(weight);
        self.x[..n].copy_from_slice(data.x);
        let extended = QpData {
            hessian: data.hessian,
            diagonal: &self.diagonal,
            gradient: &self.gradient,
            jacobian: &self.jacobian,
            constraints: data.constraints,
            x: &self.x,
        };
        let mut solution = self.qp.solve(&extended)?;
        let violation = solution.step[n..].iter().map(|v| v.max(0.0)).sum();
        solution.step.truncate(n);
        solution.z_lower.truncate(n);
        solution.z_upper.truncate(n);
        Ok(ElasticStep {
            solution,
            violation,
        })
    }
}
