//! Tests of the symmetric indefinite linear solvers: inertia against a dense eigenvalue count,
//! solve accuracy, refinement, symbolic reuse, singular matrices and every error path.

use nalgebra::DMatrix;
use stride::linsol::{
    DenseLblt, FactorKind, FaerLdlt, FaerLdltOptions, Inertia, LinearSolverChoice, LinsolError,
    MultifrontalLdlt, MultifrontalOptions, Ordering, SymmetricPattern, SymmetricSolver,
    residual_ratio, solve_refined, symmetric_matvec,
};
use stride_reference::symmetric_eigenvalues;

/// Deterministic pseudo-random numbers in [-1, 1) (xorshift64*).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let bits = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11;
        bits as f64 / (1u64 << 52) as f64 - 1.0
    }

    fn index(&mut self, n: usize) -> usize {
        (((self.next() + 1.0) * 0.5 * n as f64) as usize).min(n - 1)
    }
}

/// A symmetric matrix given by lower-triangle triplets.
#[derive(Clone)]
struct Triplets {
    n: usize,
    rows: Vec<usize>,
    cols: Vec<usize>,
    values: Vec<f64>,
}

impl Triplets {
    fn new(n: usize) -> Self {
        Self {
            n,
            rows: vec![],
            cols: vec![],
            values: vec![],
        }
    }

    fn push(&mut self, row: usize, col: usize, value: f64) {
        let (r, c) = if row >= col { (row, col) } else { (col, row) };
        self.rows.push(r);
        self.cols.push(c);
        self.values.push(value);
    }

    fn pattern(&self) -> SymmetricPattern {
        SymmetricPattern::new(self.n, self.rows.clone(), self.cols.clone())
    }

    fn dense(&self) -> DMatrix<f64> {
        let mut m = DMatrix::zeros(self.n, self.n);
        for k in 0..self.values.len() {
            let (r, c, v) = (self.rows[k], self.cols[k], self.values[k]);
            m[(r, c)] += v;
            if r != c {
                m[(c, r)] += v;
            }
        }
        m
    }
}

/// KKT matrix `[[H − σI, Aᵀ], [A, −δI]]`: H a 1-D Laplacian-like band plus random couplings,
/// A with 3 random entries per row.
fn kkt(nx: usize, m: usize, sigma: f64, delta: f64, seed: u64) -> Triplets {
    let mut rng = Rng(seed);
    let mut t = Triplets::new(nx + m);
    for i in 0..nx {
        t.push(i, i, 4.0 + rng.next() - sigma);
        if i + 1 < nx {
            t.push(i + 1, i, -1.0 + 0.3 * rng.next());
        }
        let j = rng.index(nx);
        if j != i {
            t.push(i, j, 0.2 * rng.next());
        }
    }
    for i in 0..m {
        for _ in 0..3 {
            t.push(nx + i, rng.index(nx), 1.0 + rng.next());
        }
        t.push(nx + i, nx + i, -delta);
    }
    t
}

/// Eigenvalue counts of the dense matrix, with |λ| ≤ 64·ε·max|λ| (about the backward error of
/// the eigensolver) counted as zero; also returns min|λ| / max|λ|.
fn reference_inertia(t: &Triplets) -> (Inertia, f64) {
    let eig = symmetric_eigenvalues(t.dense());
    let scale = eig.iter().fold(0.0f64, |m, l| m.max(l.abs()));
    let mut inertia = Inertia::default();
    let mut min_abs = f64::INFINITY;
    for &l in eig.iter() {
        min_abs = min_abs.min(l.abs());
        if l.abs() <= 64.0 * f64::EPSILON * scale {
            inertia.zero += 1;
        } else if l > 0.0 {
            inertia.positive += 1;
        } else {
            inertia.negative += 1;
        }
    }
    (inertia, min_abs / scale)
}

fn faer_with(kind: FactorKind) -> FaerLdlt {
    FaerLdlt::with_options(FaerLdltOptions {
        kind,
        ..Default::default()
    })
}

