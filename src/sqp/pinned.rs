//! Variables an equality row pins: a row c_i(x) = v with a single Jacobian entry, in column
//! j, fixes x_j by itself. When x_j also has a bound, and the row's value lies on it (the
//! rocket's v(0) = 0 with v ≥ 0, the journal bearing's boundary nodes), the QP has two
//! constraints on one step component, d_j, with the same gradient: its multipliers are
//! determined only in sum, λ_i J_ij − z_j, and clarabel's interior-point iterates split
//! that sum arbitrarily. On rocket-400 the split grew to ±10⁴ and more, the penalty with it
//! (to 4·10⁸), and the SQP ended Acceptable after 211 iterations instead of Optimal.
//!
//! The regular QP therefore leaves out the bounds of pinned variables: the row determines
//! d_j as before, its multiplier carries the whole sum, and z_j = 0. The elastic QP, where
//! the row may be violated, keeps them, and every step is clipped to the true bounds
//! (a nonlinear or inconsistent pinning row could otherwise lead x_j outside them).

use crate::nlp::{Bounds, Nlp};

/// The variable bounds of the regular QP: the NLP's, without those of pinned variables.
pub(super) fn qp_variable_bounds(nlp: &dyn Nlp) -> Bounds {
    let info = nlp.info();
    let mut bounds = info.variable_bounds.clone();
    for j in pinned_variables(nlp) {
        bounds.lower[j] = f64::NEG_INFINITY;
        bounds.upper[j] = f64::INFINITY;
    }
    bounds
}

/// The columns of equality rows that have one Jacobian entry.
fn pinned_variables(nlp: &dyn Nlp) -> Vec<usize> {
    let info = nlp.info();
    let cb = &info.constraint_bounds;
    let pattern = nlp.jacobian_pattern();
    let mut entries = vec![0usize; info.m()];
    let mut column = vec![0usize; info.m()];
    for (&r, &c) in pattern.rows().iter().zip(pattern.cols()) {
        entries[r] += 1;
        column[r] = c;
    }
    let mut pinned: Vec<usize> = (0..info.m())
        .filter(|&i| entries[i] == 1 && cb.lower[i] == cb.upper[i])
        .map(|i| column[i])
        .collect();
    pinned.sort_unstable();
    pinned.dedup();
    pinned
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ad::{EvalResult, Scalar};
    use crate::nlp::{Block, Model, ModelNlp, Structure};

    /// Rows: x₀ = 1 (pins x₀), x₁ ≤ 2 (one entry, an inequality: not pinning), x₀ + x₂ = 3
    /// (two entries: not pinning); every variable in [0, 1].
    struct Rows;

    impl Model for Rows {
        fn num_variables(&self) -> usize {
            3
        }
        fn num_constraints(&self) -> usize {
            3
        }
        fn variable_bounds(&self) -> Bounds {
            Bounds::uniform(3, 0.0, 1.0)
        }
        fn constraint_bounds(&self) -> Bounds {
            Bounds {
                lower: vec![1.0, f64::NEG_INFINITY, 3.0],
                upper: vec![1.0, 2.0, 3.0],
            }
        }
        fn start(&self) -> Vec<f64> {
            vec![0.5; 3]
        }
        fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
            Ok(x[0] + x[1] + x[2])
        }
        fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
            g[0] = x[0];
            g[1] = x[1];
            g[2] = x[0] + x[2];
            Ok(())
        }
        /// One block per row, so that the Jacobian's pattern is sparse (a model without a
        /// structure is dense, and then no row has one entry).
        fn structure(&self) -> Option<Structure> {
            let block = |vars: Vec<usize>, row: usize| Block {
                vars,
                rows: row..row + 1,
                objective: false,
            };
            Some(Structure {
                objective_terms: vec![vec![0, 1, 2]],
                constraint_blocks: vec![block(vec![0], 0), block(vec![1], 1), block(vec![0, 2], 2)],
            })
        }
        fn constraint_block<D: Scalar>(&self, k: usize, x: &[D], g: &mut [D]) -> EvalResult<()> {
            g[0] = if k == 2 { x[0] + x[1] } else { x[0] };
            Ok(())
        }
    }

    #[test]
    fn only_an_equality_row_of_one_entry_frees_its_variables_bounds() {
        let nlp = ModelNlp::exact(Rows).unwrap();
        let b = qp_variable_bounds(&nlp);
        assert_eq!(b.lower, vec![f64::NEG_INFINITY, 0.0, 0.0]);
        assert_eq!(b.upper, vec![f64::INFINITY, 1.0, 1.0]);
    }
}
