//! The interior-point iterate of a [`WarmStart`] (IPOPT's `warm_start_init_point`): x and the slacks are
//! pushed into their bounds by the `warm_start_*` pushes, the bound multipliers are kept (at
//! least `warm_start_mult_bound_push`), the constraint multipliers are kept (clipped to
//! `warm_start_mult_init_max`), and μ₀ is given or taken from the point's complementarity.

use super::barrier::average_complementarity;
use super::init::pushed_start;
use super::iterate::Iterate;
use super::problem::{EvalFailure, Problem};
use crate::solve::push_into;
use crate::solve::{Settings, WarmStart};

/// The warm-started iterate and μ₀. Slack bound multipliers follow from λ (the slack column of
/// the Jacobian is −I, so z_L,s − z_U,s = −λ_j on inequality row j).
pub(crate) fn warm_point(
    p: &Problem<'_>,
    s: &Settings,
    warm: &WarmStart,
) -> Result<(Iterate, f64), EvalFailure> {
    let n = p.n;
    let mut w = pushed_start(p, &warm.x, s.warm_start_bound_push, s.warm_start_bound_frac);
    let mut g = vec![0.0; p.m];
    if !p.slack_rows.is_empty() {
        p.constraint_values(&w, &mut g)?;
    }
    for (k, &j) in p.slack_rows.iter().enumerate() {
        let i = n + k;
        w.push(push_into(
            g[j],
            p.lower[i],
            p.upper[i],
            s.warm_start_slack_bound_push,
            s.warm_start_slack_bound_frac,
        ));
    }
    let clip = s.warm_start_mult_init_max;
    let y: Vec<f64> = p
        .scaled_multipliers(&warm.lambda)
        .iter()
        .map(|v| v.clamp(-clip, clip))
        .collect();
    let floor = s.warm_start_mult_bound_push;
    let df = p.scaling.objective;
    let given = |z: &[f64], i: usize| z.get(i).map_or(0.0, |z| z * df);
    let lambda = |j: usize| y.get(j).copied().unwrap_or(0.0);
    let (mut zl, mut zu) = (vec![0.0; p.nw()], vec![0.0; p.nw()]);
    for &i in &p.has_lower {
        let z = if i < n {
            given(&warm.z_lower, i)
        } else {
            -lambda(p.slack_rows[i - n])
        };
        zl[i] = z.clamp(floor, clip);
    }
    for &i in &p.has_upper {
        let z = if i < n {
            given(&warm.z_upper, i)
        } else {
            lambda(p.slack_rows[i - n])
        };
        zu[i] = z.clamp(floor, clip);
    }
    let it = Iterate { w, y, zl, zu };
    let mu = warm.mu.unwrap_or_else(|| mean_complementarity(p, &it, s));
    Ok((it, mu))
}

/// The mean complementarity of the warm point, within [max(mu_min, tol/10), mu_init].
fn mean_complementarity(p: &Problem<'_>, it: &Iterate, s: &Settings) -> f64 {
    average_complementarity(p, it).map_or(s.mu_init, |mean| {
        mean.clamp(s.mu_min.max(s.tol / 10.0), s.mu_init)
    })
}