/// Every backend, the sparse ones also with METIS's ordering forced (their default, `Auto`,
/// keeps AMD at the sizes tested here).
fn all_solvers() -> Vec<(&'static str, Box<dyn SymmetricSolver>)> {
    let metis = Ordering::Metis;
    vec![
        (
            "faer-metis",
            Box::new(FaerLdlt::with_options(FaerLdltOptions {
                ordering: metis,
                ..Default::default()
            })),
        ),
        (
            "multifrontal-metis",
            Box::new(MultifrontalLdlt::with_options(MultifrontalOptions {
                ordering: metis,
                ..Default::default()
            })),
        ),
        ("faer-auto", Box::new(faer_with(FactorKind::Auto))),
        (
            "faer-supernodal",
            Box::new(faer_with(FactorKind::Supernodal)),
        ),
        (
            "faer-simplicial",
            Box::new(faer_with(FactorKind::Simplicial)),
        ),
        ("dense", Box::new(DenseLblt::new())),
        ("multifrontal", Box::new(MultifrontalLdlt::new())),
    ]
}

fn factor(solver: &mut dyn SymmetricSolver, t: &Triplets) -> Result<Inertia, LinsolError> {
    solver.analyze(&t.pattern())?;
    solver.factor(&t.values)
}

fn residual(t: &Triplets, x: &[f64], b: &[f64]) -> f64 {
    let mut kx = vec![0.0; t.n];
    symmetric_matvec(&t.pattern(), &t.values, x, &mut kx);
    kx.iter().zip(b).fold(0.0, |m, (a, b)| m.max((a - b).abs()))
}

fn rhs(n: usize, seed: u64) -> Vec<f64> {
    let mut rng = Rng(seed);
    (0..n).map(|_| 3.0 * rng.next()).collect()
}

#[test]
fn kkt_inertia_matches_eigenvalue_count_with_regularised_block() {
    for (k, &sigma) in [0.0, 1.5, 3.0, 4.2, 6.0].iter().enumerate() {
        let t = kkt(60, 25, sigma, 1e-8, 11 + k as u64);
        let (expected, gap) = reference_inertia(&t);
        assert!(
            gap > 1e-9,
            "σ = {sigma}: reference matrix too close to singular"
        );
        assert_eq!(expected.zero, 0);
        for (name, mut solver) in all_solvers() {
            let got = factor(solver.as_mut(), &t).unwrap();
            assert_eq!(got, expected, "{name}, σ = {sigma}");
        }
    }
}

#[test]
fn indefinite_hessian_shifts_really_change_the_inertia() {
    let negatives: Vec<usize> = [0.0, 3.0, 6.0]
        .iter()
        .map(|&s| {
            factor(&mut FaerLdlt::new(), &kkt(60, 25, s, 1e-8, 5))
                .unwrap()
                .negative
        })
        .collect();
    assert_eq!(
        negatives[0], 25,
        "σ = 0: H positive definite, one negative per constraint"
    );
    assert!(
        negatives[1] > 25 && negatives[2] > negatives[1],
        "{negatives:?}"
    );
}

#[test]
fn exact_zero_block_dense_matches_and_faer_never_lies_silently() {
    for (k, &sigma) in [0.0, 3.0, 6.0].iter().enumerate() {
        let t = kkt(50, 20, sigma, 0.0, 40 + k as u64);
        let (expected, _) = reference_inertia(&t);
        let dense = factor(&mut DenseLblt::new(), &t).unwrap();
        assert_eq!(dense, expected, "dense, σ = {sigma}");
        for kind in [FactorKind::Supernodal, FactorKind::Simplicial] {
            let mut solver = faer_with(kind);
            let got = factor(&mut solver, &t).unwrap();
            assert!(
                got == expected || got.zero > 0,
                "{kind:?} σ = {sigma}: {got:?} vs {expected:?}"
            );
            assert_eq!(got.dim(), t.n);
            let mut x = rhs(t.n, 3);
            solver.solve(&mut x).unwrap();
            assert!(x.iter().all(|v| v.is_finite()));
        }
    }
}

/// Whether a refined solve of `t x = b` (b from seed 5) leaves a residual ratio above 1e-10,
/// the accuracy the IPM asks of a factor with regularised pivots: how a backend without
/// pivoting reveals a singular matrix.
fn solve_reveals_singularity(solver: &mut dyn SymmetricSolver, t: &Triplets) -> bool {
    let mut x = rhs(t.n, 5);
    let r = solve_refined(solver, &t.pattern(), &t.values, &mut x, 10, 0.0).unwrap();
    r.ratio > 1e-10
}

