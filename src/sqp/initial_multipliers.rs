//! The first iterate's constraint multipliers: the least-squares estimate of λ at x₀, as the
//! interior-point method's initialisation (Wächter & Biegler 2006, Sec. 3.6), on the
//! equality rows.
//!
//! With λ₀ = 0 the first QP's Hessian is ∇²f alone: where the objective is linear (the
//! rocket's final height, a minimum time) the QP is then an LP up to B's shift, and its step
//! runs to the far vertex of the linearisation (rocket-400: the final height 1 → 59 in the
//! first step, after which the multipliers never recovered). The least-squares estimate
//! min ‖∇f + Jᵀλ‖ over the equality rows' λ brings their curvature into the first B; the
//! inequality rows keep 0 (a least-squares multiplier of an inactive row need not have its
//! side's sign). Solved as the quasi-definite system
//!
//! ```text
//! [ I    J_Eᵀ ] [ w ]   [ −∇f ]
//! [ J_E  −εI  ] [ λ ] = [  0  ]
//! ```
//!
//! by `linsol`, refined against ε = 0; an estimate larger than `constr_mult_init_max` is
//! discarded (λ₀ = 0), as IPOPT's is.

use super::point::{Point, max_abs};
use crate::linsol::{FaerLdlt, SymmetricPattern, SymmetricSolver, refine_from};
use crate::nlp::Nlp;
use crate::solve::Settings;

/// ε of the regularised factorisation.
const REGULARIZATION: f64 = 1e-10;
/// Refinement steps against the unregularised matrix.
const REFINEMENT_STEPS: usize = 10;
/// The residual ratio below which refinement stops: below rounding, so it runs until a step
/// no longer reduces the residual.
const RESIDUAL: f64 = 1e-17;
/// The refined solve's residual ratio that counts as solved.
const SOLVED: f64 = 1e-10;

/// λ₀ at `point`: the least-squares multipliers of the equality rows, 0 on the others, or all
/// 0 if the estimate exceeds `constr_mult_init_max` or its system is singular.
pub(super) fn least_squares_multipliers(nlp: &dyn Nlp, point: &Point, s: &Settings) -> Vec<f64> {
    let info = nlp.info();
    let (n, m) = (info.n(), info.m());
    let b = &info.constraint_bounds;
    let equality: Vec<Option<usize>> = {
        let mut next = 0;
        (0..m)
            .map(|i| {
                (b.lower[i] == b.upper[i]).then(|| {
                    next += 1;
                    next - 1
                })
            })
            .collect()
    };
    let rows: Vec<usize> = (0..m).filter(|&i| equality[i].is_some()).collect();
    let mut lambda = vec![0.0; m];
    if rows.is_empty() || s.constr_mult_init_max <= 0.0 {
        return lambda;
    }
    let jac = nlp.jacobian_pattern();
    let (mut pr, mut pc, mut exact) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..n {
        pr.push(i);
        pc.push(i);
        exact.push(1.0);
    }
    for (k, (&r, &c)) in jac.rows().iter().zip(jac.cols()).enumerate() {
        if let Some(e) = equality[r] {
            pr.push(n + e);
            pc.push(c);
            exact.push(point.jac[k]);
        }
    }
    let diagonal_start = exact.len();
    for e in 0..rows.len() {
        pr.push(n + e);
        pc.push(n + e);
        exact.push(0.0);
    }
    let pattern = SymmetricPattern::new(n + rows.len(), pr, pc);
    let mut regularized = exact.clone();
    regularized[diagonal_start..].fill(-REGULARIZATION);
    let mut solver = FaerLdlt::with_ordering(s.linear_solver_order.into());
    let rhs: Vec<f64> = point
        .grad
        .iter()
        .map(|g| -g)
        .chain(std::iter::repeat_n(0.0, rows.len()))
        .collect();
    let mut solution = rhs.clone();
    let solved = solver.analyze(&pattern).is_ok()
        && solver.factor(&regularized).is_ok()
        && solver.solve(&mut solution).is_ok()
        && refine_from(
            &mut solver,
            &pattern,
            &exact,
            &rhs,
            &mut solution,
            REFINEMENT_STEPS,
            RESIDUAL,
        )
        .is_ok_and(|r| r.ratio <= SOLVED);
    let estimate = &solution[n..];
    if solved
        && max_abs(estimate) <= s.constr_mult_init_max
        && estimate.iter().all(|v| v.is_finite())
    {
        for (&i, &y) in rows.iter().zip(estimate) {
            lambda[i] = y;
        }
    }
    lambda
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ad::{EvalResult, Scalar};
    use crate::nlp::{Bounds, Model, ModelNlp};
    use crate::sqp::point::evaluate;

    /// min x₁ + x₂ s.t. x₁² + x₂² = 2 (row 0) and x₁ ≤ 5 (row 1, an inequality).
    struct Circle;

    impl Model for Circle {
        fn num_variables(&self) -> usize {
            2
        }
        fn num_constraints(&self) -> usize {
            2
        }
        fn constraint_bounds(&self) -> Bounds {
            Bounds {
                lower: vec![2.0, f64::NEG_INFINITY],
                upper: vec![2.0, 5.0],
            }
        }
        fn start(&self) -> Vec<f64> {
            vec![1.0, 2.0]
        }
        fn objective<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
            Ok(x[0] + x[1])
        }
        fn constraints<D: Scalar>(&self, x: &[D], g: &mut [D]) -> EvalResult<()> {
            g[0] = x[0] * x[0] + x[1] * x[1];
            g[1] = x[0];
            Ok(())
        }
    }

    /// At x = (1, 2): ∇f = (1, 1), ∇c₀ = (2, 4), so min ‖∇f + λ∇c₀‖ is λ = −6/20; the
    /// inequality keeps 0; with `constr_mult_init_max` below 0.3 the estimate is discarded.
    #[test]
    fn the_equality_rows_get_the_least_squares_estimate_and_the_others_zero() {
        let nlp = ModelNlp::exact(Circle).unwrap();
        let point = evaluate(&nlp, vec![1.0, 2.0]).unwrap();
        let lambda = least_squares_multipliers(&nlp, &point, &Settings::default());
        assert!((lambda[0] + 0.3).abs() < 1e-12, "{lambda:?}");
        assert_eq!(lambda[1], 0.0);
        let small = Settings {
            constr_mult_init_max: 0.25,
            ..Settings::default()
        };
        assert_eq!(
            least_squares_multipliers(&nlp, &point, &small),
            vec![0.0; 2]
        );
    }
}
