//! The QP's solution made exact on its active face: clarabel, an interior-point method, ends
//! a few orders of magnitude from the QP's optimum (its tolerances are relative, and on a
//! badly scaled QP it may stop with `InsufficientProgress` before them), and an SQP that
//! takes such a step sees its dual infeasibility stall at the QP's inaccuracy. The active
//! set of clarabel's approximate solution is nearly always the optimal one, and on it the QP
//! is an equality-constrained QP: one solve of its KKT system
//!
//! ```text
//! [ P    A_Sᵀ ] [ d   ]   [ −q  ]
//! [ A_S  0    ] [ z_S ] = [ b_S ]
//! ```
//!
//! (clarabel's form min ½dᵀPd + qᵀd s.t. A d + s = b, s ∈ {0}ᵉ × ℝ₊; S the equality rows and
//! the inequality rows whose dual exceeds their slack, z_k > s_k) gives the QP's solution to
//! machine precision if S is right. Whether it is is checked, not assumed: the polished point
//! is kept only if it satisfies the inactive rows and its inequality multipliers are ≥ 0, and
//! then it is a KKT point of a convex QP, so its minimiser (the active-set refinement of
//! approximate QP solutions; e.g. the solution polishing of OSQP, Stellato et al. 2020).
//!
//! The KKT matrix is factorised by `linsol` regularised to quasi-definite form, ±ε on the
//! two diagonal blocks, and the solve refined against the unregularised matrix; a singular
//! face (dependent active rows) shows as a refinement that does not converge, and then the
//! polish is declined.

use super::point::max_abs;
use crate::linsol::{FaerLdlt, SymmetricPattern, SymmetricSolver, refine_from};

/// ε of the regularised factorisation, relative to max(1, the largest entry of P and A).
const REGULARIZATION: f64 = 1e-10;
/// The refined solve's residual ratio below which refinement stops: below rounding, so it
/// runs until a step no longer reduces the residual.
const RESIDUAL: f64 = 1e-17;
/// The residual ratio the refined solve must reach for the face to count as nonsingular.
const NONSINGULAR: f64 = 1e-10;
/// Refinement steps against the unregularised matrix.
const REFINEMENT_STEPS: usize = 10;
/// Violation of an inactive row, relative to 1 + |b_k|, and of a multiplier's sign, relative
/// to 1 + ‖z‖∞, that a polished point may have.
const FEASIBILITY: f64 = 1e-9;

/// A matrix in compressed-column form (clarabel's layout), read only.
#[derive(Clone, Copy)]
pub(super) struct Columns<'a> {
    pub colptr: &'a [usize],
    pub rowval: &'a [usize],
    pub values: &'a [f64],
}

impl Columns<'_> {
    /// (row, column, value) of every stored entry.
    fn entries(&self) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
        (0..self.colptr.len() - 1).flat_map(move |j| {
            (self.colptr[j]..self.colptr[j + 1]).map(move |k| (self.rowval[k], j, self.values[k]))
        })
    }

    fn max_abs(&self) -> f64 {
        max_abs(self.values)
    }
}

/// One QP in clarabel's form: P (upper triangle, n × n), q, A (rows × n), b, the first
/// `equalities` rows in the zero cone and the rest in the non-negative cone.
pub(super) struct ConicQp<'a> {
    pub p: Columns<'a>,
    pub q: &'a [f64],
    pub a: Columns<'a>,
    pub b: &'a [f64],
    pub equalities: usize,
}

impl ConicQp<'_> {
    /// ½dᵀPd + qᵀd.
    pub fn objective(&self, d: &[f64]) -> f64 {
        let quadratic: f64 = self
            .p
            .entries()
            .map(|(r, c, v)| {
                if r == c {
                    0.5 * v * d[r] * d[r]
                } else {
                    v * d[r] * d[c]
                }
            })
            .sum();
        quadratic + self.q.iter().zip(d).map(|(q, d)| q * d).sum::<f64>()
    }

    /// The rows' slacks b − A d.
    fn slack(&self, d: &[f64]) -> Vec<f64> {
        let mut slack = self.b.to_vec();
        for (k, j, v) in self.a.entries() {
            slack[k] -= v * d[j];
        }
        slack
    }

    /// The KKT error of (d, z): the largest of the stationarity residual
    /// ‖P d + q + Aᵀz‖∞, the rows' violations, the duals' sign violations and the
    /// complementarity products |z_k (b − A d)_k|. It ranks two solutions of the same QP.
    pub fn kkt_error(&self, d: &[f64], z: &[f64]) -> f64 {
        let mut stationarity = self.q.to_vec();
        for (r, c, v) in self.p.entries() {
            stationarity[r] += v * d[c];
            if r != c {
                stationarity[c] += v * d[r];
            }
        }
        for (k, j, v) in self.a.entries() {
            stationarity[j] += v * z[k];
        }
        let slack = self.slack(d);
        let mut error = max_abs(&stationarity);
        for (k, (&sk, &zk)) in slack.iter().zip(z).enumerate() {
            let row = if k < self.equalities {
                sk.abs()
            } else {
                (-sk).max(-zk).max((sk * zk).abs())
            };
            error = error.max(row);
        }
        error
    }
}