#[test]
fn a_zero_pivot_is_a_zero_eigenvalue_or_a_regularised_pivot_and_the_solve_shows_it() {
    let mut t = Triplets::new(3);
    t.push(0, 0, 1.0);
    t.push(1, 1, 0.0);
    t.push(2, 2, -2.0);
    for (name, mut solver) in all_solvers() {
        let inertia = factor(solver.as_mut(), &t).unwrap();
        if name.starts_with("faer") {
            // Replaced by +δ and counted so: the factor is one of K + δ e₂e₂ᵀ.
            assert_eq!(
                (inertia.positive, inertia.negative, inertia.zero),
                (2, 1, 0)
            );
            assert_eq!(solver.regularized_pivots(), 1, "{name}");
            assert!(solve_reveals_singularity(solver.as_mut(), &t), "{name}");
        } else {
            assert_eq!(
                (inertia.positive, inertia.negative, inertia.zero),
                (1, 1, 1)
            );
        }
    }
}

#[test]
fn the_zero_pivot_tolerance_can_be_lowered_for_tiny_genuine_pivots() {
    // [[δ, 1], [1, −δc]] with δ = 1e-16: a genuine positive pivot δ below the default
    // tolerance 1e-13, so counted as zero until the tolerance is lowered beneath it.
    let mut t = Triplets::new(2);
    t.push(0, 0, 1e-16);
    t.push(1, 0, 1.0);
    t.push(1, 1, -1e-8);
    for (name, mut solver) in all_solvers() {
        assert_eq!(solver.zero_pivot_tol(), 1e-13, "{name}");
        if name.starts_with("faer") {
            // Without pivoting the pivot is δ itself (the dense LBLᵀ pivots on a 2×2 block).
            factor(solver.as_mut(), &t).unwrap();
            assert_eq!(solver.regularized_pivots(), 1, "{name}");
        }
        solver.set_zero_pivot_tol(1e-18);
        let inertia = factor(solver.as_mut(), &t).unwrap();
        assert_eq!(solver.regularized_pivots(), 0, "{name}");
        assert_eq!(
            (inertia.positive, inertia.negative, inertia.zero),
            (1, 1, 0),
            "{name}"
        );
        // Without pivoting the first solve loses x₁ ≈ 1e-8 to cancellation; refinement
        // recovers it.
        let mut x = vec![1.0, 0.0];
        let r = solve_refined(solver.as_mut(), &t.pattern(), &t.values, &mut x, 5, 1e-14).unwrap();
        assert!(
            r.converged && (x[0] - 1e-8).abs() < 1e-20,
            "{name}: x = {x:?}"
        );
    }
}

#[test]
fn the_residual_ratio_is_relative_to_the_right_hand_side_and_a_capped_solution() {
    // ‖r‖ / (min(‖x‖, 1e6 ‖b‖) + ‖b‖): a huge solution counts up to 1e6 ‖b‖.
    assert_eq!(residual_ratio(1e-3, 1e13, 1.0), 1e-3 / (1e6 + 1.0));
    assert_eq!(residual_ratio(1e-3, 10.0, 1.0), 1e-3 / 11.0);
    assert_eq!(residual_ratio(1e-3, 0.0, 0.0), 1e-3);
}

#[test]
fn singular_kkt_reports_zero_eigenvalues_or_errors_never_nan() {
    // Two identical constraint rows and a zero (2,2) block: K is singular.
    let mut t = kkt(30, 10, 0.0, 0.0, 77);
    let row: Vec<(usize, f64)> = (0..t.values.len())
        .filter(|&k| t.rows[k] == 30 && t.cols[k] < 30)
        .map(|k| (t.cols[k], t.values[k]))
        .collect();
    t.n += 1;
    for (c, v) in row {
        t.push(40, c, v);
    }
    let (expected, _) = reference_inertia(&t);
    assert!(
        expected.zero >= 1,
        "test matrix must be singular: {expected:?}"
    );
    for (name, mut solver) in all_solvers() {
        let mut x = rhs(t.n, 9);
        match factor(solver.as_mut(), &t) {
            Ok(inertia) => {
                // Dense: a zero eigenvalue; faer: a regularised pivot and a residual that
                // refinement cannot remove.
                assert!(
                    inertia.zero >= 1
                        || (solver.regularized_pivots() >= 1
                            && solve_reveals_singularity(solver.as_mut(), &t)),
                    "{name}: singular matrix reported as {inertia:?}"
                );
                match solver.solve(&mut x) {
                    Ok(()) => assert!(x.iter().all(|v| v.is_finite()), "{name}: NaN solution"),
                    Err(e) => assert!(matches!(e, LinsolError::Singular { .. }), "{name}: {e}"),
                }
            }
            Err(e) => assert!(matches!(e, LinsolError::Factorization(_)), "{name}: {e}"),
        }
    }
}

