//! A second-order dual number with a dense gradient and a packed symmetric Hessian.
//!
//! `SymDual2<N, M>` carries a value `f`, its gradient `∇f ∈ ℝᴺ` and the lower triangle of its
//! Hessian `∇²f`, packed row by row into `M = N(N+1)/2` entries (entry `(i, j)`, `j ≤ i`, at
//! `i(i+1)/2 + j`). It is the scalar stride's Hessian drivers use for elements of up to six
//! variables. Compared with `num_dual::Dual2SVec64<N>` it stores the Hessian once instead of
//! twice, keeps no `Option` around the derivative parts, and works on plain arrays the compiler
//! unrolls and vectorises; on the gait's six-variable interval elements it makes a Hessian
//! evaluation several times faster (`cargo bench --bench gait -- eval`).
//!
//! Every operation is the second-order chain rule: for `y = φ(u)`,
//! `∇y = φ'(u) ∇u` and `∇²y = φ'(u) ∇²u + φ''(u) ∇u ∇uᵀ`; for `y = ψ(u, v)` the same with the
//! partial derivatives of `ψ` and the mixed term `ψ_uv (∇u ∇vᵀ + ∇v ∇uᵀ)`.

use num_dual::{DualNum, DualStruct, Mappable};
use num_traits::{FromPrimitive, Inv, Num, One, Signed, Zero};
use std::fmt;
use std::iter::{Product, Sum};
use std::ops::{
    Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Rem, RemAssign, Sub, SubAssign,
};

/// A value with its gradient and packed lower-triangular Hessian; `M` must be `N(N+1)/2`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SymDual2<const N: usize, const M: usize> {
    /// The value.
    pub re: f64,
    /// The gradient.
    pub grad: [f64; N],
    /// The Hessian's lower triangle, row by row.
    pub hess: [f64; M],
}

/// Position of Hessian entry `(i, j)` in the packed lower triangle.
pub const fn packed_index(i: usize, j: usize) -> usize {
    let (hi, lo) = if i >= j { (i, j) } else { (j, i) };
    hi * (hi + 1) / 2 + lo
}

impl<const N: usize, const M: usize> SymDual2<N, M> {
    const SIZE_CHECK: () = assert!(M == N * (N + 1) / 2, "SymDual2<N, M> needs M = N(N+1)/2");

    /// A constant: zero gradient and Hessian.
    #[inline]
    pub fn constant(re: f64) -> Self {
        let () = Self::SIZE_CHECK;
        Self {
            re,
            grad: [0.0; N],
            hess: [0.0; M],
        }
    }

    /// The independent variable `i` at `value`: unit gradient `eᵢ`, zero Hessian.
    #[inline]
    pub fn variable(value: f64, i: usize) -> Self {
        let mut x = Self::constant(value);
        x.grad[i] = 1.0;
        x
    }

    /// Hessian entry `(i, j)` (either triangle).
    #[inline]
    pub fn hessian(&self, i: usize, j: usize) -> f64 {
        self.hess[packed_index(i, j)]
    }

    /// `y = φ(self)` from `φ(u)`, `φ'(u)` and `φ''(u)`.
    #[inline]
    fn chain(&self, f0: f64, f1: f64, f2: f64) -> Self {
        let mut y = Self::constant(f0);
        for (yi, gi) in y.grad.iter_mut().zip(&self.grad) {
            *yi = f1 * gi;
        }
        let mut k = 0;
        for i in 0..N {
            let gi = f2 * self.grad[i];
            for j in 0..=i {
                y.hess[k] = f1 * self.hess[k] + gi * self.grad[j];
                k += 1;
            }
        }
        y
    }

    /// `y = ψ(self, v)` from `ψ`, its partials `ψ_u`, `ψ_v` and `ψ_uu`, `ψ_uv`, `ψ_vv`.
    #[inline]
    fn chain2(&self, v: &Self, f: f64, [fu, fv]: [f64; 2], [fuu, fuv, fvv]: [f64; 3]) -> Self {
        let (u, g, h) = (&self.grad, &v.grad, &v.hess);
        let mut y = Self::constant(f);
        for i in 0..N {
            y.grad[i] = fu * u[i] + fv * g[i];
        }
        let mut k = 0;
        for i in 0..N {
            for j in 0..=i {
                y.hess[k] = fu * self.hess[k]
                    + fv * h[k]
                    + fuu * u[i] * u[j]
                    + fvv * g[i] * g[j]
                    + fuv * (u[i] * g[j] + g[i] * u[j]);
                k += 1;
            }
        }
        y
    }