/// A polished solution: the primal d and the duals z of every row (0 off the active set).
pub(super) struct Polished {
    pub x: Vec<f64>,
    pub z: Vec<f64>,
}

/// The face's KKT system: its pattern and a factorisation, kept while the active set stays.
struct Face {
    active: Vec<usize>,
    pattern: SymmetricPattern,
    solver: FaerLdlt,
}

/// Polishes QP solutions; keeps the last active face's symbolic analysis.
#[derive(Default)]
pub(super) struct Polisher {
    face: Option<Face>,
}

impl Polisher {
    /// The exact solution of `qp` on the active set of clarabel's approximate solution
    /// (slacks `s`, duals `z`), or `None` if that set is not the optimal one or its face is
    /// singular.
    pub fn polish(&mut self, qp: &ConicQp<'_>, s: &[f64], z: &[f64]) -> Option<Polished> {
        let n = qp.q.len();
        let active: Vec<usize> = (0..qp.b.len())
            .filter(|&k| k < qp.equalities || z[k] > s[k])
            .collect();
        let face = self.face_of(qp, active)?;
        let scale = qp.p.max_abs().max(qp.a.max_abs()).max(1.0);
        let (regularized, exact) = face_values(qp, &face.active, REGULARIZATION * scale);
        let inertia = face.solver.factor(&regularized).ok()?;
        if !inertia.is(n, face.active.len()) {
            return None;
        }
        let rhs: Vec<f64> =
            qp.q.iter()
                .map(|q| -q)
                .chain(face.active.iter().map(|&k| qp.b[k]))
                .collect();
        let mut solution = rhs.clone();
        face.solver.solve(&mut solution).ok()?;
        let refined = refine_from(
            &mut face.solver,
            &face.pattern,
            &exact,
            &rhs,
            &mut solution,
            REFINEMENT_STEPS,
            RESIDUAL,
        )
        .ok()?;
        if refined.ratio > NONSINGULAR {
            return None;
        }
        let mut duals = vec![0.0; qp.b.len()];
        for (&k, &y) in face.active.iter().zip(&solution[n..]) {
            duals[k] = y;
        }
        solution.truncate(n);
        is_optimal(qp, &solution, &mut duals).then_some(Polished {
            x: solution,
            z: duals,
        })
    }

    /// The face of `active`: the last one if the set is the same, else a new analysis.
    fn face_of(&mut self, qp: &ConicQp<'_>, active: Vec<usize>) -> Option<&mut Face> {
        if self.face.as_ref().is_none_or(|f| f.active != active) {
            self.face = None;
            let pattern = face_pattern(qp, &active);
            let mut solver = FaerLdlt::new();
            solver.analyze(&pattern).ok()?;
            self.face = Some(Face {
                active,
                pattern,
                solver,
            });
        }
        self.face.as_mut()
    }
}

/// The lower triangle of the face's KKT matrix: P's entries (transposed), the diagonal of
/// the first block, the active rows of A below it, and the diagonal of the second block.
fn face_pattern(qp: &ConicQp<'_>, active: &[usize]) -> SymmetricPattern {
    let n = qp.q.len();
    let mut rows = Vec::new();
    let mut cols = Vec::new();
    for (r, c, _) in qp.p.entries() {
        rows.push(c);
        cols.push(r);
    }
    rows.extend(0..n);
    cols.extend(0..n);
    let position = positions(qp.b.len(), active);
    for (k, j, _) in qp.a.entries() {
        if let Some(i) = position[k] {
            rows.push(n + i);
            cols.push(j);
        }
    }
    rows.extend(n..n + active.len());
    cols.extend(n..n + active.len());
    SymmetricPattern::new(n + active.len(), rows, cols)
}

/// The face's values in [`face_pattern`]'s order, regularised by ±ε and exact.
fn face_values(qp: &ConicQp<'_>, active: &[usize], epsilon: f64) -> (Vec<f64>, Vec<f64>) {
    let n = qp.q.len();
    let position = positions(qp.b.len(), active);
    let mut exact: Vec<f64> = qp.p.entries().map(|(_, _, v)| v).collect();
    let p_entries = exact.len();
    exact.extend(std::iter::repeat_n(0.0, n));
    exact.extend(
        qp.a.entries()
            .filter(|&(k, _, _)| position[k].is_some())
            .map(|(_, _, v)| v),
    );
    let a_end = exact.len();
    exact.extend(std::iter::repeat_n(0.0, active.len()));
    let mut regularized = exact.clone();
    regularized[p_entries..p_entries + n].fill(epsilon);
    regularized[a_end..].fill(-epsilon);
    (regularized, exact)
}