#[test]
fn zero_matrix_has_only_zero_eigenvalues_or_only_regularised_pivots() {
    let mut t = Triplets::new(4);
    for i in 0..4 {
        t.push(i, i, 0.0);
    }
    for (name, mut solver) in all_solvers() {
        let inertia = factor(solver.as_mut(), &t).unwrap();
        if name.starts_with("faer") {
            assert_eq!(solver.regularized_pivots(), 4, "{name}");
            assert!(solve_reveals_singularity(solver.as_mut(), &t), "{name}");
        } else {
            assert_eq!(
                inertia,
                Inertia {
                    positive: 0,
                    negative: 0,
                    zero: 4
                },
                "{name}"
            );
        }
    }
}

/// Well-conditioned symmetric indefinite matrix: strongly diagonally dominant, mixed signs.
fn well_conditioned(n: usize, seed: u64) -> Triplets {
    let mut rng = Rng(seed);
    let mut t = Triplets::new(n);
    for i in 0..n {
        let sign = if i % 3 == 0 { -1.0 } else { 1.0 };
        t.push(i, i, sign * (8.0 + rng.next()));
        for _ in 0..3 {
            let j = rng.index(n);
            if j != i {
                t.push(i, j, rng.next());
            }
        }
    }
    t
}

#[test]
fn refined_solves_are_accurate_on_well_conditioned_systems() {
    for seed in 1..4u64 {
        let t = well_conditioned(80, seed);
        let b = rhs(t.n, seed + 100);
        for (name, mut solver) in all_solvers() {
            factor(solver.as_mut(), &t).unwrap();
            let mut x = b.clone();
            let r =
                solve_refined(solver.as_mut(), &t.pattern(), &t.values, &mut x, 5, 1e-14).unwrap();
            let bnorm = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let res = residual(&t, &x, &b);
            assert!(res <= 1e-12 * (1.0 + bnorm), "{name}: residual {res}");
            assert_eq!(r.residual, res, "{name}: reported residual");
        }
    }
}

#[test]
fn refinement_reduces_residual_against_unregularised_matrix() {
    // Factor the quasi-definite KKT with δ = 1e-4, refine against the δ = 0 matrix:
    // the first solve is off by about δ·|y|; refinement must recover the exact solution.
    let factored = kkt(60, 25, 0.0, 1e-4, 21);
    let exact = kkt(60, 25, 0.0, 0.0, 21);
    let b = rhs(factored.n, 8);
    for (name, mut solver) in all_solvers() {
        factor(solver.as_mut(), &factored).unwrap();
        let mut x = b.clone();
        let r = solve_refined(
            solver.as_mut(),
            &exact.pattern(),
            &exact.values,
            &mut x,
            20,
            1e-13,
        )
        .unwrap();
        assert!(r.initial_residual > 1e-7, "{name}: {r:?}");
        assert!(r.steps >= 1 && r.converged, "{name}: {r:?}");
        assert!(r.residual < 1e-5 * r.initial_residual, "{name}: {r:?}");
        assert_eq!(residual(&exact, &x, &b), r.residual);
    }
}

#[test]
fn refinement_reduces_residual_of_ill_conditioned_quasi_definite_system() {
    // δ = 1e-10: the unpivoted LDLᵀ loses about 5 digits, refinement recovers them.
    let t = kkt(60, 25, 0.0, 1e-10, 21);
    let b = rhs(t.n, 8);
    for (name, mut solver) in all_solvers() {
        factor(solver.as_mut(), &t).unwrap();
        let mut x = b.clone();
        let r = solve_refined(solver.as_mut(), &t.pattern(), &t.values, &mut x, 10, 1e-14).unwrap();
        assert!(r.residual <= 1e-12 * 4.0, "{name}: {r:?}");
        assert!(r.residual <= r.initial_residual, "{name}: {r:?}");
        if name.starts_with("faer") {
            assert!(r.initial_residual > 1e-9 && r.steps >= 1, "{name}: {r:?}");
        }
    }
}

/// KKT whose Hessian block is scaled by `factor` (H stays positive definite).
fn scaled_hessian_kkt(factor: f64, delta: f64) -> Triplets {
    let mut t = kkt(60, 25, 0.0, delta, 61);
    for k in 0..t.values.len() {
        if t.rows[k] < 60 {
            t.values[k] *= factor;
        }
    }
    t
}

