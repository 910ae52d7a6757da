//! Hairer's initial step-size heuristic HINIT (`dop853.f`, with IORD = 8; Hairer, Nørsett &
//! Wanner, *Solving ODEs I*, Sec. II.4, "Starting step size").

use super::error::OdeError;
use crate::ad::Scalar;

/// Initial step size for an integration from `t0` in direction `posneg` (±1), as HINIT does it.
///
/// With `sk_i = atol + rtol |y0_i|` (real parts) and the sums `dnf = Σ (f0_i/sk_i)²`,
/// `dny = Σ (y0_i/sk_i)²`: `h0 = 0.01 sqrt(dny/dnf)` (or 1e-6 if either sum is ≤ 1e-10),
/// capped by `h_max`; one explicit Euler step `y1 = y0 + h0 f0` gives
/// `der2 = ‖(f(t0 + h0, y1) − f0)/sk‖₂ / h0`; with `der12 = max(|der2|, sqrt(dnf))`,
/// `h1 = (0.01/der12)^(1/order)` (or `max(1e-6, 1e-3 h0)` if der12 ≤ 1e-15), and the result is
/// `min(100 h0, h1, h_max)` with the sign of `posneg`.
///
/// `f0` must hold `f(t0, y0)`; `y1` and `f1` are scratch of the state's length. The one
/// evaluation of `rhs` made here is **not** counted by this function. Only real parts enter
/// the heuristic; the returned step is a plain `f64`.
#[allow(clippy::too_many_arguments)]
pub fn initial_step<D: Scalar, F: FnMut(D, &[D], &mut [D]) + ?Sized>(
    rhs: &mut F,
    t0: D,
    y0: &[D],
    f0: &[D],
    posneg: f64,
    h_max: f64,
    rtol: f64,
    atol: f64,
    order: i32,
    y1: &mut [D],
    f1: &mut [D],
) -> Result<f64, OdeError> {
    let n = y0.len();
    let (f0, y1, f1) = (&f0[..n], &mut y1[..n], &mut f1[..n]);
    let mut dnf = 0.0;
    let mut dny = 0.0;
    for i in 0..n {
        let sk = atol + rtol * y0[i].re().abs();
        let a = f0[i].re() / sk;
        let b = y0[i].re() / sk;
        dnf += a * a;
        dny += b * b;
    }
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1.0e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h = h.min(h_max);
    h = h.abs() * posneg;
    for i in 0..n {
        y1[i] = y0[i] + f0[i] * h;
    }
    rhs(t0 + h, y1, f1);
    let mut der2 = 0.0;
    for i in 0..n {
        let sk = atol + rtol * y0[i].re().abs();
        let d = (f1[i].re() - f0[i].re()) / sk;
        der2 += d * d;
    }
    if !der2.is_finite() {
        return Err(OdeError::NonFinite { t: t0.re(), h });
    }
    der2 = der2.sqrt() / h;
    let der12 = der2.abs().max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 {
        1.0e-6_f64.max(h.abs() * 1.0e-3)
    } else {
        (0.01 / der12).powf(1.0 / f64::from(order))
    };
    let h = (h.abs() * 100.0).min(h1).min(h_max);
    Ok(h * posneg)
}
