//! The exact Lagrangian Hessian made positive definite for the QP, which clarabel needs
//! convex. Near a solution ∇²L is usually positive definite only on the null space of the
//! active constraints' gradients, so two remedies are tried in turn:
//!
//! 1. B = ∇²L + ρ (Σ_{i∈A} J_iᵀJ_i + Σ_{j∈V} e_j e_jᵀ) over the rows A and the bounds V
//!    predicted active (the equalities and what was active at the last QP). On the QP's
//!    active face J_i d and d_j are fixed, so the term only adds a constant there and the step
//!    is the one of the unmodified QP, while for ρ large enough B is positive definite when
//!    the reduced Hessian is (Debreu's lemma). The multipliers λ̃, z̃ of the modified QP give
//!    λ_i = λ̃_i + ρ (J d)_i, and z_U,j = z̃_U,j + ρ d_j or z_L,j = z̃_L,j − ρ d_j.
//! 2. Failing that, B = ∇²L + ρ(…) + δI with a moderate ρ and the smallest δ of IPOPT's δ_w schedule (Wächter &
//!    Biegler 2006, Algorithm IC) and its settings (`first_hessian_perturbation`,
//!    `perturb_inc_fact*`, `perturb_dec_fact`, `min/max_hessian_perturbation`).
//!
//! Positive definiteness is read from the inertia of `linsol`'s LDLᵀ factorisation, the
//! interior-point method's machinery.

use crate::linsol::{FaerLdlt, LinsolError, SymmetricPattern, SymmetricSolver};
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
/// ρ kept beside δI when no ρ alone makes B positive definite (the reduced Hessian is not):
/// it removes the negative curvature across the active constraints, so δ only needs to
/// cover the reduced Hessian's, as the interior-point method's δ_w does.
const SHIFTED_PENALTY: f64 = 1e2;

/// Builds B for each new Hessian on a pattern that holds ∇²L and every row's JᵢᵀJᵢ.
pub struct Convexifier {
    n: usize,
    hessian_nnz: usize,
    /// For each entry of a row's outer product beyond the Hessian's: the Jacobian entries
    /// (k₁, k₂) it multiplies and their row.
    products: Vec<(usize, usize, usize)>,
    rows: Vec<usize>,
    cols: Vec<usize>,
    /// B's values on (`rows`, `cols`), then δ on the diagonal for the factorisation.
    values: Vec<f64>,
    /// ρ on the variables whose bound is predicted active.
    extra: Vec<f64>,
    diagonal: Vec<f64>,
    solver: FaerLdlt,
    last_delta: f64,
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
    /// ρ ≥ 0 of the active-set term.
    pub rho: f64,
}

impl Convexifier {
    /// A convexifier for Hessians on the lower-triangle pattern `hessian` and Jacobians on
    /// the pattern `jacobian` (rows, columns) of an NLP with n variables.
    pub fn new(
        n: usize,
        hessian: (&[usize], &[usize]),
        jacobian: (&[usize], &[usize]),
    ) -> Result<Self, LinsolError> {
        let (mut rows, mut cols) = (hessian.0.to_vec(), hessian.1.to_vec());
        let m = jacobian.0.iter().max().map_or(0, |&r| r + 1);
        let mut by_row: Vec<Vec<usize>> = vec![Vec::new(); m];
        for (k, &r) in jacobian.0.iter().enumerate() {
            by_row[r].push(k);
        }
        let mut products = Vec::new();
        for (i, entries) in by_row.iter().enumerate() {
            for (a, &k1) in entries.iter().enumerate() {
                for &k2 in &entries[..=a] {
                    let (c1, c2) = (jacobian.1[k1], jacobian.1[k2]);
                    rows.push(c1.max(c2));
                    cols.push(c1.min(c2));
                    products.push((k1, k2, i));
                }
            }
        }
        let hessian_nnz = hessian.0.len();
        let pattern = SymmetricPattern::new(
            n,
            rows.iter().copied().chain(0..n).collect(),
            cols.iter().copied().chain(0..n).collect(),
        );
        pattern.validate()?;
        let mut solver = FaerLdlt::new();
        solver.analyze(&pattern)?;
        Ok(Self {
            n,
            hessian_nnz,
            products,
            values: vec![0.0; pattern.nnz()],
            extra: vec![0.0; n],
            diagonal: vec![0.0; n],
            rows,
            cols,
            solver,
            last_delta: 0.0,
        })
    }

