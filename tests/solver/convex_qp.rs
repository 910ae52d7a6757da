//! Convex QPs solved by the interior-point method and cross-checked against clarabel: the QP
//! data (P, q, A, b) are read off stride's own AD derivatives, clarabel solves the same problem
//! independently, and x, the objective and every multiplier must agree.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, ZeroConeT,
};
use stride::ad::{EvalResult, Scalar};
use stride::algorithms::solve;
use stride::ipm::{Settings, Solution, Status};
use stride::models::EllipticControl;
use stride::models::hs::{Hs021, Hs028, Hs035, Hs048, Hs051, Hs052, Hs053, Hs076, Hs118};
use stride::nlp::{Bounds, Model, ModelNlp, Nlp};

/// Where a clarabel row came from: constraint j or variable i, as its upper (+1) or lower (−1)
/// side, or an equality (0).
#[derive(Clone, Copy)]
enum Row {
    Constraint(usize, i8),
    Variable(usize, i8),
}

/// min ½xᵀPx + qᵀx + c s.t. Ax + s = b, s ∈ {0}^eq × R₊^rest, read off an `Nlp` that is a QP.
struct Qp {
    p_upper: CscMatrix<f64>,
    q: Vec<f64>,
    constant: f64,
    a: CscMatrix<f64>,
    b: Vec<f64>,
    equalities: usize,
    rows: Vec<Row>,
}

/// A compressed-column matrix from (row, col, value) triplets, duplicates summed.
fn csc(m: usize, n: usize, mut triplets: Vec<(usize, usize, f64)>) -> CscMatrix<f64> {
    triplets.sort_by_key(|&(r, c, _)| (c, r));
    let (mut colptr, mut rowval, mut nzval) = (vec![0; n + 1], Vec::new(), Vec::<f64>::new());
    let mut last = None;
    for (r, c, v) in triplets {
        if last == Some((r, c)) {
            *nzval.last_mut().unwrap() += v;
        } else {
            rowval.push(r);
            nzval.push(v);
            colptr[c + 1] += 1;
            last = Some((r, c));
        }
    }
    for c in 0..n {
        colptr[c + 1] += colptr[c];
    }
    CscMatrix::new(m, n, colptr, rowval, nzval)
}

fn qp_of(nlp: &impl Nlp) -> Qp {
    let info = nlp.info();
    let (n, m) = (info.n(), info.m());
    let zero = vec![0.0; n];
    let mut q = vec![0.0; n];
    nlp.gradient(&zero, &mut q).unwrap();
    let mut hess = vec![0.0; nlp.hessian_pattern().nnz()];
    nlp.hessian(&zero, 1.0, &vec![0.0; m], &mut hess).unwrap();
    let hp = nlp.hessian_pattern();
    let p_entries = hp.entries().zip(&hess).map(|((r, c), &v)| (c, r, v));
    let mut g0 = vec![0.0; m];
    nlp.constraints(&zero, &mut g0).unwrap();
    let mut jac = vec![0.0; nlp.jacobian_pattern().nnz()];
    nlp.jacobian(&zero, &mut jac).unwrap();
    let jp = nlp.jacobian_pattern();

    // Rows: equalities first (zero cone), then one-sided rows (nonnegative cone).
    let (cb, vb) = (&info.constraint_bounds, &info.variable_bounds);
    let mut rows = Vec::new();
    for j in (0..m).filter(|&j| cb.lower[j] == cb.upper[j]) {
        rows.push(Row::Constraint(j, 0));
    }
    let equalities = rows.len();
    for (j, side) in sides(cb) {
        rows.push(Row::Constraint(j, side));
    }
    for (i, side) in sides(vb) {
        rows.push(Row::Variable(i, side));
    }
    let mut triplets = Vec::new();
    let mut b = Vec::new();
    for (r, row) in rows.iter().enumerate() {
        match *row {
            Row::Constraint(j, side) => {
                let sign = if side < 0 { -1.0 } else { 1.0 };
                for ((_, c), v) in jp.entries().zip(&jac).filter(|((row, _), _)| *row == j) {
                    triplets.push((r, c, sign * v));
                }
                let bound = if side < 0 { cb.lower[j] } else { cb.upper[j] };
                b.push(sign * (bound - g0[j]));
            }
            Row::Variable(i, side) => {
                let sign = f64::from(side);
                triplets.push((r, i, sign));
                b.push(sign * if side < 0 { vb.lower[i] } else { vb.upper[i] });
            }
        }
    }
    Qp {
        p_upper: csc(n, n, p_entries.collect()),
        q,
        constant: nlp.objective(&zero).unwrap(),
        a: csc(rows.len(), n, triplets),
        b,
        equalities,
        rows,
    }
}

