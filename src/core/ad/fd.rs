//! Finite differences on `f64` functions: forward and central, gradients, Jacobians and
//! Hessians (by differencing gradients).
//!
//! The step for variable i is `h·max(1, |x_i|)`, rounded so that `x_i + step` is exactly
//! representable (the difference quotient then divides by the step actually taken).
//! Truncation error: forward O(h), central O(h²); rounding error O(ε/h). The best steps are
//! h ≈ √ε ≈ 1e-8 (forward) and h ≈ ε^{1/3} ≈ 6e-6 (central).

use super::{EvalError, EvalResult};
use nalgebra::DMatrix;
use serde::Serialize;

/// Difference scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Scheme {
    /// `(f(x + h e_i) − f(x)) / h`: n + 1 evaluations, error O(h).
    Forward,
    /// `(f(x + h e_i) − f(x − h e_i)) / 2h`: 2n evaluations, error O(h²).
    Central,
}

impl Scheme {
    /// The step with the best truncation/rounding balance for this scheme.
    pub fn default_step(self) -> f64 {
        match self {
            Scheme::Forward => 1e-8,
            Scheme::Central => 6e-6,
        }
    }
}

/// The representable step for variable value `xi` and relative step `h`: `h·max(1, |xi|)`.
pub fn step(xi: f64, h: f64) -> f64 {
    let raw = h * xi.abs().max(1.0);
    (xi + raw) - xi
}

/// The differences taken for one variable.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Steps {
    Central(f64),
    Forward(f64),
    Backward(f64),
    /// The one-sided second-order rule (−3f(x) + 4f(x ± h) − f(x ± 2h)) / (±2h), for a
    /// central scheme at a bound: the same O(h²) truncation as the central difference.
    OneSided2(f64),
}

/// The scheme's steps for variable value `xi`, kept inside `[lower, upper]`: a central
/// difference that would leave the bounds becomes the one-sided second-order rule towards the
/// inside (first order when only one step fits), and a step wider than the room inside is
/// shortened to that room. A fixed variable (no room at all) keeps the scheme's steps.
fn steps_within(xi: f64, h: f64, scheme: Scheme, lower: f64, upper: f64) -> Steps {
    let hi = step(xi, h);
    let fits = |d: f64| (lower..=upper).contains(&(xi + d));
    let (room_up, room_down) = (upper - xi, xi - lower);
    match scheme {
        Scheme::Central if fits(hi) && fits(-hi) => Steps::Central(hi),
        Scheme::Central if fits(2.0 * hi) => Steps::OneSided2(hi),
        Scheme::Central if fits(-2.0 * hi) => Steps::OneSided2(-hi),
        _ if fits(hi) => Steps::Forward(hi),
        _ if fits(-hi) => Steps::Backward(xi - (xi - hi)),
        _ if room_up >= room_down && room_up > 0.0 => Steps::Forward((xi + room_up) - xi),
        _ if room_down > 0.0 => Steps::Backward(xi - (xi - room_down)),
        Scheme::Central => Steps::Central(hi),
        Scheme::Forward => Steps::Forward(hi),
    }
}

/// A difference column that could not be evaluated.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ColumnFailure {
    /// The variable differenced.
    pub variable: usize,
    /// The value it was stepped to when the evaluation failed.
    pub at: f64,
    /// The evaluation's error.
    pub message: String,
}

/// A difference Jacobian with the columns that failed (their entries are NaN).
#[derive(Debug, Clone, PartialEq)]
pub struct BoundedJacobian {
    /// The m × n Jacobian.
    pub jacobian: DMatrix<f64>,
    /// The failed columns, by variable.
    pub failures: Vec<ColumnFailure>,
}

/// A function Rⁿ → Rᵐ evaluated into its output slice, as the differencing bodies take it.
type VectorFnMut<'f> = dyn FnMut(&[f64], &mut [f64]) -> EvalResult<()> + 'f;