    /// The product rule: `∇(ab) = a∇b + b∇a`, `∇²(ab) = a∇²b + b∇²a + ∇a∇bᵀ + ∇b∇aᵀ`.
    #[inline]
    fn product(&self, b: &Self) -> Self {
        let a = self;
        let mut y = Self::constant(a.re * b.re);
        for i in 0..N {
            y.grad[i] = a.re * b.grad[i] + b.re * a.grad[i];
        }
        let mut k = 0;
        for i in 0..N {
            let (ai, bi) = (a.grad[i], b.grad[i]);
            for j in 0..=i {
                y.hess[k] = a.re * b.hess[k] + b.re * a.hess[k] + ai * b.grad[j] + bi * a.grad[j];
                k += 1;
            }
        }
        y
    }

    /// `1/u`: `φ' = −1/u²`, `φ'' = 2/u³`.
    #[inline]
    fn reciprocal(&self) -> Self {
        let r = 1.0 / self.re;
        self.chain(r, -r * r, 2.0 * r * r * r)
    }

    /// Adds `b`'s derivative parts, scaled by `s`, to `self`'s.
    #[inline]
    fn add_scaled(mut self, b: &Self, s: f64) -> Self {
        self.re += s * b.re;
        for (x, y) in self.grad.iter_mut().zip(&b.grad) {
            *x += s * y;
        }
        for (x, y) in self.hess.iter_mut().zip(&b.hess) {
            *x += s * y;
        }
        self
    }

    /// Every part multiplied by `s`.
    #[inline]
    fn scaled(mut self, s: f64) -> Self {
        self.re *= s;
        self.grad.iter_mut().for_each(|x| *x *= s);
        self.hess.iter_mut().for_each(|x| *x *= s);
        self
    }
}

/// Names the [`SymDual2`] of `K` variables, for code generic over the width: `Width<K>`
/// implements [`SymDual2Width`] for `K = 1, …, 16`.
pub struct Width<const K: usize>;

/// The packed second-order dual of a width, with its seeding and read-out.
pub trait SymDual2Width {
    /// `SymDual2<K, K(K+1)/2>`.
    type Dual: crate::ad::Scalar;
    /// Independent variable `i` at `value`.
    fn variable(value: f64, i: usize) -> Self::Dual;
    /// The value.
    fn value(y: &Self::Dual) -> f64;
    /// Gradient entry `i`.
    fn gradient(y: &Self::Dual, i: usize) -> f64;
    /// Hessian entry `(i, j)`.
    fn hessian(y: &Self::Dual, i: usize, j: usize) -> f64;
}

macro_rules! widths {
    ($($k:literal => $m:literal),*) => {$(
        impl SymDual2Width for Width<$k> {
            type Dual = SymDual2<$k, $m>;
            #[inline]
            fn variable(value: f64, i: usize) -> Self::Dual {
                SymDual2::variable(value, i)
            }
            #[inline]
            fn value(y: &Self::Dual) -> f64 {
                y.re
            }
            #[inline]
            fn gradient(y: &Self::Dual, i: usize) -> f64 {
                y.grad[i]
            }
            #[inline]
            fn hessian(y: &Self::Dual, i: usize, j: usize) -> f64 {
                y.hessian(i, j)
            }
        }
    )*};
}

widths!(1 => 1, 2 => 3, 3 => 6, 4 => 10, 5 => 15, 6 => 21, 7 => 28, 8 => 36, 9 => 45,
    10 => 55, 11 => 66, 12 => 78, 13 => 91, 14 => 105, 15 => 120, 16 => 136);

// ---- arithmetic with Self, &Self and f64 ----

impl<const N: usize, const M: usize> Neg for SymDual2<N, M> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        self.scaled(-1.0)
    }
}

