//! The exact Lagrangian Hessian made positive definite for the QP, which clarabel needs
//! convex. Near a solution ∇²L is usually positive definite only on the null space of the
//! active constraints' gradients, so two remedies are tried in turn:
//!
//! 1. B = ∇²L + ρ (Σ_{i∈A} J_iᵀJ_i + Σ_{j∈V} e_j e_jᵀ) over the rows A and the bounds V
//!    predicted active (the equalities and what was active at the last QP). On the QP's
//!    active face J_i d and d_j are fixed, so the term only adds a constant there and the step
//!    is the one of the unmodified QP, while for ρ large enough B is positive definite when
//!    the reduced Hessian is (Debreu's lemma). The multipliers λ̃, z̃ of the modified QP give
//!    λ_i = λ̃_i + ρ (J d)_i, and z_U,j = z̃_U,j + ρ d_j or z_L,j = z̃_L,j − ρ d_j. Only rows
//!    within a fill budget can be in A (a dense row would make the QP dense).
//! 2. Failing that, B = ∇²L + ρ(…) + δI with the smallest δ of IPOPT's δ_w schedule
//!    (Wächter & Biegler 2006, Algorithm IC) and its settings (`first_hessian_perturbation`,
//!    `perturb_inc_fact*`, `perturb_dec_fact`, `min/max_hessian_perturbation`), a large ρ on
//!    the equality rows and a moderate one on the inequalities and bounds ([`Weights`]).
//!
//! Positive definiteness is read from the inertia of `linsol`'s LDLᵀ factorisation, the
//! interior-point method's machinery.

use crate::linsol::{FaerLdlt, LinsolError, Ordering, SymmetricPattern, SymmetricSolver};
use crate::solve::Settings;

/// The constraint rows and the variable bounds predicted active.
#[derive(Clone, Copy)]
pub struct Active<'a> {
    /// `rows[i]`: row i of the Jacobian.
    pub rows: &'a [bool],
    /// `bounds[j]`: a bound of variable j.
    pub bounds: &'a [bool],
}

/// The values of ρ tried, relative to max(1, ‖∇²L‖∞ / max_i ‖J_i‖²).
const PENALTIES: [f64; 5] = [1.0, 1e2, 1e4, 1e6, 1e8];
/// ρ kept beside δI on the equality rows when no ρ alone makes B positive definite (the
/// reduced Hessian is not): it removes the negative curvature across the active
/// constraints, so δ only needs to cover the reduced Hessian's, as the interior-point
/// method's δ_w does. The larger ρ, the less of that curvature is left to δ (on the robot
/// arm, robot-200, the δ needed fell from 0.16 at ρ = 10² to 5·10⁻⁴ at 10⁴, and the solve
/// from a crawl of more than 600 iterations of steps shortened by δ to 8 iterations), but the
/// worse B is conditioned: where clarabel cannot solve a QP shifted beside the large ρ
/// (catmix: NumericalError at ρ/δ ≈ 10¹⁰), the iteration is repeated with the moderate one
/// ([`Convexifier::moderate_shifted_penalty`]).
const LARGE_SHIFTED_PENALTY: f64 = 1e4;
/// ρ beside δI on the inequality rows and bounds, and on the equality rows of a QP the
/// large one makes too ill-conditioned.
const MODERATE_SHIFTED_PENALTY: f64 = 1e2;

/// The most entries the rows' products JᵢᵀJᵢ may add to B's pattern:
/// max(`FILL_FLOOR`, `FILL_FACTOR` · (n + nnz ∇²L + nnz J)). A row with a dense gradient would
/// make B, and so the QP's KKT matrix, dense (the hanging chain's one row over all n variables
/// adds n²/2 entries and turns each clarabel iteration into a dense factorisation); rows past
/// the budget are left to the δI shift. Rows are admitted shortest first.
const FILL_FACTOR: usize = 2;
/// A dense block of about 140 × 140 costs little to factorise whatever the problem's size.
const FILL_FLOOR: usize = 10_000;