/// Finite-difference Jacobian (m × n) of `f: Rⁿ → Rᵐ` at `x` whose steps stay within the
/// variable bounds (see `steps_within`: one-sided differences at a bound). A column whose
/// evaluation fails is NaN and listed in [`BoundedJacobian::failures`]; the others are still
/// computed. Only a failure of `f(x)` itself, when a one-sided difference needs it, is an error.
pub fn jacobian_within(
    mut f: impl FnMut(&[f64], &mut [f64]) -> EvalResult<()>,
    m: usize,
    x: &[f64],
    step: (f64, Scheme),
    lower: &[f64],
    upper: &[f64],
) -> EvalResult<BoundedJacobian> {
    bounded_jacobian(&mut f, m, x, step, (lower, upper))
}

/// The body of [`jacobian_within`] (through `dyn`, as [`difference_columns`]).
fn bounded_jacobian(
    f: &mut VectorFnMut<'_>,
    m: usize,
    x: &[f64],
    step: (f64, Scheme),
    bounds: (&[f64], &[f64]),
) -> EvalResult<BoundedJacobian> {
    let mut jac = DMatrix::from_element(m, x.len(), f64::NAN);
    let failures = difference_columns(f, m, x, step, bounds, &mut |i, column| {
        jac.column_mut(i).copy_from_slice(column);
    })?;
    Ok(BoundedJacobian {
        jacobian: jac,
        failures,
    })
}

/// The difference columns of `f: Rⁿ → Rᵐ` at `x` one at a time, in variable order, with
/// the steps of [`jacobian_within`]: `visit(i, column)` receives ∂f/∂x_i for every variable
/// whose differences could be evaluated, and the others are returned as failures. Memory is
/// O(m) whatever n, so a checker can stream over a large sparse problem.
pub fn columns_within(
    mut f: impl FnMut(&[f64], &mut [f64]) -> EvalResult<()>,
    m: usize,
    x: &[f64],
    step: (f64, Scheme),
    bounds: (&[f64], &[f64]),
    mut visit: impl FnMut(usize, &[f64]),
) -> EvalResult<Vec<ColumnFailure>> {
    difference_columns(&mut f, m, x, step, bounds, &mut visit)
}

/// The body of [`columns_within`], through `dyn` closures: compiled once, not once for every
/// function type it differences (each model's, in every derivative driver that uses it).
fn difference_columns(
    f: &mut VectorFnMut<'_>,
    m: usize,
    x: &[f64],
    (h, scheme): (f64, Scheme),
    (lower, upper): (&[f64], &[f64]),
    visit: &mut dyn FnMut(usize, &[f64]),
) -> EvalResult<Vec<ColumnFailure>> {
    let mut f0: Option<Vec<f64>> = None;
    let mut xw = x.to_vec();
    let mut failures = Vec::new();
    let (mut plus, mut minus) = (vec![0.0; m], vec![0.0; m]);
    for (i, &xi) in x.iter().enumerate() {
        let steps = steps_within(xi, h, scheme, lower[i], upper[i]);
        if !matches!(steps, Steps::Central(_)) && f0.is_none() {
            let mut v = vec![0.0; m];
            f(x, &mut v)?;
            f0 = Some(v);
        }
        let mut at = |value: f64, out: &mut [f64]| {
            xw[i] = value;
            let r = f(&xw, out);
            xw[i] = xi;
            r.map_err(|e| ColumnFailure {
                variable: i,
                at: value,
                message: e.to_string(),
            })
        };
        let column = match steps {
            Steps::Central(hi) => at(xi + hi, &mut plus)
                .and_then(|()| at(xi - hi, &mut minus))
                .map(|()| {
                    for (p, q) in plus.iter_mut().zip(&minus) {
                        *p = (*p - q) / (2.0 * hi);
                    }
                }),
            Steps::Forward(hi) | Steps::Backward(hi) => {
                let (d, sign) = match steps {
                    Steps::Forward(_) => (hi, 1.0),
                    _ => (-hi, -1.0),
                };
                let f0 = f0.as_ref().expect("f(x) evaluated");
                at(xi + d, &mut plus).map(|()| {
                    for (p, q) in plus.iter_mut().zip(f0) {
                        *p = sign * (*p - q) / hi;
                    }
                })
            }
            Steps::OneSided2(d) => {
                let f0 = f0.as_ref().expect("f(x) evaluated");
                at(xi + d, &mut plus)
                    .and_then(|()| at(xi + 2.0 * d, &mut minus))
                    .map(|()| {
                        for ((p, q), r) in plus.iter_mut().zip(&minus).zip(f0) {
                            *p = (4.0 * *p - q - 3.0 * r) / (2.0 * d);
                        }
                    })
            }
        };
        match column {
            Ok(()) => visit(i, &plus),
            Err(failure) => failures.push(failure),
        }
    }
    Ok(failures)
}

