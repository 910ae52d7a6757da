//! Derivative drivers: exact gradients, Jacobians and Hessians of functions written once.
//!
//! * Static sizes (`*_static`, const generic `N`): one pass with a dual carrying all `N`
//!   directions; the fastest choice when n is known at compile time.
//! * Runtime sizes: the variables are seeded in chunks of a fixed width
//!   `W ∈ {1, 2, 4, 8, 12, 16, 32}` (the smallest that covers n, else 32), so every dual is a
//!   `Copy` stack value and a gradient costs ⌈n/W⌉ passes of a width-W dual. (Wider duals measured
//!   slower: at W = 64 the copies of the dual numbers dominate; `benches/ad.rs`.) A function
//!   that declares `VectorFn::MAX_INPUTS` gets only the widths (and Hessian passes) up to it
//!   compiled, and one that declares `VectorFn::MIN_INPUTS` only those from the width
//!   covering it: the rest of the ladder is behind `if const` guards, which rustc does not
//!   instantiate when false.
//! * Hessians up to n = 6 take one second-order pass of [`SymDual2`](super::SymDual2) (value,
//!   gradient and packed lower-triangular Hessian); from 7 to 16 the lower triangle of 4×4
//!   blocks is filled by hyper-dual passes (`HyperDualSVec64<4, 4>`), one per block, and beyond
//!   16 by 16×16 blocks. On the gait's 6-variable interval elements one `SymDual2<6, 21>` pass
//!   is 2.6× (TCOT) to 3.3× (MCOT) faster than one `num_dual::Dual2SVec64<6>` pass, which
//!   stores the Hessian twice and behind an `Option` (`cargo bench --bench gait -- eval`).
//!
use super::function::{AsVector, ScalarFn, VectorFn};
use super::sym_dual2::{SymDual2Width, Width};
use super::{EvalResult, Scalar};
use nalgebra::{Const, DMatrix, SMatrix, U1};
use num_dual::{Derivative, Dual2SVec64, DualSVec64, HyperDualSVec64};

/// Gradient of `f` at `x` for a compile-time dimension `N`, in one pass of `DualSVec64<N>`.
pub fn gradient_static<F: ScalarFn, const N: usize>(
    f: &F,
    x: &[f64; N],
) -> EvalResult<(f64, [f64; N])> {
    let xd: [DualSVec64<N>; N] = std::array::from_fn(|i| DualSVec64::from_re(x[i]).derivative(i));
    let y = f.eval(&xd)?;
    let g = y.eps.unwrap_generic(Const::<N>, U1);
    Ok((y.re, std::array::from_fn(|i| g[i])))
}

/// Values and Jacobian (m × N) of `f` at `x` for a compile-time dimension `N`, in one pass.
pub fn jacobian_static<F: VectorFn, const N: usize>(
    f: &F,
    x: &[f64; N],
) -> EvalResult<(Vec<f64>, DMatrix<f64>)> {
    let xd: [DualSVec64<N>; N] = std::array::from_fn(|i| DualSVec64::from_re(x[i]).derivative(i));
    let mut out = vec![DualSVec64::<N>::from_re(0.0); f.len_out()];
    f.eval(&xd, &mut out)?;
    let values = out.iter().map(|y| y.re).collect();
    let jac = DMatrix::from_fn(out.len(), N, |r, c| entry(&out[r].eps, c));
    Ok((values, jac))
}

/// Value, gradient and Hessian of `f` at `x` for a compile-time dimension `N`, in one pass of
/// `Dual2SVec64<N>` (cost O(N²) per operation of `f`).
pub fn hessian_static<F: ScalarFn, const N: usize>(
    f: &F,
    x: &[f64; N],
) -> EvalResult<(f64, [f64; N], SMatrix<f64, N, N>)> {
    let xd: [Dual2SVec64<N>; N] = std::array::from_fn(|i| Dual2SVec64::from_re(x[i]).derivative(i));
    let y = f.eval(&xd)?;
    let g = y.v1.unwrap_generic(U1, Const::<N>);
    let h = y.v2.unwrap_generic(Const::<N>, Const::<N>);
    Ok((y.re, std::array::from_fn(|i| g[i]), h))
}

