//! The functions and multipliers at one SQP iterate, and its optimality errors.

use crate::ad::EvalResult;
use crate::nlp::{Bounds, Nlp};
use crate::solve::{Errors, Settings};

/// The functions at one point.
pub(super) struct Point {
    pub x: Vec<f64>,
    pub f: f64,
    pub grad: Vec<f64>,
    pub c: Vec<f64>,
    pub jac: Vec<f64>,
}

/// The multipliers (IPOPT's signs).
pub(super) struct Duals {
    pub lambda: Vec<f64>,
    pub z_lower: Vec<f64>,
    pub z_upper: Vec<f64>,
}

/// f(x), with c(x) into `c`.
pub(super) fn values(nlp: &dyn Nlp, x: &[f64], c: &mut [f64]) -> EvalResult<f64> {
    let f = nlp.objective(x)?;
    nlp.constraints(x, c)?;
    Ok(f)
}

/// The point x with its values f, c (from [`values`]) and its derivatives.
pub(super) fn with_derivatives(
    nlp: &dyn Nlp,
    x: Vec<f64>,
    f: f64,
    c: Vec<f64>,
) -> EvalResult<Point> {
    let mut grad = vec![0.0; x.len()];
    nlp.gradient(&x, &mut grad)?;
    let mut jac = vec![0.0; nlp.jacobian_pattern().nnz()];
    nlp.jacobian(&x, &mut jac)?;
    Ok(Point { x, f, grad, c, jac })
}

pub(super) fn evaluate(nlp: &dyn Nlp, x: Vec<f64>) -> EvalResult<Point> {
    let mut c = vec![0.0; nlp.info().m()];
    let f = values(nlp, &x, &mut c)?;
    with_derivatives(nlp, x, f, c)
}

/// J d, J on the NLP's Jacobian pattern.
pub(super) fn jacobian_times(nlp: &dyn Nlp, jac: &[f64], d: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; nlp.info().m()];
    nlp.jacobian_pattern().add_times(jac, d, &mut out);
    out
}

/// out += Jᵀ y.
pub(super) fn add_jacobian_transpose_times(nlp: &dyn Nlp, jac: &[f64], y: &[f64], out: &mut [f64]) {
    nlp.jacobian_pattern().add_transpose_times(jac, y, out);
}

/// ‖v(c)‖₁ and ‖v(c)‖∞, v the violation of c_L ≤ c ≤ c_U.
pub(super) fn violation(c: &[f64], b: &Bounds) -> (f64, f64) {
    let v = c
        .iter()
        .zip(b.lower.iter().zip(&b.upper))
        .map(|(&ci, (&lo, &up))| (lo - ci).max(ci - up).max(0.0));
    v.fold((0.0, 0.0), |(sum, max), vi| (sum + vi, f64::max(max, vi)))
}

/// Clips `step` so that x + step lies within `bounds`.
pub(super) fn clip_to_bounds(x: &[f64], step: &mut [f64], bounds: &Bounds) {
    for (j, d) in step.iter_mut().enumerate() {
        *d = d.min(bounds.upper[j] - x[j]).max(bounds.lower[j] - x[j]);
    }
}

pub(super) fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |a, b| a.max(b.abs()))
}