/// Finite-difference Jacobian (m × n) of `f: Rⁿ → Rᵐ` at `x`, without bounds; the first failed
/// evaluation is the error.
pub fn jacobian(
    mut f: impl FnMut(&[f64], &mut [f64]) -> EvalResult<()>,
    m: usize,
    x: &[f64],
    h: f64,
    scheme: Scheme,
) -> EvalResult<DMatrix<f64>> {
    free_jacobian(&mut f, m, x, (h, scheme))
}

/// The body of [`jacobian`] (through `dyn`, as [`difference_columns`]).
fn free_jacobian(
    f: &mut VectorFnMut<'_>,
    m: usize,
    x: &[f64],
    step: (f64, Scheme),
) -> EvalResult<DMatrix<f64>> {
    let free = (
        vec![f64::NEG_INFINITY; x.len()],
        vec![f64::INFINITY; x.len()],
    );
    let d = bounded_jacobian(f, m, x, step, (&free.0, &free.1))?;
    match d.failures.into_iter().next() {
        Some(failure) => Err(EvalError::new(failure.message)),
        None => Ok(d.jacobian),
    }
}

/// Finite-difference gradient of `f: Rⁿ → R` at `x`.
pub fn gradient(
    mut f: impl FnMut(&[f64]) -> EvalResult<f64>,
    x: &[f64],
    h: f64,
    scheme: Scheme,
) -> EvalResult<Vec<f64>> {
    let mut as_vector = |x: &[f64], out: &mut [f64]| {
        out[0] = f(x)?;
        Ok(())
    };
    let jac = free_jacobian(&mut as_vector, 1, x, (h, scheme))?;
    Ok(jac.iter().copied().collect())
}