/// Value and gradient of `f` at `x` (runtime n; chunked forward mode).
pub fn gradient<F: ScalarFn>(f: &F, x: &[f64]) -> EvalResult<(f64, Vec<f64>)> {
    let mut value = [0.0];
    let mut grad = vec![0.0; x.len()];
    jacobian_into(&AsVector(f), x, &mut value, &mut grad)?;
    Ok((value[0], grad))
}

/// Values and Jacobian (m × n) of `f` at `x` (runtime n; chunked forward mode).
pub fn jacobian<F: VectorFn>(f: &F, x: &[f64]) -> EvalResult<(Vec<f64>, DMatrix<f64>)> {
    let (m, n) = (f.len_out(), x.len());
    let mut values = vec![0.0; m];
    let mut jac = vec![0.0; m * n];
    jacobian_into(f, x, &mut values, &mut jac)?;
    Ok((values, DMatrix::from_row_slice(m, n, &jac)))
}

/// Value, gradient and Hessian of `f` at `x` (runtime n).
pub fn hessian<F: ScalarFn>(f: &F, x: &[f64]) -> EvalResult<(f64, Vec<f64>, DMatrix<f64>)> {
    let n = x.len();
    let mut grad = vec![0.0; n];
    let mut hess = vec![0.0; n * n];
    let value = weighted_hessian_into(&AsVector(f), x, &[1.0], &mut grad, &mut hess)?;
    Ok((value, grad, DMatrix::from_row_slice(n, n, &hess)))
}

/// Hessian of the weighted sum `wᵀ f(x)` (e.g. a Lagrangian's constraint part), runtime n.
pub fn weighted_hessian<F: VectorFn>(f: &F, x: &[f64], w: &[f64]) -> EvalResult<DMatrix<f64>> {
    let n = x.len();
    let mut grad = vec![0.0; n];
    let mut hess = vec![0.0; n * n];
    weighted_hessian_into(f, x, w, &mut grad, &mut hess)?;
    Ok(DMatrix::from_row_slice(n, n, &hess))
}

/// Values of `f` and its Jacobian, row-major `m × n`, into caller-owned buffers.
pub fn jacobian_into<F: VectorFn>(
    f: &F,
    x: &[f64],
    values: &mut [f64],
    jac: &mut [f64],
) -> EvalResult<()> {
    let n = within_inputs::<F>(x.len())?;
    // Each width is compiled only when `F` may have a number of inputs it is chosen for
    // (`VectorFn::MIN_INPUTS`, `VectorFn::MAX_INPUTS`); for any n the width chosen is the
    // smallest of {1, 2, 4, 8, 12, 16} covering it, else 32.
    if const { F::MIN_INPUTS <= 1 } && n <= 1 {
        return jacobian_chunked::<F, 1>(f, x, values, jac);
    }
    if const { F::MIN_INPUTS <= 2 } && n <= 2 {
        return jacobian_chunked::<F, 2>(f, x, values, jac);
    }
    if const { F::MAX_INPUTS > 2 && F::MIN_INPUTS <= 4 } && n <= 4 {
        return jacobian_chunked::<F, 4>(f, x, values, jac);
    }
    if const { F::MAX_INPUTS > 4 && F::MIN_INPUTS <= 8 } && n <= 8 {
        return jacobian_chunked::<F, 8>(f, x, values, jac);
    }
    if const { F::MAX_INPUTS > 8 && F::MIN_INPUTS <= 12 } && n <= 12 {
        return jacobian_chunked::<F, 12>(f, x, values, jac);
    }
    if const { F::MAX_INPUTS > 12 && F::MIN_INPUTS <= 16 } && n <= 16 {
        return jacobian_chunked::<F, 16>(f, x, values, jac);
    }
    if const { F::MAX_INPUTS > 16 } {
        return jacobian_chunked::<F, 32>(f, x, values, jac);
    }
    unreachable!(
        "n = {n} ≤ MAX_INPUTS = {} is covered by a width",
        F::MAX_INPUTS
    )
}