/// The finite one-sided bounds of non-equality entries: (index, +1 upper / −1 lower).
fn sides(bounds: &Bounds) -> Vec<(usize, i8)> {
    let mut out = Vec::new();
    for i in 0..bounds.len() {
        if bounds.lower[i] == bounds.upper[i] {
            continue;
        }
        if bounds.upper[i].is_finite() {
            out.push((i, 1));
        }
        if bounds.lower[i].is_finite() {
            out.push((i, -1));
        }
    }
    out
}

/// The QP's objective at `x`, from its data.
fn qp_objective(qp: &Qp, x: &[f64]) -> f64 {
    let mut value = qp.constant + qp.q.iter().zip(x).map(|(a, b)| a * b).sum::<f64>();
    let p = &qp.p_upper;
    for c in 0..p.n {
        for k in p.colptr[c]..p.colptr[c + 1] {
            let r = p.rowval[k];
            let factor = if r == c { 0.5 } else { 1.0 };
            value += factor * p.nzval[k] * x[r] * x[c];
        }
    }
    value
}

/// Checks that the NLP really is the QP read off it, at a few points.
fn assert_quadratic(name: &str, nlp: &impl Nlp, qp: &Qp) {
    let n = nlp.info().n();
    for s in [0.3, -0.7, 1.1] {
        let x: Vec<f64> = (0..n)
            .map(|i| s * (1.0 + (i as f64 * 0.37).sin()))
            .collect();
        let (f, fq) = (nlp.objective(&x).unwrap(), qp_objective(qp, &x));
        assert!(
            (f - fq).abs() <= 1e-9 * f.abs().max(1.0),
            "{name} is not a QP: {f} vs {fq}"
        );
    }
}

struct Reference {
    x: Vec<f64>,
    objective: f64,
    lambda: Vec<f64>,
    z_lower: Vec<f64>,
    z_upper: Vec<f64>,
}

fn clarabel_solve(name: &str, nlp: &impl Nlp, qp: &Qp) -> Reference {
    let (n, m) = (nlp.info().n(), nlp.info().m());
    let cones = [
        ZeroConeT(qp.equalities),
        NonnegativeConeT(qp.rows.len() - qp.equalities),
    ];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(1e-11)
        .tol_gap_rel(1e-11)
        .tol_feas(1e-11)
        .presolve_enable(false)
        .build()
        .unwrap();
    let mut solver =
        DefaultSolver::new(&qp.p_upper, &qp.q, &qp.a, &qp.b, &cones, settings).unwrap();
    solver.solve();
    assert_eq!(solver.solution.status, SolverStatus::Solved, "{name}");
    let mut reference = Reference {
        x: solver.solution.x.clone(),
        objective: solver.solution.obj_val + qp.constant,
        lambda: vec![0.0; m],
        z_lower: vec![0.0; n],
        z_upper: vec![0.0; n],
    };
    // clarabel: Px + q + Aᵀz = 0; stride: ∇f + Jᵀλ − z_L + z_U = 0.
    for (row, z) in qp.rows.iter().zip(&solver.solution.z) {
        match *row {
            Row::Constraint(j, side) => reference.lambda[j] += if side < 0 { -z } else { *z },
            Row::Variable(i, 1) => reference.z_upper[i] = *z,
            Row::Variable(i, _) => reference.z_lower[i] = *z,
        }
    }
    reference
}

fn stride_solve(name: &str, nlp: &impl Nlp) -> Solution {
    let settings = Settings {
        print_level: 0,
        ..Settings::default()
    };
    let (solution, report) = solve(nlp, &settings).unwrap();
    assert_eq!(report.status, Status::Optimal, "{name}");
    solution
}

/// Norm-wise agreement ‖ours − theirs‖∞ ≤ tol · max(1, ‖theirs‖∞): both solvers stop on KKT
/// residuals, so entries that the problem determines poorly (a control read through a
/// difference operator) agree to the vector's scale, not each to its own.
fn assert_agree(name: &str, what: &str, ours: &[f64], theirs: &[f64], tol: f64) {
    let scale = theirs.iter().fold(1.0f64, |acc, v| acc.max(v.abs()));
    for (k, (a, b)) in ours.iter().zip(theirs).enumerate() {
        assert!(
            (a - b).abs() <= tol * scale,
            "{name}: {what}[{k}] = {a} (stride) vs {b} (clarabel), scale {scale}"
        );
    }
}

fn cross_check<M: Model>(model: M) {
    let name = model.name();
    let nlp = ModelNlp::exact(model).unwrap();
    let qp = qp_of(&nlp);
    assert_quadratic(&name, &nlp, &qp);
    let reference = clarabel_solve(&name, &nlp, &qp);
    let ours = stride_solve(&name, &nlp);
    assert_agree(
        &name,
        "objective",
        &[ours.objective],
        &[reference.objective],
        1e-8,
    );
    assert_agree(&name, "x", &ours.x, &reference.x, 1e-6);
    assert_agree(&name, "lambda", &ours.lambda, &reference.lambda, 1e-5);
    assert_agree(&name, "z_lower", &ours.z_lower, &reference.z_lower, 1e-5);
    assert_agree(&name, "z_upper", &ours.z_upper, &reference.z_upper, 1e-5);
}