/// Builds B for each new Hessian on a pattern that holds ∇²L and the admitted rows' JᵢᵀJᵢ.
pub struct Convexifier {
    n: usize,
    hessian_nnz: usize,
    /// For each entry of the rows' outer products (after the Hessian's entries): the
    /// Jacobian entries (k₁, k₂) it multiplies and their row.
    products: Vec<(usize, usize, usize)>,
    /// The row of each Jacobian entry.
    jacobian_rows: Vec<usize>,
    /// `penalised[i]`: row i's JᵢᵀJᵢ is in B's pattern.
    penalised: Vec<bool>,
    rows: Vec<usize>,
    cols: Vec<usize>,
    /// B's values on (`rows`, `cols`), then δ on the diagonal for the factorisation.
    values: Vec<f64>,
    /// ρ on the variables whose bound is predicted active.
    extra: Vec<f64>,
    diagonal: Vec<f64>,
    solver: FaerLdlt,
    last_delta: f64,
    /// The ρ of the shift stage on equality rows, relative to
    /// [`Convexifier::penalty_scale`].
    shifted_penalty: f64,
    /// `equalities[i]`: row i is an equality.
    equalities: Vec<bool>,
}

/// (row, column) of an entry of B's lower triangle.
type Position = (usize, usize);

/// The rows' outer-product entries within the fill budget, one per product term (entries at
/// the same position sum), and which rows were admitted.
struct Products {
    positions: Vec<Position>,
    /// The Jacobian entries (k₁, k₂) each entry multiplies and their row.
    terms: Vec<(usize, usize, usize)>,
    penalised: Vec<bool>,
}

impl Products {
    fn new(n: usize, hessian_nnz: usize, jacobian: (&[usize], &[usize])) -> Self {
        let m = jacobian.0.iter().max().map_or(0, |&r| r + 1);
        let mut by_row: Vec<Vec<usize>> = vec![Vec::new(); m];
        for (k, &r) in jacobian.0.iter().enumerate() {
            by_row[r].push(k);
        }
        let position = |k1: usize, k2: usize| {
            let (c1, c2) = (jacobian.1[k1], jacobian.1[k2]);
            (c1.max(c2), c1.min(c2))
        };
        let row_pairs = |entries: &[usize]| -> Vec<(usize, usize)> {
            let pairs = entries.iter().enumerate();
            pairs
                .flat_map(|(a, &k1)| entries[..=a].iter().map(move |&k2| (k1, k2)))
                .collect()
        };
        let budget = FILL_FLOOR.max(FILL_FACTOR * (n + hessian_nnz + jacobian.0.len()));
        let mut order: Vec<usize> = (0..m).collect();
        order.sort_by_key(|&i| (by_row[i].len(), i));
        let mut distinct = std::collections::HashSet::new();
        let mut penalised = vec![false; m];
        for i in order {
            let pairs = row_pairs(&by_row[i]);
            let fresh: std::collections::HashSet<Position> = pairs
                .iter()
                .map(|&(k1, k2)| position(k1, k2))
                .filter(|at| !distinct.contains(at))
                .collect();
            if distinct.len() + fresh.len() <= budget {
                distinct.extend(fresh);
                penalised[i] = true;
            }
        }
        let mut positions = Vec::new();
        let mut terms = Vec::new();
        for (i, entries) in by_row.iter().enumerate().filter(|&(i, _)| penalised[i]) {
            for (k1, k2) in row_pairs(entries) {
                positions.push(position(k1, k2));
                terms.push((k1, k2, i));
            }
        }
        Self {
            positions,
            terms,
            penalised,
        }
    }
}

/// The Hessian could not be made positive definite below `max_hessian_perturbation`.
#[derive(Debug, Clone, PartialEq)]
pub struct NotConvexifiable {
    /// The largest δ tried.
    pub delta: f64,
}