/// `n` if a function of type `F` may take `n` inputs ([`VectorFn::MIN_INPUTS`],
/// [`VectorFn::MAX_INPUTS`]), else an error naming the bound and `n`.
fn within_inputs<F: VectorFn>(n: usize) -> EvalResult<usize> {
    if n < F::MIN_INPUTS {
        return Err(super::EvalError::new(format!(
            "a function declared with at least {} inputs was called with {n}",
            F::MIN_INPUTS
        )));
    }
    if n > F::MAX_INPUTS {
        return Err(super::EvalError::new(format!(
            "a function declared with at most {} inputs was called with {n}",
            F::MAX_INPUTS
        )));
    }
    Ok(n)
}

/// Gradient and full (symmetric, row-major n × n) Hessian of `wᵀ f(x)` into caller-owned
/// buffers; returns the value `wᵀ f(x)`.
pub fn weighted_hessian_into<F: VectorFn>(
    f: &F,
    x: &[f64],
    w: &[f64],
    grad: &mut [f64],
    hess: &mut [f64],
) -> EvalResult<f64> {
    let n = within_inputs::<F>(x.len())?;
    // As in `jacobian_into`, only the passes `F` may need are compiled.
    if const { F::MIN_INPUTS <= 1 } && n <= 1 {
        return hessian_single_pass::<F, 1>(f, x, w, grad, hess);
    }
    if const { F::MIN_INPUTS <= 2 } && n <= 2 {
        return hessian_single_pass::<F, 2>(f, x, w, grad, hess);
    }
    if const { F::MAX_INPUTS > 2 && F::MIN_INPUTS <= 3 } && n <= 3 {
        return hessian_single_pass::<F, 3>(f, x, w, grad, hess);
    }
    if const { F::MAX_INPUTS > 3 && F::MIN_INPUTS <= 4 } && n <= 4 {
        return hessian_single_pass::<F, 4>(f, x, w, grad, hess);
    }
    if const { F::MAX_INPUTS > 4 && F::MIN_INPUTS <= 5 } && n <= 5 {
        return hessian_single_pass::<F, 5>(f, x, w, grad, hess);
    }
    if const { F::MAX_INPUTS > 5 && F::MIN_INPUTS <= 6 } && n <= 6 {
        return hessian_single_pass::<F, 6>(f, x, w, grad, hess);
    }
    if const { F::MAX_INPUTS > 6 && F::MIN_INPUTS <= 16 } && n <= 16 {
        return hessian_blocks::<F, 4>(f, x, w, grad, hess);
    }
    if const { F::MAX_INPUTS > 16 } {
        return hessian_blocks::<F, 16>(f, x, w, grad, hess);
    }
    unreachable!(
        "n = {n} ≤ MAX_INPUTS = {} is covered by a pass",
        F::MAX_INPUTS
    )
}

/// Entry `k` of a first-order derivative part (an absent part is zero).
/// The largest element [`jacobian_and_hessians_into`] takes (one `SymDual2` pass).
pub const MAX_FUSED_VARS: usize = 6;