/// The optimality errors at μ = 0 with IPOPT's dual and complementarity scalings. Beside the
/// variable bounds' multipliers z_L, z_U ≥ 0, a multiplier λ_i of an inequality row has the
/// sign of the side it pushes against (λ_i ≥ 0 at c_U, ≤ 0 at c_L, IPOPT's convention) and
/// is complementary to that side's slack: the interior-point method keeps both through its
/// slack variables, the SQP method's multipliers need the test.
pub(super) fn errors(nlp: &dyn Nlp, p: &Point, d: &Duals, s: &Settings) -> Errors {
    let info = nlp.info();
    let (xl, xu) = (&info.variable_bounds.lower, &info.variable_bounds.upper);
    let mut dual = p.grad.clone();
    add_jacobian_transpose_times(nlp, &p.jac, &d.lambda, &mut dual);
    for (j, r) in dual.iter_mut().enumerate() {
        *r += d.z_upper[j] - d.z_lower[j];
    }
    let mut complementarity: f64 = 0.0;
    let mut bounds = 0usize;
    for j in 0..info.n() {
        if xl[j].is_finite() {
            complementarity = complementarity.max(((p.x[j] - xl[j]) * d.z_lower[j]).abs());
            bounds += 1;
        }
        if xu[j].is_finite() {
            complementarity = complementarity.max(((xu[j] - p.x[j]) * d.z_upper[j]).abs());
            bounds += 1;
        }
    }
    let (row_complementarity, row_wrong_sign) = row_conditions(p, d, &info.constraint_bounds);
    complementarity = complementarity.max(row_complementarity);
    let z1: f64 = d.z_lower.iter().chain(&d.z_upper).map(|v| v.abs()).sum();
    let y1: f64 = d.lambda.iter().map(|v| v.abs()).sum();
    let s_max = s.s_max;
    let dual_scaling = s_max.max((y1 + z1) / (info.m() + bounds).max(1) as f64) / s_max;
    let compl_scaling = s_max.max(z1 / bounds.max(1) as f64) / s_max;
    let (_, violation) = violation(&p.c, &info.constraint_bounds);
    // Dual feasibility includes the signs: z_L, z_U ≥ 0 (the QP's multipliers are, but a
    // blend or a recovered multiplier may not be), and the inequality rows' λ.
    let wrong_sign = d
        .z_lower
        .iter()
        .chain(&d.z_upper)
        .fold(row_wrong_sign, |a, &z| a.max(-z));
    let dual_inf = max_abs(&dual).max(wrong_sign);
    Errors {
        dual_infeasibility: dual_inf,
        constraint_violation: violation,
        bound_violation: 0.0,
        primal_infeasibility: violation,
        complementarity,
        scaled_dual_infeasibility: dual_inf,
        scaled_primal_infeasibility: violation,
        scaled_complementarity: complementarity,
        dual_scaling,
        compl_scaling,
    }
}

/// For the inequality rows (c_L < c_U): the largest complementarity product of λ_i with the
/// slack of the side its sign names, and the largest |λ_i| whose sign names an infinite side.
fn row_conditions(p: &Point, d: &Duals, b: &Bounds) -> (f64, f64) {
    let mut complementarity: f64 = 0.0;
    let mut wrong_sign: f64 = 0.0;
    for (i, &lambda) in d.lambda.iter().enumerate() {
        let (lo, up) = (b.lower[i], b.upper[i]);
        if lo == up || lambda == 0.0 {
            continue;
        }
        let side = if lambda > 0.0 { up } else { lo };
        if side.is_finite() {
            complementarity = complementarity.max((lambda * (side - p.c[i])).abs());
        } else {
            wrong_sign = wrong_sign.max(lambda.abs());
        }
    }
    (complementarity, wrong_sign)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::Hs071;
    use crate::nlp::ModelNlp;

    /// hs071's row 0 is x₁x₂x₃x₄ ≥ 25 (c_U = ∞); at its start (1, 5, 5, 1) it is 25, active.
    /// A positive λ₀ pushes against the infinite upper side: dual infeasible by at least
    /// |λ₀|. A negative one is right there, and at a point where the row is inactive it is a
    /// complementarity error of |λ₀| times the slack.
    #[test]
    fn an_inequality_multiplier_needs_the_right_sign_and_an_active_row() {
        let nlp = ModelNlp::exact(Hs071).unwrap();
        let s = Settings::default();
        let duals = |l0: f64| Duals {
            lambda: vec![l0, 0.0],
            z_lower: vec![0.0; 4],
            z_upper: vec![0.0; 4],
        };
        let at = |x: Vec<f64>| evaluate(&nlp, x).unwrap();
        let start = at(vec![1.0, 5.0, 5.0, 1.0]);
        let right = errors(&nlp, &start, &duals(-2.0), &s);
        let wrong = errors(&nlp, &start, &duals(2.0), &s);
        assert_eq!(right.complementarity, 0.0);
        assert!(wrong.dual_infeasibility >= 2.0, "{wrong:?}");
        // x₁ = 2 makes the product 50: slack 25 on the lower side λ₀ < 0 names.
        let inactive = at(vec![2.0, 5.0, 5.0, 1.0]);
        let e = errors(&nlp, &inactive, &duals(-2.0), &s);
        assert!((e.complementarity - 50.0).abs() < 1e-12, "{e:?}");
    }

    #[test]
    fn a_step_is_clipped_to_the_bounds() {
        let mut step = vec![2.0, -2.0, 0.25];
        clip_to_bounds(&[0.5; 3], &mut step, &Bounds::uniform(3, 0.0, 1.0));
        assert_eq!(step, vec![0.5, -0.5, 0.25]);
    }
}