/// Hessian of a function from finite differences of its gradient `grad` (exact or approximate),
/// symmetrised as `(H + Hᵀ)/2`.
pub fn hessian_from_gradient(
    mut grad: impl FnMut(&[f64], &mut [f64]) -> EvalResult<()>,
    x: &[f64],
    h: f64,
    scheme: Scheme,
) -> EvalResult<DMatrix<f64>> {
    let n = x.len();
    let jac = free_jacobian(&mut grad, n, x, (h, scheme))?;
    Ok((&jac + jac.transpose()) * 0.5)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn f(x: &[f64]) -> EvalResult<f64> {
        Ok(x[0].exp() * x[1].sin() + x[0] * x[0] * x[1])
    }

    fn grad_exact(x: &[f64]) -> [f64; 2] {
        [
            x[0].exp() * x[1].sin() + 2.0 * x[0] * x[1],
            x[0].exp() * x[1].cos() + x[0] * x[0],
        ]
    }

    /// Halving h halves the forward error and quarters the central error.
    #[test]
    fn truncation_orders() {
        let x = [0.3, 0.7];
        let exact = grad_exact(&x);
        let err = |h: f64, s: Scheme| {
            let g = gradient(f, &x, h, s).unwrap();
            (g[0] - exact[0]).abs()
        };
        let forward_ratio = err(1e-3, Scheme::Forward) / err(5e-4, Scheme::Forward);
        let central_ratio = err(1e-2, Scheme::Central) / err(5e-3, Scheme::Central);
        assert!(
            (forward_ratio - 2.0).abs() < 0.02,
            "forward ratio {forward_ratio}"
        );
        assert!(
            (central_ratio - 4.0).abs() < 0.02,
            "central ratio {central_ratio}"
        );
    }

    /// At a bound the central scheme turns one-sided and keeps its second order, the forward
    /// scheme steps backward; nothing is evaluated outside the bounds.
    #[test]
    fn differences_at_a_bound_stay_inside_and_keep_their_order() {
        let x = [0.3, 0.7];
        let exact = grad_exact(&x);
        let err = |h: f64, s: Scheme, lower: [f64; 2], upper: [f64; 2]| {
            let f = |y: &[f64], out: &mut [f64]| {
                assert!(
                    y[0] >= lower[0] && y[0] <= upper[0],
                    "stepped outside: {}",
                    y[0]
                );
                out[0] = f(y)?;
                Ok(())
            };
            let d = jacobian_within(f, 1, &x, (h, s), &lower, &upper).unwrap();
            assert!(d.failures.is_empty());
            (d.jacobian[(0, 0)] - exact[0]).abs()
        };
        let inf = f64::INFINITY;
        for (lower, upper) in [([0.3, -inf], [inf, inf]), ([-inf, -inf], [0.3, inf])] {
            let ratio =
                err(1e-2, Scheme::Central, lower, upper) / err(5e-3, Scheme::Central, lower, upper);
            assert!(
                (ratio - 4.0).abs() < 0.1,
                "one-sided second order: ratio {ratio}"
            );
            let ratio =
                err(1e-3, Scheme::Forward, lower, upper) / err(5e-4, Scheme::Forward, lower, upper);
            assert!(
                (ratio - 2.0).abs() < 0.05,
                "one-sided first order: ratio {ratio}"
            );
        }
    }

    #[test]
    fn a_failing_column_is_reported_and_the_others_computed() {
        let f = |y: &[f64], out: &mut [f64]| {
            if y[1] > 0.7 {
                return Err(crate::ad::EvalError::new("too far"));
            }
            out[0] = f(y)?;
            Ok(())
        };
        let inf = [f64::INFINITY; 2];
        let d = jacobian_within(
            f,
            1,
            &[0.3, 0.7],
            (6e-6, Scheme::Central),
            &[-inf[0]; 2],
            &inf,
        )
        .unwrap();
        assert_eq!(d.failures.len(), 1);
        assert_eq!(d.failures[0].variable, 1);
        assert!(d.failures[0].at > 0.7 && d.failures[0].message == "too far");
        assert!(d.jacobian[(0, 1)].is_nan());
        assert!((d.jacobian[(0, 0)] - grad_exact(&[0.3, 0.7])[0]).abs() < 1e-9);
    }

    #[test]
    fn steps_are_relative_and_representable() {
        assert_eq!(step(0.0, 1e-8), 1e-8);
        let s = step(1e4, 1e-8);
        // Rounded to the spacing of doubles near 1e4 (2^-39 ≈ 1.8e-12): within half of it.
        assert!((s - 1e-4).abs() <= 0.5 * 2f64.powi(-39));
        assert_eq!((1e4 + s) - 1e4, s);
    }

    #[test]
    fn hessian_from_exact_gradient() {
        let x = [0.3, 0.7];
        let grad = |x: &[f64], g: &mut [f64]| {
            g.copy_from_slice(&grad_exact(x));
            Ok(())
        };
        let h = hessian_from_gradient(grad, &x, 6e-6, Scheme::Central).unwrap();
        let (e, s, c) = (x[0].exp(), x[1].sin(), x[1].cos());
        let exact = [
            [e * s + 2.0 * x[1], e * c + 2.0 * x[0]],
            [e * c + 2.0 * x[0], -e * s],
        ];
        for i in 0..2 {
            for j in 0..2 {
                assert!((h[(i, j)] - exact[i][j]).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn evaluation_errors_propagate() {
        let g = gradient(
            |_| Err(crate::ad::EvalError::new("outside domain")),
            &[1.0],
            1e-6,
            Scheme::Central,
        );
        assert_eq!(g.unwrap_err().to_string(), "outside domain");
    }
}