/// Values, the row-major Jacobian and every output's Hessian of `f` at `x` (`n ≤ 6`) in one
/// second-order pass. `hessians` holds, per output, the lower triangle row by row: entry
/// `(a, b)`, `b ≤ a`, of output `r` at `r·n(n+1)/2 + a(a+1)/2 + b`.
pub fn jacobian_and_hessians_into<F: VectorFn>(
    f: &F,
    x: &[f64],
    values: &mut [f64],
    jac: &mut [f64],
    hessians: &mut [f64],
) -> EvalResult<()> {
    let n = within_inputs::<F>(x.len())?;
    if const { F::MIN_INPUTS <= 1 } && n <= 1 {
        return fused_pass::<F, 1>(f, x, values, jac, hessians);
    }
    if const { F::MIN_INPUTS <= 2 } && n <= 2 {
        return fused_pass::<F, 2>(f, x, values, jac, hessians);
    }
    if const { F::MAX_INPUTS > 2 && F::MIN_INPUTS <= 3 } && n <= 3 {
        return fused_pass::<F, 3>(f, x, values, jac, hessians);
    }
    if const { F::MAX_INPUTS > 3 && F::MIN_INPUTS <= 4 } && n <= 4 {
        return fused_pass::<F, 4>(f, x, values, jac, hessians);
    }
    if const { F::MAX_INPUTS > 4 && F::MIN_INPUTS <= 5 } && n <= 5 {
        return fused_pass::<F, 5>(f, x, values, jac, hessians);
    }
    if const { F::MAX_INPUTS > 5 && F::MIN_INPUTS <= 6 } && n <= 6 {
        return fused_pass::<F, 6>(f, x, values, jac, hessians);
    }
    Err(super::EvalError::new(format!(
        "jacobian_and_hessians_into takes at most {MAX_FUSED_VARS} variables, got {n}"
    )))
}

fn fused_pass<F: VectorFn, const W: usize>(
    f: &F,
    x: &[f64],
    values: &mut [f64],
    jac: &mut [f64],
    hessians: &mut [f64],
) -> EvalResult<()>
where
    Width<W>: SymDual2Width,
{
    let n = x.len();
    let packed = n * (n + 1) / 2;
    let zero = <Width<W> as SymDual2Width>::Dual::from(0.0);
    with_scratch(n, zero, |xd| {
        with_scratch(f.len_out(), zero, |out| {
            for (i, (d, &v)) in xd.iter_mut().zip(x).enumerate() {
                *d = <Width<W>>::variable(v, i);
            }
            f.eval(xd, out)?;
            for (r, y) in out.iter().enumerate() {
                values[r] = <Width<W>>::value(y);
                for a in 0..n {
                    jac[r * n + a] = <Width<W>>::gradient(y, a);
                    for b in 0..=a {
                        hessians[r * packed + a * (a + 1) / 2 + b] = <Width<W>>::hessian(y, a, b);
                    }
                }
            }
            Ok(())
        })
    })
}

fn entry<R: nalgebra::Dim, C: nalgebra::Dim>(d: &Derivative<f64, R, C>, k: usize) -> f64
where
    nalgebra::DefaultAllocator: nalgebra::allocator::Allocator<R, C>,
{
    d.0.as_ref().map_or(0.0, |m| m[k])
}

/// `Σ_r w_r y_r` evaluated in the dual type itself.
fn weighted_sum<D: Scalar>(w: &[f64], y: &[D]) -> D {
    y.iter()
        .zip(w)
        .fold(D::from(0.0), |acc, (&yr, &wr)| acc + yr * wr)
}

/// Runs `body` on `len` copies of `fill`, kept on the stack when `len ≤ 16` (element-sized
/// calls then allocate nothing).
fn with_scratch<T: Copy, R>(len: usize, fill: T, body: impl FnOnce(&mut [T]) -> R) -> R {
    if len <= 16 {
        let mut buf = [fill; 16];
        body(&mut buf[..len])
    } else {
        body(&mut vec![fill; len])
    }
}