macro_rules! binary_ops {
    ($($trait:ident $method:ident $assign:ident $assign_method:ident => $body:expr, $scalar:expr;)*) => {$(
        impl<const N: usize, const M: usize> $trait for SymDual2<N, M> {
            type Output = Self;
            #[inline]
            fn $method(self, b: Self) -> Self {
                let f: fn(&Self, &Self) -> Self = $body;
                f(&self, &b)
            }
        }
        impl<const N: usize, const M: usize> $trait<&SymDual2<N, M>> for SymDual2<N, M> {
            type Output = Self;
            #[inline]
            fn $method(self, b: &Self) -> Self {
                let f: fn(&Self, &Self) -> Self = $body;
                f(&self, b)
            }
        }
        impl<const N: usize, const M: usize> $trait<f64> for SymDual2<N, M> {
            type Output = Self;
            #[inline]
            fn $method(self, b: f64) -> Self {
                let f: fn(Self, f64) -> Self = $scalar;
                f(self, b)
            }
        }
        impl<const N: usize, const M: usize> $assign for SymDual2<N, M> {
            #[inline]
            fn $assign_method(&mut self, b: Self) {
                *self = $trait::$method(*self, b);
            }
        }
        impl<const N: usize, const M: usize> $assign<f64> for SymDual2<N, M> {
            #[inline]
            fn $assign_method(&mut self, b: f64) {
                *self = $trait::$method(*self, b);
            }
        }
    )*};
}

binary_ops! {
    Add add AddAssign add_assign => |a, b| a.add_scaled(b, 1.0), |mut a, b| { a.re += b; a };
    Sub sub SubAssign sub_assign => |a, b| a.add_scaled(b, -1.0), |mut a, b| { a.re -= b; a };
    Mul mul MulAssign mul_assign => |a, b| a.product(b), |a, b| a.scaled(b);
    Div div DivAssign div_assign => |a, b| a.product(&b.reciprocal()), |a, b| a.scaled(1.0 / b);
    Rem rem RemAssign rem_assign => |a, b| a.add_scaled(b, -(a.re / b.re).trunc()),
        |mut a, b| { a.re %= b; a };
}

// ---- num-traits ----

impl<const N: usize, const M: usize> Zero for SymDual2<N, M> {
    fn zero() -> Self {
        Self::constant(0.0)
    }
    fn is_zero(&self) -> bool {
        self.re == 0.0
    }
}

impl<const N: usize, const M: usize> One for SymDual2<N, M> {
    fn one() -> Self {
        Self::constant(1.0)
    }
}

impl<const N: usize, const M: usize> Num for SymDual2<N, M> {
    type FromStrRadixErr = <f64 as Num>::FromStrRadixErr;
    fn from_str_radix(s: &str, radix: u32) -> Result<Self, Self::FromStrRadixErr> {
        f64::from_str_radix(s, radix).map(Self::constant)
    }
}

impl<const N: usize, const M: usize> Signed for SymDual2<N, M> {
    fn abs(&self) -> Self {
        if self.re < 0.0 { -*self } else { *self }
    }
    fn abs_sub(&self, other: &Self) -> Self {
        if self.re > other.re {
            *self - *other
        } else {
            Self::zero()
        }
    }
    fn signum(&self) -> Self {
        Self::constant(self.re.signum())
    }
    fn is_positive(&self) -> bool {
        self.re.is_sign_positive()
    }
    fn is_negative(&self) -> bool {
        self.re.is_sign_negative()
    }
}

impl<const N: usize, const M: usize> Inv for SymDual2<N, M> {
    type Output = Self;
    fn inv(self) -> Self {
        self.reciprocal()
    }
}

impl<const N: usize, const M: usize> Sum for SymDual2<N, M> {
    fn sum<I: Iterator<Item = Self>>(iter: I) -> Self {
        iter.fold(Self::zero(), |acc, x| acc + x)
    }
}

impl<const N: usize, const M: usize> Product for SymDual2<N, M> {
    fn product<I: Iterator<Item = Self>>(iter: I) -> Self {
        iter.fold(Self::one(), |acc, x| acc * x)
    }
}

impl<const N: usize, const M: usize> FromPrimitive for SymDual2<N, M> {
    fn from_i64(n: i64) -> Option<Self> {
        Some(Self::constant(n as f64))
    }
    fn from_u64(n: u64) -> Option<Self> {
        Some(Self::constant(n as f64))
    }
    fn from_f64(n: f64) -> Option<Self> {
        Some(Self::constant(n))
    }
}

impl<const N: usize, const M: usize> From<f64> for SymDual2<N, M> {
    fn from(re: f64) -> Self {
        Self::constant(re)
    }
}

