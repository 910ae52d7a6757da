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
//! face (dependent active rows) shows as a refinement that does not converge, or as active
//! rows left unmet, and then the polish is declined.
//!
//! The same face also solves the next QP outright once the active set has settled, or
//! after a few primal-dual active-set changes of it ([`Polisher::solve_on_last_face`]):
//! there P is the exact Hessian, and the inertia of the face's KKT matrix, not convexity,
//! tells whether the point is a minimiser.

use super::point::max_abs;
use crate::linsol::{FaerLdlt, Ordering, SymmetricPattern, SymmetricSolver, refine_from};
use crate::solve::Settings;

/// ε of the regularised factorisation, relative to max(1, the largest entry of P and A).
const REGULARIZATION: f64 = 1e-10;
/// The refined solve's residual ratio below which refinement stops: below rounding, so it
/// runs until a step no longer reduces the residual.
const RESIDUAL: f64 = 1e-17;
/// The backward error ‖r‖∞ / (‖K‖∞ min(‖x‖∞, [`MAX_GROWTH`] ‖b‖∞) + ‖b‖∞) the refined
/// solve must reach for the face to count as nonsingular. Relative to ‖K‖∞, as rounding
/// is: on pinene and rocket, whose KKT entries reach 10⁶ and more, the residual relative to
/// ‖x‖ + ‖b‖ alone stayed near 10⁻⁴ on faces that were right.
const NONSINGULAR: f64 = 1e-10;
/// The cap on ‖x‖∞ relative to ‖b‖∞ in [`NONSINGULAR`]'s test, as [`crate::linsol`]'s
/// residual ratio has it: a solution blown up by a singular face must not hide its residual.
const MAX_GROWTH: f64 = 1e6;
/// Refinement steps against the unregularised matrix.
const REFINEMENT_STEPS: usize = 10;
/// Violation of an inactive row, relative to 1 + |b_k|, and of a multiplier's sign, relative
/// to 1 + ‖z‖∞, that a polished point may have.
const FEASIBILITY: f64 = 1e-9;
/// The violation of a row, relative to 1 + |b_k|, that a solution on the last face
/// ([`Polisher::solve_on_last_face`]) may have: rounding only. An inactive row the step
/// violates belongs on the face, and [`next_face`] puts it there.
const FACE_FEASIBILITY: f64 = 1e-13;
/// The changes of face [`Polisher::solve_on_last_face`] makes before it leaves the QP to
/// clarabel.
const FACE_CHANGES: usize = 8;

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
    /// The fill-reducing ordering of each face's factorisation.
    ordering: Ordering,
    face: Option<Face>,
    /// The shift δ of the last solve on the last face ([`Polisher::solve_on_last_face`]).
    last_shift: f64,
}

impl Polisher {
    /// A polisher whose faces are factorised with the fill-reducing `ordering`.
    pub fn new(ordering: Ordering) -> Self {
        Self {
            ordering,
            ..Self::default()
        }
    }

    /// The exact solution of `qp` on the active set of clarabel's approximate solution
    /// (slacks `s`, duals `z`), or `None` if that set is not the optimal one or its face is
    /// singular.
    pub fn polish(&mut self, qp: &ConicQp<'_>, s: &[f64], z: &[f64]) -> Option<Polished> {
        let active: Vec<usize> = (0..qp.b.len())
            .filter(|&k| k < qp.equalities || z[k] > s[k])
            .collect();
        let face = self.face_of(qp, active)?;
        let (mut polished, _) = solve_on(face, qp, &[0.0])?;
        is_optimal(qp, &polished.x, &mut polished.z, &face.active, FEASIBILITY).then_some(polished)
    }