fn jacobian_chunked<F: VectorFn, const W: usize>(
    f: &F,
    x: &[f64],
    values: &mut [f64],
    jac: &mut [f64],
) -> EvalResult<()> {
    let n = x.len();
    let zero = DualSVec64::<W>::from_re(0.0);
    with_scratch(n, zero, |xd| {
        with_scratch(f.len_out(), zero, |out| {
            for (d, &v) in xd.iter_mut().zip(x) {
                *d = DualSVec64::from_re(v);
            }
            let mut start = 0;
            loop {
                let end = (start + W).min(n);
                for (k, i) in (start..end).enumerate() {
                    xd[i] = xd[i].derivative(k);
                }
                f.eval(xd, out)?;
                for (r, y) in out.iter().enumerate() {
                    values[r] = y.re;
                    for (k, i) in (start..end).enumerate() {
                        jac[r * n + i] = entry(&y.eps, k);
                    }
                }
                for i in start..end {
                    xd[i] = DualSVec64::from_re(x[i]);
                }
                start = end;
                if start >= n {
                    return Ok(());
                }
            }
        })
    })
}

fn hessian_single_pass<F: VectorFn, const W: usize>(
    f: &F,
    x: &[f64],
    w: &[f64],
    grad: &mut [f64],
    hess: &mut [f64],
) -> EvalResult<f64>
where
    Width<W>: SymDual2Width,
{
    let n = x.len();
    let zero = <Width<W> as SymDual2Width>::Dual::from(0.0);
    with_scratch(n, zero, |xd| {
        with_scratch(f.len_out(), zero, |out| {
            for (i, (d, &v)) in xd.iter_mut().zip(x).enumerate() {
                *d = <Width<W>>::variable(v, i);
            }
            f.eval(xd, out)?;
            let y = weighted_sum(w, out);
            for i in 0..n {
                grad[i] = <Width<W>>::gradient(&y, i);
                for j in 0..n {
                    hess[i * n + j] = <Width<W>>::hessian(&y, i, j);
                }
            }
            Ok(<Width<W>>::value(&y))
        })
    })
}

fn hessian_blocks<F: VectorFn, const W: usize>(
    f: &F,
    x: &[f64],
    w: &[f64],
    grad: &mut [f64],
    hess: &mut [f64],
) -> EvalResult<f64> {
    let n = x.len();
    let zero = HyperDualSVec64::<W, W>::from_re(0.0);
    with_scratch(n, zero, |xd| {
        with_scratch(f.len_out(), zero, |out| {
            for (d, &v) in xd.iter_mut().zip(x) {
                *d = HyperDualSVec64::from_re(v);
            }
            hessian_block_passes(f, x, w, grad, hess, xd, out)
        })
    })
}

/// The block passes of [`hessian_blocks`] on caller-provided dual buffers.
fn hessian_block_passes<F: VectorFn, const W: usize>(
    f: &F,
    x: &[f64],
    w: &[f64],
    grad: &mut [f64],
    hess: &mut [f64],
    xd: &mut [HyperDualSVec64<W, W>],
    out: &mut [HyperDualSVec64<W, W>],
) -> EvalResult<f64> {
    let n = x.len();
    let chunk = |c: usize| c * W..((c + 1) * W).min(n);
    let mut value = 0.0;
    for ci in 0..n.div_ceil(W) {
        let rows = chunk(ci);
        for cols in (0..=ci).map(chunk) {
            for (k, i) in rows.clone().enumerate() {
                xd[i] = xd[i].derivative1(k);
            }
            for (k, j) in cols.clone().enumerate() {
                xd[j] = xd[j].derivative2(k);
            }
            f.eval(xd, out)?;
            let y = weighted_sum(w, out);
            value = y.re;
            for (a, i) in rows.clone().enumerate() {
                if rows == cols {
                    grad[i] = entry(&y.eps1, a);
                }
                for (b, j) in cols.clone().enumerate() {
                    let h = y.eps1eps2.0.as_ref().map_or(0.0, |m| m[(a, b)]);
                    hess[i * n + j] = h;
                    hess[j * n + i] = h;
                }
            }
            for i in rows.clone().chain(cols.clone()) {
                xd[i] = HyperDualSVec64::from_re(x[i]);
            }
        }
    }
    Ok(value)
}