#[test]
fn hock_schittkowski_convex_qps_agree_with_clarabel() {
    cross_check(Hs021);
    cross_check(Hs028);
    cross_check(Hs035);
    cross_check(Hs048);
    cross_check(Hs051);
    cross_check(Hs052);
    cross_check(Hs053);
    cross_check(Hs076);
    cross_check(Hs118);
}

#[test]
fn elliptic_control_agrees_with_clarabel() {
    cross_check(EllipticControl::new(12));
}

/// A random strictly convex QP: f = ½Σ_k (b_kᵀx)² + ½ε‖x‖² + cᵀx with sparse rows b_k, under
/// sparse linear rows (equalities, two-sided and one-sided inequalities) and variable bounds,
/// all built around a feasible point so the problem has a strict interior.
struct RandomQp {
    n: usize,
    objective_rows: Vec<Vec<(usize, f64)>>,
    linear: Vec<f64>,
    constraint_rows: Vec<Vec<(usize, f64)>>,
    constraint_bounds: Bounds,
    variable_bounds: Bounds,
}

/// SplitMix64, for reproducible random data without a dependency.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    fn sparse_row(&mut self, n: usize, len: usize) -> Vec<(usize, f64)> {
        (0..len)
            .map(|_| ((self.next() * n as f64) as usize, 2.0 * self.next() - 1.0))
            .collect()
    }
}

fn dot<D: Scalar>(row: &[(usize, f64)], x: &[D]) -> D {
    row.iter().fold(D::from(0.0), |acc, &(i, a)| acc + x[i] * a)
}

impl RandomQp {
    fn new(seed: u64, n: usize, m: usize) -> Self {
        let mut rng = Rng(seed);
        let feasible: Vec<f64> = (0..n).map(|_| 2.0 * rng.next() - 1.0).collect();
        let objective_rows = (0..n / 2).map(|_| rng.sparse_row(n, 4)).collect();
        let linear = (0..n).map(|_| 10.0 * (2.0 * rng.next() - 1.0)).collect();
        let constraint_rows: Vec<_> = (0..m).map(|_| rng.sparse_row(n, 3)).collect();
        let mut constraint_bounds = Bounds::free(m);
        for (j, row) in constraint_rows.iter().enumerate() {
            let at = dot(row, &feasible);
            match j % 4 {
                0 => (constraint_bounds.lower[j], constraint_bounds.upper[j]) = (at, at),
                1 => {
                    (constraint_bounds.lower[j], constraint_bounds.upper[j]) = (at - 0.1, at + 0.2)
                }
                2 => constraint_bounds.upper[j] = at + 0.05 * rng.next(),
                _ => constraint_bounds.lower[j] = at - 0.05 * rng.next(),
            }
        }
        let mut variable_bounds = Bounds::free(n);
        for (i, &v) in feasible.iter().enumerate() {
            match i % 3 {
                0 => (variable_bounds.lower[i], variable_bounds.upper[i]) = (v - 0.5, v + 0.3),
                1 => variable_bounds.lower[i] = v - 0.2 * rng.next(),
                _ => {}
            }
        }
        Self {
            n,
            objective_rows,
            linear,
            constraint_rows,
            constraint_bounds,
            variable_bounds,
        }
    }
}

impl Model for RandomQp {
    fn name(&self) -> String {
        format!("random-qp-{}", self.n)
    }
    fn num_variables(&self) -> usize {
        self.n
    }
    fn num_constraints(&self) -> usize {
        self.constraint_rows.len()
    }
    fn variable_bounds(&self) -> Bounds {
        self.variable_bounds.clone()
    }
    fn constraint_bounds(&self) -> Bounds {
        self.constraint_bounds.clone()
    }
    fn start(&self) -> Vec<f64> {
        vec![0.0; self.n]
    }
    fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        let mut f = D::from(0.0);
        for row in &self.objective_rows {
            let r = dot(row, x);
            f += r * r * 0.5;
        }
        for (xi, ci) in x.iter().zip(&self.linear) {
            f += *xi * *xi * 0.005 + *xi * *ci;
        }
        Ok(f)
    }
    fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
        for (gj, row) in g.iter_mut().zip(&self.constraint_rows) {
            *gj = dot(row, x);
        }
        Ok(())
    }
}

#[test]
fn random_sparse_convex_qps_agree_with_clarabel() {
    for seed in 1..=6 {
        cross_check(RandomQp::new(seed, 30, 12));
    }
}
