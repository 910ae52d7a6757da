//! The derivative drivers against closed-form derivatives, for every width and chunking path.

use nalgebra::DMatrix;
use stride::ad::{
    self, EvalResult, Scalar, ScalarFn, VectorFn, gradient_static, hessian_static, jacobian_static,
};

/// f(x) = Σ_i exp(a_i x_i) sin(x_{i+1 mod n}) + ½ (Σ x)², a_i = 0.1 (i + 1).
struct Mixed;

impl ScalarFn for Mixed {
    fn eval<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        let n = x.len();
        let mut f = D::from(0.0);
        let mut s = D::from(0.0);
        for i in 0..n {
            let a = 0.1 * (i + 1) as f64;
            f += (x[i] * a).exp() * x[(i + 1) % n].sin();
            s += x[i];
        }
        Ok(f + s * s * 0.5)
    }
}

fn mixed_exact(x: &[f64]) -> (f64, Vec<f64>, DMatrix<f64>) {
    let n = x.len();
    let s: f64 = x.iter().sum();
    let mut f = 0.5 * s * s;
    let mut g = vec![s; n];
    let mut h = DMatrix::from_element(n, n, 1.0);
    for i in 0..n {
        let (a, j) = (0.1 * (i + 1) as f64, (i + 1) % n);
        let e = (a * x[i]).exp();
        let (sj, cj) = (x[j].sin(), x[j].cos());
        f += e * sj;
        g[i] += a * e * sj;
        g[j] += e * cj;
        h[(i, i)] += a * a * e * sj;
        h[(i, j)] += a * e * cj;
        h[(j, i)] += a * e * cj;
        h[(j, j)] -= e * sj;
    }
    (f, g, h)
}

/// F_r(x) = x_r² x_{r+1} + cos(x_r + 2 x_{r+1}), r = 0..n−1, for a given n.
struct Chain(usize);

impl VectorFn for Chain {
    fn len_out(&self) -> usize {
        self.0 - 1
    }
    fn eval<D: Scalar>(&self, x: &[D], out: &mut [D]) -> EvalResult<()> {
        for (r, o) in out.iter_mut().enumerate() {
            *o = x[r] * x[r] * x[r + 1] + (x[r] + x[r + 1] * 2.0).cos();
        }
        Ok(())
    }
}

fn chain_exact(x: &[f64], w: &[f64]) -> (Vec<f64>, DMatrix<f64>, DMatrix<f64>) {
    let n = x.len();
    let mut values = vec![0.0; n - 1];
    let mut jac = DMatrix::zeros(n - 1, n);
    let mut hess = DMatrix::zeros(n, n);
    for r in 0..n - 1 {
        let (a, b) = (x[r], x[r + 1]);
        let u = a + 2.0 * b;
        values[r] = a * a * b + u.cos();
        jac[(r, r)] = 2.0 * a * b - u.sin();
        jac[(r, r + 1)] = a * a - 2.0 * u.sin();
        hess[(r, r)] += w[r] * (2.0 * b - u.cos());
        hess[(r, r + 1)] += w[r] * (2.0 * a - 2.0 * u.cos());
        hess[(r + 1, r)] += w[r] * (2.0 * a - 2.0 * u.cos());
        hess[(r + 1, r + 1)] += w[r] * (-4.0 * u.cos());
    }
    (values, jac, hess)
}

fn point(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| 0.3 + 0.17 * i as f64 - 0.05 * (i * i % 7) as f64)
        .collect()
}

/// Entry-wise relative error, with the denominator floored at 1.
fn assert_close(what: &str, got: &[f64], want: &[f64]) {
    assert_eq!(got.len(), want.len(), "{what}: length");
    for (k, (a, b)) in got.iter().zip(want).enumerate() {
        let err = (a - b).abs() / b.abs().max(1.0);
        assert!(err <= 1e-13, "{what}[{k}]: {a} vs {b} (rel err {err:.2e})");
    }
}