/// A positive definite B: its values on [`Convexifier::pattern`] and what to add to its
/// diagonal, with the δ and ρ that made it.
pub struct Convexified<'a> {
    /// B's values without the diagonal additions.
    pub values: &'a [f64],
    /// δ + ρ [j ∈ V] for each variable j.
    pub diagonal: &'a [f64],
    /// δ ≥ 0 of the shift δI.
    pub delta: f64,
    /// The weights ρ ≥ 0 of the active-set term.
    pub rho: Weights,
    /// δ > 0 was found beside the large ρ of the shift stage on an equality row, so a QP
    /// solver failing on B may be failing on its conditioning
    /// ([`Convexifier::moderate_shifted_penalty`]).
    pub shifted_beside_large_penalty: bool,
}

/// The weights ρ of the active-set term: on the equality rows, and on the inequality rows
/// and bounds predicted active. They differ beside δI, where an equality row takes the
/// large ρ ([`LARGE_SHIFTED_PENALTY`]) and the others the moderate one: an equality is
/// active at every step, so its term never changes the step, while an inequality or bound
/// that the step should leave is held back by ρ (J_i d)² or ρ d_j² (on the glider, the
/// large ρ there too made 120 iterations 795).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Weights {
    /// ρ on the equality rows.
    pub equalities: f64,
    /// ρ on the inequality rows and the bounds.
    pub others: f64,
}

impl Weights {
    /// ρ on every row and bound.
    fn uniform(rho: f64) -> Self {
        Self {
            equalities: rho,
            others: rho,
        }
    }

    /// ρ on a row that is an equality or not.
    pub fn on_row(&self, equality: bool) -> f64 {
        if equality {
            self.equalities
        } else {
            self.others
        }
    }
}

impl Convexifier {
    /// A convexifier for Hessians on the lower-triangle pattern `hessian` and Jacobians on
    /// the pattern `jacobian` (rows, columns) of an NLP with n variables whose rows i with
    /// `equalities[i]` are equalities.
    pub fn new(
        n: usize,
        hessian: (&[usize], &[usize]),
        jacobian: (&[usize], &[usize]),
        equalities: &[bool],
        ordering: Ordering,
    ) -> Result<Self, LinsolError> {
        let hessian_nnz = hessian.0.len();
        let products = Products::new(n, hessian_nnz, jacobian);
        let (mut rows, mut cols) = (hessian.0.to_vec(), hessian.1.to_vec());
        rows.extend(products.positions.iter().map(|&(r, _)| r));
        cols.extend(products.positions.iter().map(|&(_, c)| c));
        let pattern = SymmetricPattern::new(
            n,
            rows.iter().copied().chain(0..n).collect(),
            cols.iter().copied().chain(0..n).collect(),
        );
        pattern.validate()?;
        let mut solver = FaerLdlt::with_ordering(ordering);
        solver.analyze(&pattern)?;
        Ok(Self {
            n,
            hessian_nnz,
            products: products.terms,
            jacobian_rows: jacobian.0.to_vec(),
            penalised: products.penalised,
            values: vec![0.0; pattern.nnz()],
            extra: vec![0.0; n],
            diagonal: vec![0.0; n],
            rows,
            cols,
            solver,
            last_delta: 0.0,
            shifted_penalty: LARGE_SHIFTED_PENALTY,
            equalities: equalities.to_vec(),
        })
    }

    /// The lower-triangle pattern of B: the Hessian's entries, then the rows' products.
    pub fn pattern(&self) -> (&[usize], &[usize]) {
        (&self.rows, &self.cols)
    }

    /// `penalised()[i]`: row i can carry the active-set term (it is within the fill budget).
    pub fn penalised(&self) -> &[bool] {
        &self.penalised
    }