#[test]
fn large_hessian_scale_keeps_small_regularisation_pivots() {
    // ‖K‖ ≈ 5e4 and δc = 1e-10: a zero tolerance of 1e-14·‖K‖ would take the −δc pivots (AMD
    // eliminates constraint rows first) for zeros and replace them, destroying the inertia.
    let t = scaled_hessian_kkt(1e4, 1e-10);
    let (expected, gap) = reference_inertia(&t);
    let wanted = Inertia {
        positive: 60,
        negative: 25,
        zero: 0,
    };
    assert_eq!(expected, wanted, "gap {gap:e}");
    assert!(gap > 1e-10, "gap {gap:e}");
    let b = rhs(t.n, 12);
    for (name, mut solver) in all_solvers() {
        assert_eq!(factor(solver.as_mut(), &t).unwrap(), expected, "{name}");
        let mut x = b.clone();
        let r = solve_refined(solver.as_mut(), &t.pattern(), &t.values, &mut x, 5, 1e-14).unwrap();
        // The residual floor is about ε·‖K‖·‖x‖ (‖y‖ ~ 1e4 here), far above 1e-14·‖b‖. The
        // pivoted backends meet it with room to spare; the multifrontal one accepts pivot
        // growth up to 1/u = 1e8 (IPOPT's MA27 threshold) and is held to the ratio asked for.
        if name.starts_with("multifrontal") {
            assert!(r.converged && r.residual < 1e-8, "{name}: {r:?}");
        } else {
            assert!(r.residual < 1e-9, "{name}: {r:?}");
        }
    }
}

#[test]
fn refinement_stops_immediately_when_first_solve_is_accurate() {
    let t = well_conditioned(30, 4);
    let mut solver = FaerLdlt::new();
    factor(&mut solver, &t).unwrap();
    let mut x = rhs(t.n, 1);
    let r = solve_refined(&mut solver, &t.pattern(), &t.values, &mut x, 3, 1e-10).unwrap();
    assert_eq!(r.steps, 0);
    assert!(r.converged && r.residual == r.initial_residual);
}

#[test]
fn duplicate_entries_are_summed() {
    let merged = well_conditioned(40, 6);
    let mut split = Triplets::new(merged.n);
    for k in 0..merged.values.len() {
        let (r, c, v) = (merged.rows[k], merged.cols[k], merged.values[k]);
        split.push(r, c, 0.75 * v);
        split.push(r, c, 0.25 * v);
    }
    // Dyadic splits sum back exactly, so both factorisations see identical matrices.
    let b = rhs(merged.n, 2);
    for ((name, mut a), (_, mut s)) in all_solvers().into_iter().zip(all_solvers()) {
        let ia = factor(a.as_mut(), &merged).unwrap();
        let is = factor(s.as_mut(), &split).unwrap();
        assert_eq!(ia, is, "{name}");
        let (mut xa, mut xs) = (b.clone(), b.clone());
        a.solve(&mut xa).unwrap();
        s.solve(&mut xs).unwrap();
        assert!(residual(&merged, &xs, &b) < 1e-12, "{name}");
        let diff = xa
            .iter()
            .zip(&xs)
            .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
        assert!(diff < 1e-13, "{name}: {diff}");
    }
}

#[test]
fn matvec_sums_duplicates_and_mirrors_the_lower_triangle() {
    let pattern = SymmetricPattern::new(2, vec![0, 1, 1, 1], vec![0, 0, 0, 1]);
    let mut y = [0.0; 2];
    symmetric_matvec(&pattern, &[2.0, 1.0, 0.5, 3.0], &[1.0, 10.0], &mut y);
    assert_eq!(y, [2.0 + 1.5 * 10.0, 1.5 + 30.0]);
}

#[test]
fn refactorisation_reuses_the_symbolic_analysis() {
    let first = kkt(70, 30, 0.0, 1e-8, 31);
    let second = Triplets {
        values: revalue(&first, 70, 5.0),
        ..first.clone()
    };
    let b = rhs(first.n, 4);
    for (name, mut solver) in all_solvers() {
        factor(solver.as_mut(), &first).unwrap();
        let inertia = solver.factor(&second.values).unwrap();
        assert_eq!(inertia, reference_inertia(&second).0, "{name}");
        let mut x = b.clone();
        solver.solve(&mut x).unwrap();
        let mut fresh = b.clone();
        let mut other = all_solvers()
            .into_iter()
            .find(|(n, _)| *n == name)
            .unwrap()
            .1;
        factor(other.as_mut(), &second).unwrap();
        other.solve(&mut fresh).unwrap();
        assert_eq!(
            x, fresh,
            "{name}: refactor must equal a fresh factorisation bit for bit"
        );
        assert!(residual(&second, &x, &b) < 1e-6, "{name}");
    }
}