impl<const N: usize, const M: usize> PartialEq<f64> for SymDual2<N, M> {
    fn eq(&self, other: &f64) -> bool {
        self.re == *other
    }
}

impl<const N: usize, const M: usize> PartialOrd for SymDual2<N, M> {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        self.re.partial_cmp(&other.re)
    }
}

impl<const N: usize, const M: usize> PartialOrd<f64> for SymDual2<N, M> {
    fn partial_cmp(&self, other: &f64) -> Option<std::cmp::Ordering> {
        self.re.partial_cmp(other)
    }
}

impl<const N: usize, const M: usize> fmt::Display for SymDual2<N, M> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} + {:?}ε1 + {:?}ε1²", self.re, self.grad, self.hess)
    }
}

// ---- num-dual ----

impl<const N: usize, const M: usize> DualStruct for SymDual2<N, M> {
    type Real = f64;
    type Inner = f64;
    fn re(&self) -> f64 {
        self.re
    }
    fn from_inner(inner: &f64) -> Self {
        Self::constant(*inner)
    }
}

impl<const N: usize, const M: usize> Mappable<Self> for SymDual2<N, M> {
    type Output<O> = O;
    fn map_dual<F: Fn(Self) -> O, O>(self, f: F) -> O {
        f(self)
    }
}

impl<const N: usize, const M: usize> DualNum for SymDual2<N, M> {
    type Primitive = f64;
    const NDERIV: usize = 2;
    type InnerDual = f64;