    /// A positive definite B from the Hessian values `hessian`, the Jacobian values
    /// `jacobian`, the rows predicted active (`rows[i]`) and the variables whose bound is
    /// (`bounds[j]`).
    pub fn convexify(
        &mut self,
        hessian: &[f64],
        jacobian: &[f64],
        active: Active<'_>,
        s: &Settings,
    ) -> Result<Convexified<'_>, NotConvexifiable> {
        let (rho, delta) = self.find(hessian, jacobian, active, s)?;
        let b = self.rows.len();
        for (d, &e) in self.diagonal.iter_mut().zip(&self.extra) {
            *d = delta + e;
        }
        let equality_active = (active.rows.iter().zip(&self.equalities)).any(|(&a, &e)| a && e);
        Ok(Convexified {
            values: &self.values[..b],
            diagonal: &self.diagonal,
            delta,
            rho,
            shifted_beside_large_penalty: delta > 0.0
                && equality_active
                && self.shifted_penalty == LARGE_SHIFTED_PENALTY,
        })
    }

    /// The Hessian `hessian` itself on B's pattern, the rows' products 0: the matrix of a QP
    /// solved on its active face, where positive definiteness on the face is enough and is
    /// read from the face's own inertia ([`super::qp::QpSubproblem::solve_on_last_face`]).
    pub fn unmodified(&mut self, hessian: &[f64]) -> &[f64] {
        let b = self.rows.len();
        self.values[..self.hessian_nnz].copy_from_slice(hessian);
        self.values[self.hessian_nnz..b].fill(0.0);
        &self.values[..b]
    }

    /// Whether the shift stage keeps the moderate ρ beside δI (for a QP the QP solver could
    /// not solve with B shifted beside the large one) or the large one.
    pub fn moderate_shifted_penalty(&mut self, moderate: bool) {
        self.shifted_penalty = if moderate {
            MODERATE_SHIFTED_PENALTY
        } else {
            LARGE_SHIFTED_PENALTY
        };
    }

    fn find(
        &mut self,
        hessian: &[f64],
        jacobian: &[f64],
        active: Active<'_>,
        s: &Settings,
    ) -> Result<(Weights, f64), NotConvexifiable> {
        let mut rho = Weights::default();
        self.fill(hessian, jacobian, active, rho);
        if self.positive_definite(0.0) {
            return Ok((rho, 0.0));
        }
        if active.rows.iter().chain(active.bounds).any(|&a| a) {
            let scale = self.penalty_scale(hessian, jacobian);
            for penalty in PENALTIES.map(|p| Weights::uniform(p * scale)) {
                self.fill(hessian, jacobian, active, penalty);
                if self.positive_definite(0.0) {
                    return Ok((penalty, 0.0));
                }
            }
            rho = Weights {
                equalities: self.shifted_penalty * scale,
                others: MODERATE_SHIFTED_PENALTY * scale,
            };
            self.fill(hessian, jacobian, active, rho);
        }
        self.shift(s).map(|delta| (rho, delta))
    }

    /// max(1, ‖∇²L‖∞ / max_i ‖J_i‖²): ρ JᵢᵀJᵢ then competes with the Hessian from ρ = 1·scale.
    fn penalty_scale(&self, hessian: &[f64], jacobian: &[f64]) -> f64 {
        let h = hessian.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let mut row_norms = vec![0.0; self.penalised.len()];
        for (&i, &v) in self.jacobian_rows.iter().zip(jacobian) {
            if self.penalised[i] {
                row_norms[i] += v * v;
            }
        }
        let j = row_norms.iter().fold(0.0f64, |a, &v| a.max(v));
        if j > 0.0 { (h / j).max(1.0) } else { 1.0 }
    }

    fn fill(&mut self, hessian: &[f64], jacobian: &[f64], active: Active<'_>, rho: Weights) {
        self.values[..self.hessian_nnz].copy_from_slice(hessian);
        let products = &mut self.values[self.hessian_nnz..self.rows.len()];
        for (v, &(k1, k2, i)) in products.iter_mut().zip(&self.products) {
            *v = if active.rows[i] {
                rho.on_row(self.equalities[i]) * jacobian[k1] * jacobian[k2]
            } else {
                0.0
            };
        }
        for (e, &a) in self.extra.iter_mut().zip(active.bounds) {
            *e = if a { rho.others } else { 0.0 };
        }
    }

    /// The first δ of the schedule that makes B + δI positive definite.
    fn shift(&mut self, s: &Settings) -> Result<f64, NotConvexifiable> {
        let mut delta = if self.last_delta == 0.0 {
            s.first_hessian_perturbation
        } else {
            (s.perturb_dec_fact * self.last_delta).max(s.min_hessian_perturbation)
        };
        let grow = if self.last_delta == 0.0 {
            s.perturb_inc_fact_first
        } else {
            s.perturb_inc_fact
        };
        let mut first_trial = self.last_delta > 0.0;
        while delta <= s.max_hessian_perturbation {
            if self.positive_definite(delta) {
                if first_trial {
                    delta = self.smaller_shift(delta, s);
                }
                self.last_delta = delta;
                return Ok(delta);
            }
            first_trial = false;
            delta *= grow;
        }
        Err(NotConvexifiable { delta })
    }

    /// The smallest of δ κ_w⁻, δ κ_w⁻³, δ κ_w⁻⁷, … (the decrease squared at each success, so
    /// at most a handful of factorisations reach `min_hessian_perturbation`) that keeps
    /// B + δI positive definite, or `delta` itself.
    ///
    /// Algorithm IC starts from the last δ decreased once; the interior-point method first
    /// tries δ = 0 at every iteration, and its barrier term Σ adds curvature, so that start
    /// only costs it a factorisation. For the QP's B it is the whole modification: a δ that
    /// one indefinite Hessian raised to 10³ fell by κ_w⁻ = 1/3 per iteration, each step a
    /// short, gradient-like one; a warm-started gait solve (MCOT, parallel, r = 2, V = 0.9,
    /// N = 20) stopped at 3000 iterations where it now takes 20.
    fn smaller_shift(&mut self, mut delta: f64, s: &Settings) -> f64 {
        let mut decrease = s.perturb_dec_fact;
        loop {
            let next = delta * decrease;
            if next < s.min_hessian_perturbation || !self.positive_definite(next) {
                return delta;
            }
            delta = next;
            decrease *= decrease;
        }
    }

    fn positive_definite(&mut self, delta: f64) -> bool {
        let b = self.rows.len();
        for (v, &e) in self.values[b..].iter_mut().zip(&self.extra) {
            *v = delta + e;
        }
        // A pivot the factor had to regularise is a zero eigenvalue here: B + δI is then
        // singular, not definite.
        match self.solver.factor(&self.values) {
            Ok(inertia) => inertia.is(self.n, 0) && self.solver.regularized_pivots() == 0,
            Err(_) => false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_definite_hessian_is_kept_and_an_indefinite_one_is_shifted_past_its_eigenvalue() {
        // [[2, 1], [1, 2]] has eigenvalues 1 and 3; [[1, 2], [2, 1]] has −1 and 3.
        let (rows, cols) = ([0, 1, 1], [0, 0, 1]);
        let mut c = Convexifier::new(2, (&rows, &cols), (&[], &[]), &[], Ordering::Auto).unwrap();
        let s = Settings::default();
        let none = Active {
            rows: &[],
            bounds: &[false, false],
        };
        let b = c.convexify(&[2.0, 1.0, 2.0], &[], none, &s).unwrap();
        assert_eq!((b.delta, b.rho), (0.0, Weights::default()));
        let delta = c.convexify(&[1.0, 2.0, 1.0], &[], none, &s).unwrap().delta;
        assert!(delta > 1.0, "δ = {delta} must exceed the eigenvalue −1");
        assert!(
            delta / s.perturb_inc_fact_first <= 1.0,
            "δ = {delta}: the trial before it works too"
        );
    }

    #[test]
    fn after_a_large_shift_the_next_hessian_gets_the_shift_it_needs() {
        // [[1, 101], [101, 1]] has the eigenvalue −100: δ = 10⁴ on the schedule 10⁻⁴ · 100ᵏ.
        // [[1, 1.01], [1.01, 1]] (eigenvalue −0.01) is definite with δ₁₀₀₀₀ / 3 too, but needs
        // far less.
        let (rows, cols) = ([0, 1, 1], [0, 0, 1]);
        let mut c = Convexifier::new(2, (&rows, &cols), (&[], &[]), &[], Ordering::Auto).unwrap();
        let s = Settings::default();
        let none = Active {
            rows: &[],
            bounds: &[false, false],
        };
        let large = c
            .convexify(&[1.0, 101.0, 1.0], &[], none, &s)
            .unwrap()
            .delta;
        assert!(large > 100.0);
        let small = c.convexify(&[1.0, 1.01, 1.0], &[], none, &s).unwrap().delta;
        assert!(small > 0.01, "δ = {small} must exceed the eigenvalue −0.01");
        assert!(
            small < s.perturb_dec_fact * large / 100.0,
            "δ = {small} after {large}"
        );
    }

    #[test]
    fn beside_the_shift_an_equality_row_takes_the_large_weight_and_an_inequality_the_moderate() {
        // H = [[−100, 100], [100, −0.01]] with the active row J = (1, 0): the reduced Hessian
        // (on x₁) is −0.01, so no ρ alone makes B definite. Beside ρ, B + δI is definite for
        // δ > 0.01 + 100² / (ρ − 100), with ρ relative to ‖H‖∞ / ‖J‖² = 100: δ > 1.02 with the
        // moderate weight 10², δ > 0.02 with the large 10⁴ (the schedule tries 10⁻⁴, 10⁻², 1,
        // 10², …).
        let (rows, cols) = ([0, 1, 1], [0, 0, 1]);
        let h = [-100.0, 100.0, -0.01];
        let row = Active {
            rows: &[true],
            bounds: &[false, false],
        };
        let s = Settings::default();
        let delta = |equality: bool| {
            let mut c =
                Convexifier::new(2, (&rows, &cols), (&[0], &[0]), &[equality], Ordering::Auto)
                    .unwrap();
            let b = c.convexify(&h, &[1.0], row, &s).unwrap();
            (b.delta, b.rho)
        };
        let (on_equality, rho) = delta(true);
        assert_eq!(rho.equalities, LARGE_SHIFTED_PENALTY * 100.0);
        assert!(
            (0.02..1.02).contains(&on_equality),
            "δ = {on_equality} beside ρ = {rho:?}"
        );
        let (on_inequality, rho) = delta(false);
        assert_eq!(rho.others, MODERATE_SHIFTED_PENALTY * 100.0);
        assert!(
            on_inequality > 1.02,
            "δ = {on_inequality} beside ρ = {rho:?}"
        );
    }

    #[test]
    fn a_hessian_definite_on_the_constraints_null_space_gets_the_constraint_term() {
        // H = diag(1, −1) with the active row J = (0, 1): positive on J's null space, so
        // H + ρJᵀJ = diag(1, ρ − 1) is definite for ρ > 1 without any shift.
        let (rows, cols) = ([0, 1], [0, 1]);
        let mut c =
            Convexifier::new(2, (&rows, &cols), (&[0], &[1]), &[false], Ordering::Auto).unwrap();
        let row = Active {
            rows: &[true],
            bounds: &[false, false],
        };
        let b = c
            .convexify(&[1.0, -1.0], &[1.0], row, &Settings::default())
            .unwrap();
        assert_eq!(b.delta, 0.0);
        assert!(b.rho.others > 1.0);
        assert_eq!(b.values, &[1.0, -1.0, b.rho.others]);
        // The same with the bound of x₁ active instead: ρ on the diagonal.
        let bound = Active {
            rows: &[false],
            bounds: &[false, true],
        };
        let b = c
            .convexify(&[1.0, -1.0], &[1.0], bound, &Settings::default())
            .unwrap();
        assert_eq!((b.delta, b.diagonal[0]), (0.0, 0.0));
        assert!(b.diagonal[1] > 1.0);
    }

    #[test]
    fn a_dense_row_is_left_out_of_the_pattern_and_the_active_set_term() {
        // Row 0 touches all n = 200 variables (20 100 products, above the 10 000 floor);
        // row 1 touches two (3 products).
        let n = 200;
        let diagonal: Vec<usize> = (0..n).collect();
        let mut jr = vec![0; n];
        let mut jc: Vec<usize> = (0..n).collect();
        jr.extend([1, 1]);
        jc.extend([3, 7]);
        let c = Convexifier::new(
            n,
            (&diagonal, &diagonal),
            (&jr, &jc),
            &[true, true],
            Ordering::Auto,
        )
        .unwrap();
        assert_eq!(c.penalised(), &[false, true]);
        assert_eq!(c.pattern().0.len(), n + 3);
    }
}