/// New values on the pattern of `base`: Hessian diagonal shifted by −σ (H becomes indefinite),
/// off-diagonals rescaled.
fn revalue(base: &Triplets, nx: usize, sigma: f64) -> Vec<f64> {
    (0..base.values.len())
        .map(
            |k| match (base.rows[k] == base.cols[k], base.rows[k] < nx) {
                (true, true) => base.values[k] - sigma,
                (true, false) => base.values[k],
                (false, _) => 1.1 * base.values[k],
            },
        )
        .collect()
}

#[test]
fn same_input_gives_same_bits() {
    let t = kkt(80, 30, 3.0, 1e-8, 50);
    let b = rhs(t.n, 5);
    for (name, mut solver) in all_solvers() {
        factor(solver.as_mut(), &t).unwrap();
        let mut x1 = b.clone();
        solver.solve(&mut x1).unwrap();
        solver.factor(&t.values).unwrap();
        let mut x2 = b.clone();
        solver.solve(&mut x2).unwrap();
        let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&x1), bits(&x2), "{name}");
    }
}

#[test]
fn factor_kinds_are_honoured() {
    let t = kkt(40, 10, 0.0, 1e-8, 1);
    let mut sup = faer_with(FactorKind::Supernodal);
    let mut simp = faer_with(FactorKind::Simplicial);
    assert_eq!(sup.is_supernodal(), None);
    factor(&mut sup, &t).unwrap();
    factor(&mut simp, &t).unwrap();
    assert_eq!(sup.is_supernodal(), Some(true));
    assert_eq!(simp.is_supernodal(), Some(false));
    assert!(sup.factor_nnz().unwrap() >= t.n);
}

#[test]
fn dense_lblt_pivots_through_a_zero_diagonal() {
    let mut t = Triplets::new(2);
    t.push(0, 0, 0.0);
    t.push(1, 0, 2.0);
    t.push(1, 1, 0.0);
    let mut solver = DenseLblt::new();
    assert_eq!(
        factor(&mut solver, &t).unwrap(),
        Inertia {
            positive: 1,
            negative: 1,
            zero: 0
        }
    );
    let mut x = vec![4.0, 6.0];
    solver.solve(&mut x).unwrap();
    assert_eq!(x, vec![3.0, 2.0]);
}

fn assert_invalid_pattern(pattern: SymmetricPattern, what: &str) {
    assert!(pattern.validate().is_err(), "{what}: validate");
    for (name, mut solver) in all_solvers() {
        let err = solver.analyze(&pattern).unwrap_err();
        assert!(
            matches!(
                err,
                LinsolError::InvalidEntry { .. } | LinsolError::PatternLength { .. }
            ),
            "{name} {what}: {err}"
        );
        assert_eq!(
            solver.factor(&[]).unwrap_err(),
            LinsolError::NotAnalyzed,
            "{name} {what}"
        );
    }
}

#[test]
fn invalid_patterns_are_rejected() {
    assert_invalid_pattern(SymmetricPattern::new(3, vec![0], vec![1]), "row < col");
    assert_invalid_pattern(SymmetricPattern::new(3, vec![3], vec![0]), "row >= n");
    assert_invalid_pattern(SymmetricPattern::new(3, vec![5], vec![4]), "col >= n");
    assert_invalid_pattern(
        SymmetricPattern::new(3, vec![0, 1], vec![0]),
        "length mismatch",
    );
    let err = SymmetricPattern::new(3, vec![1, 0], vec![0, 2])
        .validate()
        .unwrap_err();
    assert!(
        matches!(
            err,
            LinsolError::InvalidEntry {
                entry: 1,
                row: 0,
                col: 2,
                ..
            }
        ),
        "{err}"
    );
}

