//! Initialisation (Wächter & Biegler 2006, Sec. 3.6): push x₀ and the slacks into the
//! bounds, z₀ = bound_mult_init_val, and least-squares constraint multipliers y₀.

use super::iterate::Iterate;
use super::kkt::Kkt;
use super::problem::{EvalFailure, Problem};
use crate::solve::{Settings, push_into};

/// x pushed into its (relaxed) bounds by `push_into` with the pushes κ₁, κ₂.
pub(crate) fn pushed_start(p: &Problem<'_>, x: &[f64], k1: f64, k2: f64) -> Vec<f64> {
    x.iter()
        .enumerate()
        .map(|(i, &xi)| push_into(xi, p.lower[i], p.upper[i], k1, k2))
        .collect()
}

/// The starting primal point w₀ = (x₀, s₀) and bound multipliers.
pub(crate) fn starting_point(p: &Problem<'_>, s: &Settings) -> Result<Iterate, EvalFailure> {
    let mut w = pushed_start(p, &p.nlp.info().start, s.bound_push, s.bound_frac);
    w.resize(p.nw(), 0.0);
    if !p.slack_rows.is_empty() {
        let mut g = vec![0.0; p.m];
        p.constraint_values(&w, &mut g)?;
        for (k, &j) in p.slack_rows.iter().enumerate() {
            let i = p.n + k;
            w[i] = push_into(
                g[j],
                p.lower[i],
                p.upper[i],
                s.slack_bound_push,
                s.slack_bound_frac,
            );
        }
    }
    let mut zl = vec![0.0; p.nw()];
    let mut zu = vec![0.0; p.nw()];
    for &i in &p.has_lower {
        zl[i] = s.bound_mult_init_val;
    }
    for &i in &p.has_upper {
        zu[i] = s.bound_mult_init_val;
    }
    Ok(Iterate {
        w,
        y: vec![0.0; p.m],
        zl,
        zu,
    })
}

/// Least-squares multipliers: solve [[I, Jᵀ], [J, 0]] [d; y] = [−(∇f − z_L + z_U); 0] and
/// keep y unless ‖y‖∞ > constr_mult_init_max (then y = 0).
pub(crate) fn least_squares_multipliers(
    p: &Problem<'_>,
    kkt: &mut Kkt,
    it: &Iterate,
    grad: &[f64],
    jac: &[f64],
    s: &Settings,
) -> Vec<f64> {
    let (nw, m) = (p.nw(), p.m);
    if m == 0 {
        return Vec::new();
    }
    let ones = vec![1.0; nw];
    let zero_hessian = vec![0.0; p.hessian_pattern().nnz()];
    kkt.set_blocks(&zero_hessian, &ones, jac);
    let mut rhs: Vec<f64> = (0..nw)
        .map(|i| -(grad[i] - it.zl[i] + it.zu[i]))
        .chain(std::iter::repeat_n(0.0, m))
        .collect();
    let solved = kkt.factor(&ones, s.mu_init, s).is_ok() && kkt.solve(&mut rhs, s).is_ok();
    kkt.forget_perturbation();
    let y = rhs.split_off(nw);
    let largest = y.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    if solved && largest.is_finite() && largest <= s.constr_mult_init_max {
        y
    } else {
        vec![0.0; m]
    }
}