#[test]
fn runtime_gradient_and_hessian_every_width() {
    // Every single-pass Hessian width (1–6), 4×4 blocks (7–16, full and ragged), 16×16 blocks
    // (20, 37), and every gradient chunk width (1, 2, 3 → 4, 8, 12, 16, 32).
    for n in [1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 14, 20, 37] {
        let x = point(n);
        let (f, g, h) = mixed_exact(&x);
        let (fa, ga) = ad::gradient(&Mixed, &x).unwrap();
        assert_close(&format!("f n={n}"), &[fa], &[f]);
        assert_close(&format!("gradient n={n}"), &ga, &g);
        let (fh, gh, hh) = ad::hessian(&Mixed, &x).unwrap();
        assert_close(&format!("f (hessian pass) n={n}"), &[fh], &[f]);
        assert_close(&format!("gradient (hessian pass) n={n}"), &gh, &g);
        assert_close(&format!("hessian n={n}"), hh.as_slice(), h.as_slice());
    }
}

#[test]
fn static_drivers_match_closed_forms() {
    let x: [f64; 5] = std::array::from_fn(|i| point(5)[i]);
    let (f, g, h) = mixed_exact(&x);
    let (fs, gs) = gradient_static(&Mixed, &x).unwrap();
    assert_close("static f", &[fs], &[f]);
    assert_close("static gradient", &gs, &g);
    let (fh, gh, hh) = hessian_static(&Mixed, &x).unwrap();
    assert_close("static hessian f", &[fh], &[f]);
    assert_close("static hessian gradient", &gh, &g);
    assert_close("static hessian", hh.as_slice(), h.as_slice());
    let (values, jac) = jacobian_static(&Chain(5), &x).unwrap();
    let (v, j, _) = chain_exact(&x, &[0.0; 4]);
    assert_close("static jacobian values", &values, &v);
    assert_close("static jacobian", jac.as_slice(), j.as_slice());
}

#[test]
fn runtime_jacobian_and_weighted_hessian() {
    for n in [2, 4, 9, 17, 40] {
        let x = point(n);
        let w: Vec<f64> = (0..n - 1).map(|r| 1.0 - 0.3 * r as f64).collect();
        let (v, j, h) = chain_exact(&x, &w);
        let (values, jac) = ad::jacobian(&Chain(n), &x).unwrap();
        assert_close(&format!("values n={n}"), &values, &v);
        assert_close(&format!("jacobian n={n}"), jac.as_slice(), j.as_slice());
        let hess = ad::weighted_hessian(&Chain(n), &x, &w).unwrap();
        assert_close(
            &format!("weighted hessian n={n}"),
            hess.as_slice(),
            h.as_slice(),
        );
    }
}

/// A function that fails: the error reaches the caller of every driver.
struct Failing;

impl ScalarFn for Failing {
    fn eval<D: Scalar>(&self, x: &[D]) -> EvalResult<D> {
        if x[0] < 0.0 {
            return Err(stride::ad::EvalError::new("x[0] must be non-negative"));
        }
        Ok(x[0].sqrt())
    }
}

#[test]
fn evaluation_errors_reach_the_caller() {
    let x = [-1.0, 2.0];
    assert!(ad::gradient(&Failing, &x).is_err());
    assert!(ad::hessian(&Failing, &x).is_err());
    assert!(gradient_static(&Failing, &x).is_err());
    let msg = hessian_static(&Failing, &x).unwrap_err().to_string();
    assert_eq!(msg, "x[0] must be non-negative");
}

/// Up to its bound, a function declaring at most `B` inputs ([`BracketedChain`] from 0) gets
/// the bits of the unbounded one from every driver (the same width is chosen for every n, at
/// each edge of the ladder); beyond it, an error.
fn bounded_matches_unbounded<const B: usize>() {
    for n in 2..=B {
        let x: Vec<f64> = (0..n).map(|i| 0.3 + 0.17 * i as f64).collect();
        let w: Vec<f64> = (0..n - 1).map(|r| 1.0 - 0.4 * r as f64).collect();
        let bounded = ad::jacobian(&BracketedChain::<0, B>(n), &x).unwrap();
        assert_eq!(bounded, ad::jacobian(&Chain(n), &x).unwrap(), "B={B} n={n}");
        let bounded = ad::weighted_hessian(&BracketedChain::<0, B>(n), &x, &w).unwrap();
        assert_eq!(bounded, ad::weighted_hessian(&Chain(n), &x, &w).unwrap());
    }
    let x = vec![0.5; B + 1];
    let e = ad::jacobian(&BracketedChain::<0, B>(B + 1), &x).unwrap_err();
    let expected = format!(
        "a function declared with at most {B} inputs was called with {}",
        B + 1
    );
    assert_eq!(e.to_string(), expected);
    assert!(ad::weighted_hessian(&BracketedChain::<0, B>(B + 1), &x, &vec![1.0; B]).is_err());
}