    fn from_re(re: f64) -> Self {
        Self::constant(re)
    }
    fn scale(self, factor: &f64) -> Self {
        self.scaled(*factor)
    }
    fn recip(&self) -> Self {
        self.reciprocal()
    }
    fn powi(&self, n: i32) -> Self {
        match n {
            0 => Self::one(),
            1 => *self,
            2 => self.product(self),
            _ => {
                let p = self.re.powi(n - 2);
                let nf = f64::from(n);
                self.chain(p * self.re * self.re, nf * p * self.re, nf * (nf - 1.0) * p)
            }
        }
    }
    fn powf(&self, n: f64) -> Self {
        if n == 0.0 {
            Self::one()
        } else if n == 1.0 {
            *self
        } else if n == 2.0 {
            self.product(self)
        } else {
            let p = self.re.powf(n - 2.0);
            self.chain(p * self.re * self.re, n * p * self.re, n * (n - 1.0) * p)
        }
    }
    fn sqrt(&self) -> Self {
        let s = self.re.sqrt();
        let d = 0.5 / s;
        self.chain(s, d, -0.5 * d / self.re)
    }
    fn cbrt(&self) -> Self {
        let c = self.re.cbrt();
        let d = c / (3.0 * self.re);
        self.chain(c, d, -2.0 * d / (3.0 * self.re))
    }
    fn exp(&self) -> Self {
        let e = self.re.exp();
        self.chain(e, e, e)
    }
    fn exp2(&self) -> Self {
        let (e, l) = (self.re.exp2(), std::f64::consts::LN_2);
        self.chain(e, e * l, e * l * l)
    }
    fn exp_m1(&self) -> Self {
        let e = self.re.exp();
        self.chain(self.re.exp_m1(), e, e)
    }
    fn ln(&self) -> Self {
        let r = 1.0 / self.re;
        self.chain(self.re.ln(), r, -r * r)
    }
    fn log(&self, base: f64) -> Self {
        self.ln().scaled(1.0 / base.ln())
    }
    fn log2(&self) -> Self {
        self.ln().scaled(std::f64::consts::LOG2_E)
    }
    fn log10(&self) -> Self {
        self.ln().scaled(std::f64::consts::LOG10_E)
    }
    fn ln_1p(&self) -> Self {
        let r = 1.0 / (1.0 + self.re);
        self.chain(self.re.ln_1p(), r, -r * r)
    }
    fn sin(&self) -> Self {
        let (s, c) = self.re.sin_cos();
        self.chain(s, c, -s)
    }
    fn cos(&self) -> Self {
        let (s, c) = self.re.sin_cos();
        self.chain(c, -s, -c)
    }
    fn tan(&self) -> Self {
        let t = self.re.tan();
        let d = 1.0 + t * t;
        self.chain(t, d, 2.0 * t * d)
    }
    fn sin_cos(&self) -> (Self, Self) {
        let (s, c) = self.re.sin_cos();
        (self.chain(s, c, -s), self.chain(c, -s, -c))
    }
    fn asin(&self) -> Self {
        let q = 1.0 / (1.0 - self.re * self.re);
        let d = q.sqrt();
        self.chain(self.re.asin(), d, self.re * d * q)
    }
    fn acos(&self) -> Self {
        let q = 1.0 / (1.0 - self.re * self.re);
        let d = q.sqrt();
        self.chain(self.re.acos(), -d, -self.re * d * q)
    }
    fn atan(&self) -> Self {
        let d = 1.0 / (1.0 + self.re * self.re);
        self.chain(self.re.atan(), d, -2.0 * self.re * d * d)
    }
    /// `atan2(u, v)` with `u = self`: `ψ_u = v/r²`, `ψ_v = −u/r²`, `r² = u² + v²`.
    fn atan2(&self, other: Self) -> Self {
        let (u, v) = (self.re, other.re);
        let q = 1.0 / (u * u + v * v);
        let q2 = q * q;
        self.chain2(
            &other,
            u.atan2(v),
            [v * q, -u * q],
            [-2.0 * u * v * q2, (u * u - v * v) * q2, 2.0 * u * v * q2],
        )
    }
    fn sinh(&self) -> Self {
        let (s, c) = (self.re.sinh(), self.re.cosh());
        self.chain(s, c, s)
    }
    fn cosh(&self) -> Self {
        let (s, c) = (self.re.sinh(), self.re.cosh());
        self.chain(c, s, c)
    }
    fn tanh(&self) -> Self {
        let t = self.re.tanh();
        let d = 1.0 - t * t;
        self.chain(t, d, -2.0 * t * d)
    }
    fn asinh(&self) -> Self {
        let q = 1.0 / (self.re * self.re + 1.0);
        let d = q.sqrt();
        self.chain(self.re.asinh(), d, -self.re * d * q)
    }
    fn acosh(&self) -> Self {
        let q = 1.0 / (self.re * self.re - 1.0);
        let d = q.sqrt();
        self.chain(self.re.acosh(), d, -self.re * d * q)
    }
    fn atanh(&self) -> Self {
        let d = 1.0 / (1.0 - self.re * self.re);
        self.chain(self.re.atanh(), d, 2.0 * self.re * d * d)
    }
    /// `j₀(u) = sin u / u` (its limit 1 − u²/6 below machine epsilon).
    fn sph_j0(&self) -> Self {
        if self.re.abs() < f64::EPSILON {
            Self::one() - self.product(self) * (1.0 / 6.0)
        } else {
            self.sin() / *self
        }
    }
    /// `j₁(u) = (sin u − u cos u)/u²` (its limit u/3 below machine epsilon).
    fn sph_j1(&self) -> Self {
        if self.re.abs() < f64::EPSILON {
            *self * (1.0 / 3.0)
        } else {
            let (s, c) = self.sin_cos();
            (s - self.product(&c)) / self.product(self)
        }
    }
    /// `j₂(u) = ((3 − u²) sin u − 3u cos u)/u³` (its limit u²/15 below machine epsilon).
    fn sph_j2(&self) -> Self {
        if self.re.abs() < f64::EPSILON {
            self.product(self) * (1.0 / 15.0)
        } else {
            let (s, c) = self.sin_cos();
            let u2 = self.product(self);
            (s * 3.0 - self.product(&c) * 3.0 - u2.product(&s)) / u2.product(self)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ad::Scalar;
    use num_dual::Dual2SVec64;

    type S3 = SymDual2<3, 6>;

    /// Checks `f` in `SymDual2<3, 6>` against `num_dual::Dual2SVec64<3>` at `x`.
    fn agrees(
        name: &str,
        x: [f64; 3],
        f: impl Fn([S3; 3]) -> S3,
        g: impl Fn([Dual2SVec64<3>; 3]) -> Dual2SVec64<3>,
    ) {
        let ours = f(std::array::from_fn(|i| S3::variable(x[i], i)));
        let reference = g(std::array::from_fn(|i| {
            Dual2SVec64::from_re(x[i]).derivative(i)
        }));
        let close = |a: f64, b: f64, what: &str| {
            assert!(
                (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
                "{name}: {what} {a} vs {b}"
            )
        };
        close(ours.re, reference.re, "value");
        let grad = reference.v1.0.expect("gradient");
        let hess = reference.v2.0.expect("Hessian");
        for i in 0..3 {
            close(ours.grad[i], grad[i], "gradient");
            for j in 0..3 {
                close(ours.hessian(i, j), hess[(i, j)], "Hessian");
            }
        }
    }

    /// A test function written once over the scalar, so both types evaluate the same formula.
    macro_rules! check {
        ($name:expr, $x:expr, |$v:ident| $body:expr) => {{
            fn f<D: Scalar>($v: [D; 3]) -> D {
                $body
            }
            agrees($name, $x, f::<S3>, f::<Dual2SVec64<3>>);
        }};
    }

    const X: [f64; 3] = [0.3, -0.7, 1.9];

    #[test]
    fn arithmetic_matches_num_dual() {
        check!("product", X, |v| v[0] * v[1] * v[2] + v[0] * 3.0 - v[2]);
        check!("quotient", X, |v| (v[0] + v[1]) / (v[2] * v[0] - 4.0));
        check!("negation and sums", X, |v| -(v[0] - v[1])
            + v[2] * v[2] / 2.0);
        check!("reciprocal", X, |v| (v[2] * v[1]).recip());
        check!("assign ops", X, |v| {
            let mut y = v[0];
            y += v[1];
            y *= v[2];
            y -= 2.0;
            y /= v[0] + 1.0;
            y
        });
    }

    #[test]
    fn powers_and_roots_match_num_dual() {
        check!("powi", X, |v| (v[0] * v[2]).powi(3)
            + v[1].powi(-2)
            + v[2].powi(2));
        check!("powf", X, |v| v[2].powf(2.5) + (v[0] + 1.0).powf(-0.3));
        check!("sqrt", X, |v| (v[0] * v[0] + v[2]).sqrt());
        check!("cbrt", X, |v| (v[1] * v[2]).cbrt());
    }

    #[test]
    fn exponentials_and_logarithms_match_num_dual() {
        check!("exp", X, |v| (v[0] * v[1]).exp()
            + (v[2] * 0.1).exp_m1()
            + v[0].exp2());
        check!("ln", X, |v| (v[2] * v[0]).ln() + v[2].log2() + v[2].log10());
        check!("log base", X, |v| (v[2] + v[0]).log(3.0)
            + (v[0] * v[2]).ln_1p());
    }

    #[test]
    fn trigonometric_functions_match_num_dual() {
        check!("sin cos tan", X, |v| (v[0] * v[1]).sin() * v[2].cos()
            + (v[0] + v[1]).tan());
        check!("sin_cos", X, |v| {
            let (s, c) = (v[0] * v[2]).sin_cos();
            s * v[1] + c
        });
        check!("asin acos atan", X, |v| {
            (v[0] * v[1]).asin() + (v[0] * 0.5 + v[1] * 0.2).acos() + (v[2] * v[1]).atan()
        });
        check!("atan2", X, |v| (v[0] * v[2]).atan2(v[1] - v[0]));
        check!("atan2 other quadrant", [-0.4, -1.3, 0.2], |v| v[1]
            .atan2(v[0] * v[2]));
    }

    #[test]
    fn hyperbolic_functions_match_num_dual() {
        check!("sinh cosh tanh", X, |v| (v[0] * v[1]).sinh()
            + v[2].cosh() * (v[0] - v[1]).tanh());
        check!("asinh acosh atanh", X, |v| {
            (v[0] * v[1]).asinh() + (v[2] * v[2]).acosh() + (v[0] * v[1] * 0.5).atanh()
        });
    }

    #[test]
    fn spherical_bessel_functions_match_num_dual() {
        check!("sph_j large", X, |v| (v[0] * v[2]).sph_j0()
            + v[2].sph_j1()
            + (v[2] * v[0]).sph_j2());
        check!("sph_j at zero", [1e-17, -2e-17, 0.0], |v| {
            (v[0] + v[1]).sph_j0() + (v[2] + v[0]).sph_j1() + (v[2] - v[0]).sph_j2()
        });
    }

    #[test]
    fn packed_index_walks_the_lower_triangle_row_by_row() {
        let mut k = 0;
        for i in 0..6 {
            for j in 0..=i {
                assert_eq!(packed_index(i, j), k);
                assert_eq!(packed_index(j, i), k);
                k += 1;
            }
        }
    }
}