    /// The solution of `qp` with P + δI on a face reached from the last one, by the same
    /// tests as [`Self::polish`], and the δ; `None` also when there is no last face. From the
    /// last face the primal-dual active-set iteration ([`next_face`]) moves to the next
    /// until a face's solution keeps its rows and signs, at most [`FACE_CHANGES`] times: on
    /// a singular arc (COPS catmix) the QPs' active sets move a few bounds an iteration, and
    /// a face that must gain or lose them would otherwise leave every QP to clarabel, whose
    /// B needs a shift δ ≈ 10⁻³ there and whose steps then crawl (catmix-100: Acceptable
    /// after 28 iterations, the dual infeasibility stalled at 4.7·10⁻⁷; with the changes
    /// Optimal after 20, δ falling to 10⁻⁷). P need not be
    /// positive semidefinite here: the inertia test asks P + δI to be positive definite on
    /// the face only, and then a point that passes is a strict local minimiser of the QP with
    /// P + δI (second-order sufficiency, with the multipliers' signs and the inactive rows
    /// checked). δ is 0 if that passes the inertia test, else the first of IPOPT's δ_w
    /// schedule that does (Wächter & Biegler 2006, Algorithm IC, with `s`'s settings), at
    /// most `first_hessian_perturbation`: a shift that leaves ∇L = −δd after the step must be
    /// small for the step to be worth more than clarabel's.
    pub fn solve_on_last_face(
        &mut self,
        qp: &ConicQp<'_>,
        s: &Settings,
    ) -> Option<(Polished, f64)> {
        let shifts = shift_schedule(self.last_shift, s);
        let mut active = self.face.as_ref()?.active.clone();
        for _ in 0..=FACE_CHANGES {
            let face = self.face_of(qp, active)?;
            let (polished, shift) = solve_on(face, qp, &shifts)?;
            let next = next_face(qp, &polished, &face.active, FACE_FEASIBILITY);
            if next == face.active {
                let mut z = polished.z;
                return is_optimal(qp, &polished.x, &mut z, &face.active, FACE_FEASIBILITY).then(
                    || {
                        self.last_shift = shift;
                        (Polished { x: polished.x, z }, shift)
                    },
                );
            }
            active = next;
        }
        None
    }