/// [`Chain`] declaring between `L` and `B` inputs: the drivers compile only the widths
/// chosen for those sizes.
struct BracketedChain<const L: usize, const B: usize>(usize);

impl<const L: usize, const B: usize> VectorFn for BracketedChain<L, B> {
    const MIN_INPUTS: usize = L;
    const MAX_INPUTS: usize = B;
    fn len_out(&self) -> usize {
        Chain(self.0).len_out()
    }
    fn eval<D: Scalar>(&self, x: &[D], out: &mut [D]) -> EvalResult<()> {
        Chain(self.0).eval(x, out)
    }
}

/// Between its bounds, a bracketed function gets the bits of the unbounded one from every
/// driver (the width the ladder chooses for n is compiled, at each edge of the ladder); below
/// its lower bound, an error.
fn bracketed_matches_unbounded<const L: usize, const B: usize>() {
    for n in L..=B {
        let x: Vec<f64> = (0..n).map(|i| 0.3 + 0.17 * i as f64).collect();
        let w: Vec<f64> = (0..n - 1).map(|r| 1.0 - 0.4 * r as f64).collect();
        let f = BracketedChain::<L, B>(n);
        assert_eq!(
            ad::jacobian(&f, &x).unwrap(),
            ad::jacobian(&Chain(n), &x).unwrap()
        );
        let bracketed = ad::weighted_hessian(&f, &x, &w).unwrap();
        assert_eq!(
            bracketed,
            ad::weighted_hessian(&Chain(n), &x, &w).unwrap(),
            "L={L} B={B} n={n}"
        );
        if n <= ad::drivers::MAX_FUSED_VARS {
            let fused = fused_of(&f, &x);
            assert_eq!(fused, fused_of(&Chain(n), &x), "L={L} B={B} n={n}");
        }
    }
    let x = vec![0.5; L - 1];
    let e = ad::jacobian(&BracketedChain::<L, B>(L - 1), &x).unwrap_err();
    let expected = format!(
        "a function declared with at least {L} inputs was called with {}",
        L - 1
    );
    assert_eq!(e.to_string(), expected);
    assert!(ad::weighted_hessian(&BracketedChain::<L, B>(L - 1), &x, &vec![1.0; L - 2]).is_err());
}

/// Values, Jacobian and packed Hessians of one fused pass.
fn fused_of<F: VectorFn>(f: &F, x: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let (n, m) = (x.len(), f.len_out());
    let (mut values, mut jac, mut hessians) = (
        vec![0.0; m],
        vec![0.0; m * n],
        vec![0.0; m * n * (n + 1) / 2],
    );
    ad::drivers::jacobian_and_hessians_into(f, x, &mut values, &mut jac, &mut hessians).unwrap();
    (values, jac, hessians)
}

#[test]
fn declared_lower_input_bound_keeps_the_derivatives_and_rejects_fewer_inputs() {
    bracketed_matches_unbounded::<3, 3>();
    bracketed_matches_unbounded::<3, 5>();
    bracketed_matches_unbounded::<5, 9>();
    bracketed_matches_unbounded::<7, 7>();
    bracketed_matches_unbounded::<13, 17>();
    bracketed_matches_unbounded::<17, 40>();
}

#[test]
fn declared_input_bound_keeps_the_derivatives_and_rejects_more_inputs() {
    bounded_matches_unbounded::<2>();
    bounded_matches_unbounded::<3>();
    bounded_matches_unbounded::<6>();
    bounded_matches_unbounded::<9>();
    bounded_matches_unbounded::<17>();
}