/// `position[k]`: row k's place in the active set.
fn positions(rows: usize, active: &[usize]) -> Vec<Option<usize>> {
    let mut position = vec![None; rows];
    for (i, &k) in active.iter().enumerate() {
        position[k] = Some(i);
    }
    position
}

/// Whether (d, z) is optimal for the convex QP: every row's slack b − A d is ≥ 0 and every
/// inequality dual ≥ 0, up to [`FEASIBILITY`] (stationarity and the active rows hold by
/// construction). Duals within the tolerance below 0 are set to 0.
fn is_optimal(qp: &ConicQp<'_>, d: &[f64], z: &mut [f64]) -> bool {
    let slack = qp.slack(d);
    let primal = (qp.equalities..qp.b.len())
        .all(|k| z[k] != 0.0 || slack[k] >= -FEASIBILITY * (1.0 + qp.b[k].abs()));
    let z_scale = 1.0 + max_abs(z);
    let dual = z[qp.equalities..]
        .iter()
        .all(|&zk| zk >= -FEASIBILITY * z_scale);
    for zk in &mut z[qp.equalities..] {
        *zk = zk.max(0.0);
    }
    primal && dual
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A compressed-column matrix owned by a test.
    struct Owned {
        colptr: Vec<usize>,
        rowval: Vec<usize>,
        values: Vec<f64>,
    }

    impl Owned {
        fn columns(&self) -> Columns<'_> {
            Columns {
                colptr: &self.colptr,
                rowval: &self.rowval,
                values: &self.values,
            }
        }
    }

    /// The 2 × 2 identity.
    fn identity() -> Owned {
        Owned {
            colptr: vec![0, 1, 2],
            rowval: vec![0, 1],
            values: vec![1.0, 1.0],
        }
    }

    #[test]
    fn the_right_active_set_gives_the_exact_solution_and_a_wrong_one_is_declined() {
        // min ½(d₀² + d₁²) − d₀ − d₁ s.t. d₀ + d₁ ≤ 1 (row 0), d₀ ≤ 0.2 (row 1).
        // Stationarity: d₀ − 1 + z₀ + z₁ = 0, d₁ − 1 + z₀ = 0. With both rows active,
        // d = (0.2, 0.8): z₀ = 0.2, z₁ = 0.6. Both ≥ 0, so this is the optimum.
        let p = identity();
        let a = Owned {
            colptr: vec![0, 2, 3],
            rowval: vec![0, 1, 0],
            values: vec![1.0, 1.0, 1.0],
        };
        let qp = ConicQp {
            p: p.columns(),
            q: &[-1.0, -1.0],
            a: a.columns(),
            b: &[1.0, 0.2],
            equalities: 0,
        };
        let mut polisher = Polisher::default();
        // An approximate interior solution that marks both rows active (z > s).
        let polished = polisher
            .polish(&qp, &[1e-6, 1e-6], &[0.2, 0.6])
            .expect("the right active set is kept");
        let x = polished.x.iter().zip([0.2, 0.8]);
        let z = polished.z.iter().zip([0.2, 0.6]);
        for (got, want) in x.chain(z) {
            assert!(
                (got - want).abs() < 1e-14,
                "{:?} {:?}",
                polished.x,
                polished.z
            );
        }
        assert!(qp.kkt_error(&polished.x, &polished.z) < 1e-14);
        // Row 0 alone active: d = (0.5, 0.5) violates row 1 (0.5 > 0.2): declined.
        assert!(polisher.polish(&qp, &[1e-6, 1.0], &[0.5, 0.0]).is_none());
        // Nothing active: d = (1, 1) violates both.
        assert!(polisher.polish(&qp, &[1.0, 1.0], &[0.0, 0.0]).is_none());
        // Row 1 active when the optimum leaves it inactive (b₁ = 2): d = (2, −1) would need
        // z₁ = −3 < 0, so the set is declined.
        let loose = ConicQp {
            b: &[1.0, 2.0],
            ..qp
        };
        assert!(
            polisher
                .polish(&loose, &[1e-6, 1e-6], &[0.5, 0.1])
                .is_none()
        );
    }

    #[test]
    fn dependent_active_rows_are_declined() {
        // The row d₀ + d₁ twice as equalities with inconsistent right-hand sides 1 and 2.
        let p = identity();
        let a = Owned {
            colptr: vec![0, 2, 4],
            rowval: vec![0, 1, 0, 1],
            values: vec![1.0; 4],
        };
        let qp = ConicQp {
            p: p.columns(),
            q: &[0.0, 0.0],
            a: a.columns(),
            b: &[1.0, 2.0],
            equalities: 2,
        };
        assert!(
            Polisher::default()
                .polish(&qp, &[0.0, 0.0], &[0.0, 0.0])
                .is_none()
        );
    }
}