#[test]
fn every_misuse_returns_an_error() {
    let t = well_conditioned(5, 1);
    for (name, mut s) in all_solvers() {
        let mut x = vec![1.0; 5];
        assert_eq!(
            s.factor(&t.values).unwrap_err(),
            LinsolError::NotAnalyzed,
            "{name}"
        );
        assert_eq!(
            s.solve(&mut x).unwrap_err(),
            LinsolError::NotAnalyzed,
            "{name}"
        );
        s.analyze(&t.pattern()).unwrap();
        assert_eq!(
            s.solve(&mut x).unwrap_err(),
            LinsolError::NotFactored,
            "{name}"
        );
        let short = &t.values[1..];
        assert!(
            matches!(s.factor(short), Err(LinsolError::ValueCount { .. })),
            "{name}"
        );
        let mut nan = t.values.clone();
        nan[2] = f64::NAN;
        let err = s.factor(&nan).unwrap_err();
        assert!(
            matches!(err, LinsolError::NonFiniteValue { entry: 2, .. }),
            "{name}: {err}"
        );
        assert_eq!(
            s.solve(&mut x).unwrap_err(),
            LinsolError::NotFactored,
            "{name}"
        );
        s.factor(&t.values).unwrap();
        let mut wrong = vec![1.0; 4];
        let err = s.solve(&mut wrong).unwrap_err();
        assert_eq!(
            err,
            LinsolError::RhsLength {
                expected: 5,
                got: 4
            },
            "{name}"
        );
        let err = solve_refined(s.as_mut(), &t.pattern(), &t.values, &mut wrong, 2, 1e-12);
        assert!(matches!(err, Err(LinsolError::RhsLength { .. })), "{name}");
        let err = solve_refined(s.as_mut(), &t.pattern(), short, &mut x, 2, 1e-12);
        assert!(matches!(err, Err(LinsolError::ValueCount { .. })), "{name}");
        s.solve(&mut x).unwrap();
    }
}

#[test]
fn new_analysis_invalidates_the_factorisation() {
    let t = well_conditioned(6, 2);
    for (name, mut s) in all_solvers() {
        factor(s.as_mut(), &t).unwrap();
        s.analyze(&t.pattern()).unwrap();
        let mut x = vec![1.0; 6];
        assert_eq!(
            s.solve(&mut x).unwrap_err(),
            LinsolError::NotFactored,
            "{name}"
        );
    }
}