    /// The face of `active`: the last one if the set is the same, else a new analysis.
    fn face_of(&mut self, qp: &ConicQp<'_>, active: Vec<usize>) -> Option<&mut Face> {
        if self.face.as_ref().is_none_or(|f| f.active != active) {
            self.face = None;
            let pattern = face_pattern(qp, &active);
            let mut solver = FaerLdlt::with_ordering(self.ordering);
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

/// The shifts δ [`Polisher::solve_on_last_face`] tries, in order, after a last one of
/// `last`: 0, then IPOPT's schedule up to `first_hessian_perturbation`.
fn shift_schedule(last: f64, s: &Settings) -> Vec<f64> {
    let (mut delta, grow) = if last == 0.0 {
        (s.first_hessian_perturbation, s.perturb_inc_fact_first)
    } else {
        (
            (s.perturb_dec_fact * last).max(s.min_hessian_perturbation),
            s.perturb_inc_fact,
        )
    };
    let mut shifts = vec![0.0];
    while delta > 0.0 && delta <= s.first_hessian_perturbation {
        shifts.push(delta);
        delta *= grow;
    }
    shifts
}

/// The solution of `qp` with P + δI and the rows of `face` active, and the δ: the first of
/// `shifts` that gives the face the inertia of a minimiser, if the face is nonsingular. The
/// primal block is regularised relative to the largest entry of P and A, the dual block
/// relative to A's alone: the rows' residual after the regularised solve is ε times their
/// multipliers, and an ε that follows the Hessian (rocket's reaches 4·10⁷ where the drag
/// grows with exp(500(1 − h))) left rows unmet by 6·10⁻⁵ that refinement did not remove.
fn solve_on(face: &mut Face, qp: &ConicQp<'_>, shifts: &[f64]) -> Option<(Polished, f64)> {
    let n = qp.q.len();
    let scale = qp.p.max_abs().max(qp.a.max_abs()).max(1.0);
    let epsilon = REGULARIZATION * scale;
    let dual_epsilon = REGULARIZATION * qp.a.max_abs().max(1.0);
    let (mut regularized, mut exact) = face_values(qp, &face.active, epsilon, dual_epsilon);
    let diagonal = qp.p.values.len()..qp.p.values.len() + n;
    let shift = shifts.iter().copied().find(|&delta| {
        regularized[diagonal.clone()].fill(epsilon + delta);
        exact[diagonal.clone()].fill(delta);
        let inertia = face.solver.factor(&regularized);
        inertia.is_ok_and(|inertia| inertia.is(n, face.active.len()))
    })?;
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
    let x_norm = max_abs(&solution).min(MAX_GROWTH * max_abs(&rhs));
    let backward = refined.residual / (norm_inf(&face.pattern, &exact) * x_norm + max_abs(&rhs));
    if backward > NONSINGULAR {
        return None;
    }
    let mut duals = vec![0.0; qp.b.len()];
    for (&k, &y) in face.active.iter().zip(&solution[n..]) {
        duals[k] = y;
    }
    solution.truncate(n);
    Some((
        Polished {
            x: solution,
            z: duals,
        },
        shift,
    ))
}

/// The next face of a primal-dual active-set iteration (Hintermüller, Ito & Kunisch 2002)
/// from the solution `p` on `active`: the rows of `active` but the inequalities whose dual
/// has the wrong sign, and the inactive rows `p` violates beyond `feasibility`, in row order.
fn next_face(qp: &ConicQp<'_>, p: &Polished, active: &[usize], feasibility: f64) -> Vec<usize> {
    let slack = qp.slack(&p.x);
    let on_face = positions(qp.b.len(), active);
    let z_scale = 1.0 + max_abs(&p.z);
    (0..qp.b.len())
        .filter(|&k| match on_face[k] {
            Some(_) => k < qp.equalities || p.z[k] >= -FEASIBILITY * z_scale,
            None => slack[k] < -feasibility * (1.0 + qp.b[k].abs()),
        })
        .collect()
}

/// ‖K‖∞ of the symmetric matrix with the lower triangle `values` on `pattern`: its largest
/// row sum of magnitudes.
fn norm_inf(pattern: &SymmetricPattern, values: &[f64]) -> f64 {
    let mut sums = vec![0.0; pattern.n];
    for ((&r, &c), &v) in pattern.rows.iter().zip(&pattern.cols).zip(values) {
        sums[r] += v.abs();
        if r != c {
            sums[c] += v.abs();
        }
    }
    max_abs(&sums)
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

/// The face's values in [`face_pattern`]'s order, regularised by `epsilon` on the primal
/// block and −`dual_epsilon` on the dual block, and exact.
fn face_values(
    qp: &ConicQp<'_>,
    active: &[usize],
    epsilon: f64,
    dual_epsilon: f64,
) -> (Vec<f64>, Vec<f64>) {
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
    regularized[a_end..].fill(-dual_epsilon);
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

/// Whether (d, z) with the rows `active` active is optimal for the QP (a KKT point; its
/// minimiser when P is positive semidefinite): up to `feasibility` relative to 1 + |b_k|,
/// the slack b − A d of every active row is 0 (a face whose rows are inconsistent leaves a
/// residual the refinement's test can miss when it is small: camshape-200's face steps kept
/// rows violated by 4·10⁻¹⁰, which its chain of second differences turns into an objective
/// 6·10⁻⁶ off) and that of every other row
/// ≥ 0; every inequality dual is ≥ 0 up to [`FEASIBILITY`] (stationarity holds by
/// construction). Duals within the tolerance below 0 are set to 0.
fn is_optimal(
    qp: &ConicQp<'_>,
    d: &[f64],
    z: &mut [f64],
    active: &[usize],
    feasibility: f64,
) -> bool {
    let slack = qp.slack(d);
    let on_face = positions(qp.b.len(), active);
    let primal = (0..qp.b.len()).all(|k| {
        let tolerance = feasibility * (1.0 + qp.b[k].abs());
        match on_face[k] {
            Some(_) => slack[k].abs() <= tolerance,
            None => slack[k] >= -tolerance,
        }
    });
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

    /// The QP min ½(p₀d₀² − d₁²) − d₀ s.t. d₁ = 0.5 (an equality) handed to `test`: P is
    /// indefinite, and its face leaves d₀ free with curvature p₀.
    fn on_face_of_d1(p0: f64, test: impl FnOnce(&ConicQp<'_>)) {
        let p = Owned {
            colptr: vec![0, 1, 2],
            rowval: vec![0, 1],
            values: vec![p0, -1.0],
        };
        let a = Owned {
            colptr: vec![0, 0, 1],
            rowval: vec![0],
            values: vec![1.0],
        };
        let qp = ConicQp {
            p: p.columns(),
            q: &[-1.0, 0.0],
            a: a.columns(),
            b: &[0.5],
            equalities: 1,
        };
        test(&qp);
    }

    #[test]
    fn a_face_solve_needs_positive_curvature_on_the_face_only() {
        let s = Settings::default();
        // P = diag(1, −1) is indefinite, but positive definite on the face d₁ = 0.5, where
        // the minimiser is d₀ = 1 with the row's dual 0.5 (stationarity −d₁ + z = 0).
        on_face_of_d1(1.0, |qp| {
            let mut polisher = Polisher::default();
            assert!(polisher.solve_on_last_face(qp, &s).is_none(), "no face yet");
            polisher.polish(qp, &[0.0], &[0.0]);
            let (solved, shift) = polisher.solve_on_last_face(qp, &s).expect("a minimiser");
            assert_eq!(shift, 0.0);
            for (got, want) in solved.x.iter().chain(&solved.z).zip([1.0, 0.5, 0.5]) {
                assert!((got - want).abs() < 1e-14, "{:?} {:?}", solved.x, solved.z);
            }
        });
        // Curvature −10⁻⁵ on the face: the first shift, 10⁻⁴, makes it 9·10⁻⁵, and the
        // minimiser of the shifted QP is d₀ = 1 / (9·10⁻⁵).
        on_face_of_d1(-1e-5, |qp| {
            let mut polisher = Polisher::default();
            polisher.polish(qp, &[0.0], &[0.0]);
            let (solved, shift) = polisher.solve_on_last_face(qp, &s).expect("shifted");
            assert_eq!(shift, s.first_hessian_perturbation);
            let want = 1.0 / (shift - 1e-5);
            assert!((solved.x[0] - want).abs() < 1e-9 * want, "{:?}", solved.x);
        });
        // Curvature −1 needs more than the largest shift a face solve may take.
        on_face_of_d1(-1.0, |qp| {
            let mut polisher = Polisher::default();
            polisher.polish(qp, &[0.0], &[0.0]);
            assert!(polisher.solve_on_last_face(qp, &s).is_none());
        });
    }

    #[test]
    fn a_face_solve_gains_the_rows_its_step_violates_and_drops_those_of_the_wrong_sign() {
        // The QP of the first test: min ½(d₀² + d₁²) − d₀ − d₁ s.t. d₀ + d₁ ≤ 1 (row 0) and
        // d₀ ≤ b₁ (row 1). With b₁ = 2 the optimum is d = (0.5, 0.5) on row 0 alone; with
        // b₁ = 0.2 it is d = (0.2, 0.8) with z = (0.2, 0.6) on both rows.
        let s = Settings::default();
        let (p, a) = (
            identity(),
            Owned {
                colptr: vec![0, 2, 3],
                rowval: vec![0, 1, 0],
                values: vec![1.0, 1.0, 1.0],
            },
        );
        let with = |b: &'static [f64]| ConicQp {
            p: p.columns(),
            q: &[-1.0, -1.0],
            a: a.columns(),
            b,
            equalities: 0,
        };
        let (loose, tight) = (with(&[1.0, 2.0]), with(&[1.0, 0.2]));
        let close = |got: &Polished, x: [f64; 2], z: [f64; 2]| {
            let pairs = got.x.iter().chain(&got.z).zip(x.iter().chain(&z));
            pairs.for_each(|(g, w)| assert!((g - w).abs() < 1e-14, "{:?} {:?}", got.x, got.z));
        };
        let mut polisher = Polisher::default();
        polisher
            .polish(&loose, &[1e-6, 1.0], &[0.5, 0.0])
            .expect("row 0 alone");
        // From the face {0}, whose step (0.5, 0.5) violates row 1, to {0, 1}.
        let (solved, _) = polisher
            .solve_on_last_face(&tight, &s)
            .expect("gained row 1");
        close(&solved, [0.2, 0.8], [0.2, 0.6]);
        // From {0, 1}, whose solution on the loose QP needs z₁ = −3, back to {0}.
        let (solved, _) = polisher
            .solve_on_last_face(&loose, &s)
            .expect("dropped row 1");
        close(&solved, [0.5, 0.5], [0.5, 0.0]);
    }

    #[test]
    fn the_shifts_after_a_shifted_face_solve_start_below_the_last() {
        let s = Settings::default();
        assert_eq!(shift_schedule(0.0, &s), vec![0.0, 1e-4]);
        let after = shift_schedule(1e-5, &s);
        assert_eq!(after[0], 0.0);
        assert!((after[1] - 1e-5 / 3.0).abs() < 1e-20);
        assert!(after.windows(2).all(|w| w[0] < w[1]));
        assert!(*after.last().unwrap() <= s.first_hessian_perturbation);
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