    /// The lower-triangle pattern of B: the Hessian's entries, then the rows' products.
    pub fn pattern(&self) -> (&[usize], &[usize]) {
        (&self.rows, &self.cols)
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
        Ok(Convexified {
            values: &self.values[..b],
            diagonal: &self.diagonal,
            delta,
            rho,
        })
    }

    fn find(
        &mut self,
        hessian: &[f64],
        jacobian: &[f64],
        active: Active<'_>,
        s: &Settings,
    ) -> Result<(f64, f64), NotConvexifiable> {
        self.fill(hessian, jacobian, active, 0.0);
        if self.positive_definite(0.0) {
            return Ok((0.0, 0.0));
        }
        let mut rho = 0.0;
        if active.rows.iter().chain(active.bounds).any(|&a| a) {
            let scale = self.penalty_scale(hessian, jacobian);
            for penalty in PENALTIES.map(|p| p * scale) {
                self.fill(hessian, jacobian, active, penalty);
                if self.positive_definite(0.0) {
                    return Ok((penalty, 0.0));
                }
            }
            rho = SHIFTED_PENALTY * scale;
            self.fill(hessian, jacobian, active, rho);
        }
        self.shift(s).map(|delta| (rho, delta))
    }

    /// max(1, ‖∇²L‖∞ / max_i ‖J_i‖²): ρ JᵢᵀJᵢ then competes with the Hessian from ρ = 1·scale.
    fn penalty_scale(&self, hessian: &[f64], jacobian: &[f64]) -> f64 {
        let h = hessian.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let mut row_norms: Vec<f64> = Vec::new();
        for &(k1, k2, i) in &self.products {
            if k1 == k2 {
                if row_norms.len() <= i {
                    row_norms.resize(i + 1, 0.0);
                }
                row_norms[i] += jacobian[k1] * jacobian[k1];
            }
        }
        let j = row_norms.iter().fold(0.0f64, |a, &v| a.max(v));
        if j > 0.0 { (h / j).max(1.0) } else { 1.0 }
    }

    fn fill(&mut self, hessian: &[f64], jacobian: &[f64], active: Active<'_>, rho: f64) {
        self.values[..self.hessian_nnz].copy_from_slice(hessian);
        let products = &mut self.values[self.hessian_nnz..self.rows.len()];
        for (v, &(k1, k2, i)) in products.iter_mut().zip(&self.products) {
            *v = if active.rows[i] {
                rho * jacobian[k1] * jacobian[k2]
            } else {
                0.0
            };
        }
        for (e, &a) in self.extra.iter_mut().zip(active.bounds) {
            *e = if a { rho } else { 0.0 };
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
        while delta <= s.max_hessian_perturbation {
            if self.positive_definite(delta) {
                self.last_delta = delta;
                return Ok(delta);
            }
            delta *= grow;
        }
        Err(NotConvexifiable { delta })
    }

    fn positive_definite(&mut self, delta: f64) -> bool {
        let b = self.rows.len();
        for (v, &e) in self.values[b..].iter_mut().zip(&self.extra) {
            *v = delta + e;
        }
        match self.solver.factor(&self.values) {
            Ok(inertia) => inertia.is(self.n, 0),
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
        let mut c = Convexifier::new(2, (&rows, &cols), (&[], &[])).unwrap();
        let s = Settings::default();
        let none = Active {
            rows: &[],
            bounds: &[false, false],
        };
        let b = c.convexify(&[2.0, 1.0, 2.0], &[], none, &s).unwrap();
        assert_eq!((b.delta, b.rho), (0.0, 0.0));
        let delta = c.convexify(&[1.0, 2.0, 1.0], &[], none, &s).unwrap().delta;
        assert!(delta > 1.0, "δ = {delta} must exceed the eigenvalue −1");
        assert!(
            delta / s.perturb_inc_fact_first <= 1.0,
            "δ = {delta}: the trial before it works too"
        );
    }

    #[test]
    fn a_hessian_definite_on_the_constraints_null_space_gets_the_constraint_term() {
        // H = diag(1, −1) with the active row J = (0, 1): positive on J's null space, so
        // H + ρJᵀJ = diag(1, ρ − 1) is definite for ρ > 1 without any shift.
        let (rows, cols) = ([0, 1], [0, 1]);
        let mut c = Convexifier::new(2, (&rows, &cols), (&[0], &[1])).unwrap();
        let row = Active {
            rows: &[true],
            bounds: &[false, false],
        };
        let b = c
            .convexify(&[1.0, -1.0], &[1.0], row, &Settings::default())
            .unwrap();
        assert_eq!(b.delta, 0.0);
        assert!(b.rho > 1.0);
        assert_eq!(b.values, &[1.0, -1.0, b.rho]);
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
}