#[test]
fn linear_solver_choice_parses_and_builds() {
    assert_eq!(
        "faer".parse::<LinearSolverChoice>().unwrap(),
        LinearSolverChoice::Faer
    );
    assert_eq!(
        " Dense ".parse::<LinearSolverChoice>().unwrap(),
        LinearSolverChoice::Dense
    );
    assert_eq!(
        "MultiFrontal".parse::<LinearSolverChoice>().unwrap(),
        LinearSolverChoice::Multifrontal
    );
    let err = "ma57".parse::<LinearSolverChoice>().unwrap_err();
    assert_eq!(err, LinsolError::UnknownSolver("ma57".into()));
    assert!(err.to_string().contains("\"multifrontal\""), "{err}");
    assert_eq!(LinearSolverChoice::default(), LinearSolverChoice::Faer);
    assert_eq!(
        LinearSolverChoice::Faer.build(Ordering::Auto).name(),
        "faer-ldlt"
    );
    assert_eq!(
        LinearSolverChoice::Dense.build(Ordering::Auto).name(),
        "dense-lblt"
    );
    assert_eq!(
        LinearSolverChoice::Multifrontal
            .build(Ordering::Auto)
            .name(),
        "multifrontal-ldlt"
    );
    assert_eq!(LinearSolverChoice::Dense.to_string(), "dense");
    let json = serde_json::to_string(&Inertia {
        positive: 2,
        negative: 1,
        zero: 0,
    })
    .unwrap();
    assert_eq!(json, r#"{"positive":2,"negative":1,"zero":0}"#);
}

#[test]
fn missing_diagonal_entries_are_structural_zeros() {
    // Pattern without diagonal entries: [[0, 1], [1, 0]] ⊕ [3].
    let pattern = SymmetricPattern::new(3, vec![1, 2], vec![0, 2]);
    let values = [1.0, 3.0];
    for (name, mut s) in all_solvers() {
        s.analyze(&pattern).unwrap();
        let inertia = s.factor(&values).unwrap();
        if name == "dense" {
            assert_eq!(
                inertia,
                Inertia {
                    positive: 2,
                    negative: 1,
                    zero: 0
                },
                "{name}"
            );
        } else {
            assert!(
                inertia.zero > 0 || inertia.positive == 2,
                "{name}: {inertia:?}"
            );
        }
    }
}

/// A KKT matrix of a problem with linear unbounded variables: `[[H, Aᵀ], [A, 0]]` where the
/// first `free` variables have a zero diagonal (no curvature, no barrier term), the rest a
/// diagonal in [1, 3], A dense enough (4 entries per row plus one on a free variable) that AMD
/// puts zero diagonals into fronts before their constraints.
fn kkt_with_free_variables(nx: usize, free: usize, m: usize, seed: u64) -> Triplets {
    let mut rng = Rng(seed);
    let mut t = Triplets::new(nx + m);
    for i in 0..nx {
        let d = if i < free { 0.0 } else { 2.0 + rng.next() };
        t.push(i, i, d);
    }
    for i in 0..m {
        t.push(nx + i, i % free, 1.0 + 0.5 * rng.next());
        for _ in 0..4 {
            t.push(nx + i, rng.index(nx), rng.next());
        }
        t.push(nx + i, nx + i, 0.0);
    }
    t
}

#[test]
fn the_multifrontal_solver_pivots_exact_zero_blocks_with_the_true_inertia() {
    let cases = [
        ("random KKT, δc = 0, H PD", kkt(80, 30, 0.0, 0.0, 71)),
        (
            "random KKT, δc = 0, H indefinite",
            kkt(80, 30, 3.5, 0.0, 72),
        ),
        (
            "free linear variables",
            kkt_with_free_variables(120, 40, 60, 73),
        ),
        (
            "free linear variables, larger",
            kkt_with_free_variables(400, 150, 250, 74),
        ),
    ];
    for (what, t) in cases {
        let (expected, gap) = reference_inertia(&t);
        assert!(
            gap > 1e-10,
            "{what}: reference too close to singular ({gap:e})"
        );
        let mut solver = MultifrontalLdlt::new();
        assert_eq!(factor(&mut solver, &t).unwrap(), expected, "{what}");
        // The pivoted factor itself solves to the IPM's accuracy (residual_ratio_max 1e-10;
        // growth up to 1/u = 1e8 is allowed), and one or two refinement steps reach rounding
        // level: no regularisation to undo, unlike faer's LDLᵀ.
        let b = rhs(t.n, 9);
        let mut x = b.clone();
        let r = solve_refined(&mut solver, &t.pattern(), &t.values, &mut x, 0, 0.0).unwrap();
        assert!(r.ratio < 1e-10, "{what}: unrefined {r:?}");
        let mut x = b.clone();
        let r = solve_refined(&mut solver, &t.pattern(), &t.values, &mut x, 2, 1e-15).unwrap();
        assert!(r.ratio < 1e-14, "{what}: refined {r:?}");
    }
}

#[test]
fn increasing_the_quality_raises_the_pivot_threshold_up_to_pivtolmax() {
    // Tiny diagonal entries against O(1) couplings: u = 1e-8 takes them as 1×1 pivots (growth
    // ~1e8), u = 1e-4 pairs them in 2×2 blocks.
    let n = 6;
    let (mut rows, mut cols, mut values) = (vec![], vec![], vec![]);
    for j in 0..n {
        for i in j..n {
            rows.push(i);
            cols.push(j);
            values.push(if i == j {
                3e-8 * (1.0 + j as f64)
            } else {
                ((i * 7 + j * 3) % 11) as f64 / 5.0 - 1.1
            });
        }
    }
    let pattern = SymmetricPattern::new(n, rows, cols);
    let b = rhs(n, 3);
    let unrefined_ratio = |solver: &mut MultifrontalLdlt| {
        let inertia = solver.factor(&values).unwrap();
        let mut x = b.clone();
        let r = solve_refined(solver, &pattern, &values, &mut x, 0, 0.0).unwrap();
        (inertia, r.ratio)
    };
    let mut solver = MultifrontalLdlt::new();
    solver.analyze(&pattern).unwrap();
    let (inertia, before) = unrefined_ratio(&mut solver);
    // u: 1e-8 → 1e-6 → 3.2e-5 → 1e-4 (IPOPT's ma27_pivtolmax), then no further.
    for step in 0..3 {
        assert!(solver.increase_quality(), "step {step}");
    }
    assert!(!solver.increase_quality());
    let (inertia_after, after) = unrefined_ratio(&mut solver);
    assert_eq!(inertia, inertia_after);
    assert!(
        before > 1e-12 && after < before / 100.0,
        "unrefined residual ratio {before:e} at u = 1e-8, {after:e} at 1e-4"
    );
    assert!(!FaerLdlt::new().increase_quality());
    assert!(!DenseLblt::new().increase_quality());
}
