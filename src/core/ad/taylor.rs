//! Taylor transfer: the derivatives of a small inner map, computed in a dual sized to its own
//! inputs and carried into the caller's scalar.
//!
//! A model often contains a piece that reads few inputs but costs many operations — a leg's
//! kinematics inside every stage of an integrator step, say. Evaluated directly in a wide dual
//! (a `Dual2SVec64<6>` inside an element Hessian), every one of those operations pays for the
//! wide dual. In truncated Taylor arithmetic of order p (`D::NDERIV = p`), products of more than
//! p infinitesimal parts vanish, so for p ≤ 2 the map's value at `x` is *exactly* its Taylor
//! polynomial of degree p at the real parts, evaluated in `D`:
//!
//! `m(x) = m(x̄) + ∇m(x̄)·δ + ½ δᵀ∇²m(x̄) δ`,  `δ = x − x̄` (the infinitesimal part of `x`).
//!
//! [`transfer`] computes `m(x̄)`, `∇m` and `∇²m` in one pass of `DualSVec64<K>` or
//! [`SymDual2`](super::SymDual2) of width K and then costs `O(K²)` operations in `D` — instead of every operation of
//! the map. For `f64` and for scalars of order 3 and more it evaluates the map directly, so the
//! result is the same as direct evaluation for every scalar, up to rounding.

use super::Scalar;
use super::sym_dual2::{SymDual2Width, Width};
use nalgebra::Dim;
use num_dual::{Derivative, Dual2_64, Dual3_64, Dual64, DualSVec64};

/// A smooth map `ℝᴷ → ℝᴹ` written once over the scalar, to be evaluated by [`transfer`].
pub trait InnerMap<const K: usize, const M: usize> {
    /// The map at `x`.
    fn eval<E: Scalar>(&self, x: [E; K]) -> [E; M];
}

/// `map(x)` in the caller's scalar, with the map's derivatives taken in a dual of width `K`
/// (see the module documentation for why this is exact).
pub fn transfer<D: Scalar, const K: usize, const M: usize>(
    map: &impl InnerMap<K, M>,
    x: [D; K],
) -> [D; M]
where
    Width<K>: SymDual2Width,
{
    match D::NDERIV {
        1 => first_order(map, x),
        2 => second_order(map, x),
        _ => map.eval(x),
    }
}

/// The infinitesimal parts `δ = x − x̄`.
fn infinitesimal<D: Scalar, const K: usize>(x: &[D; K]) -> [D; K] {
    x.map(|v| v - D::from(v.re()))
}

/// Entry `k` of a derivative part (an absent part is zero).
fn entry<R: Dim, C: Dim>(d: &Derivative<f64, R, C>, k: usize) -> f64
where
    nalgebra::DefaultAllocator: nalgebra::allocator::Allocator<R, C>,
{
    d.0.as_ref().map_or(0.0, |m| m[k])
}

/// `m(x̄) + ∇m(x̄)·δ`, exact when `D::NDERIV = 1`.
fn first_order<D: Scalar, const K: usize, const M: usize>(
    map: &impl InnerMap<K, M>,
    x: [D; K],
) -> [D; M] {
    let seeded: [DualSVec64<K>; K] =
        std::array::from_fn(|i| DualSVec64::from_re(x[i].re()).derivative(i));
    let delta = infinitesimal(&x);
    map.eval(seeded).map(|y| {
        (0..K).fold(D::from(y.re), |acc, i| match entry(&y.eps, i) {
            0.0 => acc,
            g => acc + delta[i] * g,
        })
    })
}

/// `m(x̄) + Σᵢ δᵢ (∂ᵢm + ½ ∂ᵢᵢm δᵢ + Σ_{j>i} ∂ᵢⱼm δⱼ)`, exact when `D::NDERIV = 2`.
fn second_order<D: Scalar, const K: usize, const M: usize>(
    map: &impl InnerMap<K, M>,
    x: [D; K],
) -> [D; M]
where
    Width<K>: SymDual2Width,
{
    let seeded: [<Width<K> as SymDual2Width>::Dual; K] =
        std::array::from_fn(|i| <Width<K>>::variable(x[i].re(), i));
    let delta = infinitesimal(&x);
    map.eval(seeded).map(|y| {
        (0..K).fold(D::from(<Width<K>>::value(&y)), |acc, i| {
            let mut factor = D::from(<Width<K>>::gradient(&y, i));
            factor += delta[i] * (0.5 * <Width<K>>::hessian(&y, i, i));
            for (j, &dj) in delta.iter().enumerate().skip(i + 1) {
                factor += dj * <Width<K>>::hessian(&y, j, i);
            }
            acc + delta[i] * factor
        })
    })
}

/// `map(x)` for a univariate map, its derivatives taken in the one-variable dual of the
/// caller's order: `f(x) = f(x̄) + f′δ + ½f″δ² + ⅙f‴δ³` with `δ = x − x̄`, exact for
/// `D::NDERIV ≤ 3` (every product of four infinitesimal parts vanishes). It costs one pass of
/// `Dual64`, `Dual2_64` or `Dual3_64` and at most two products in `D` per output, whatever
/// the map's length — worth it for a chain of transcendental functions of one input, such as
/// the leg's triangle angles. `f64` and higher orders evaluate the map directly.
pub fn transfer_univariate<D: Scalar, const M: usize>(map: &impl InnerMap<1, M>, x: D) -> [D; M] {
    let at = x.re();
    let delta = x - D::from(at);
    match D::NDERIV {
        1 => map
            .eval([Dual64::from_re(at).derivative()])
            .map(|y| delta * y.eps + y.re),
        2 => map
            .eval([Dual2_64::from_re(at).derivative()])
            .map(|y| delta * (delta * (0.5 * y.v2) + y.v1) + y.re),
        3 => map.eval([Dual3_64::from_re(at).derivative()]).map(|y| {
            let inner = delta * (y.v3 / 6.0) + 0.5 * y.v2;
            delta * (delta * inner + y.v1) + y.re
        }),
        _ => map.eval([x]),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::{Dual2SVec64, DualSVec64, HyperDualSVec64};

    /// A map with every kind of operation the legs use.
    struct Sample;

    impl InnerMap<2, 2> for Sample {
        fn eval<E: Scalar>(&self, [x, y]: [E; 2]) -> [E; 2] {
            let r = (x * x + y * y).sqrt();
            let a = (-x).atan2(y);
            [(r * 0.7).acos() * a.sin(), (x * y).exp() / r]
        }
    }

    /// Three inputs that mix two variables, so the Taylor part has cross terms.
    fn inputs<D: Scalar>(seed: impl Fn(f64, usize) -> D) -> [D; 2] {
        let (u, v) = (seed(0.3, 0), seed(0.9, 1));
        [u * 0.5 + v * 0.25, v - u * u * 0.1]
    }

    fn close(a: f64, b: f64) {
        assert!((a - b).abs() <= 1e-13 * (1.0 + b.abs()), "{a} vs {b}");
    }

    #[test]
    fn f64_is_direct_evaluation() {
        let x = inputs(|v, _| v);
        assert_eq!(transfer(&Sample, x), Sample.eval(x));
    }

    #[test]
    fn first_order_matches_direct_evaluation() {
        let x = inputs(|v, i| DualSVec64::<2>::from_re(v).derivative(i));
        for (t, d) in transfer(&Sample, x).iter().zip(Sample.eval(x)) {
            close(t.re, d.re);
            for k in 0..2 {
                close(entry(&t.eps, k), entry(&d.eps, k));
            }
        }
    }

    #[test]
    fn second_order_matches_direct_evaluation() {
        let x = inputs(|v, i| Dual2SVec64::<2>::from_re(v).derivative(i));
        for (t, d) in transfer(&Sample, x).iter().zip(Sample.eval(x)) {
            close(t.re, d.re);
            for k in 0..2 {
                close(entry(&t.v1, k), entry(&d.v1, k));
            }
            for k in 0..4 {
                close(entry(&t.v2, k), entry(&d.v2, k));
            }
        }
    }

    #[test]
    fn hyper_dual_cross_terms_match_direct_evaluation() {
        let x = inputs(|v, i| {
            let h = HyperDualSVec64::<1, 1>::from_re(v);
            if i == 0 {
                h.derivative1(0)
            } else {
                h.derivative2(0)
            }
        });
        for (t, d) in transfer(&Sample, x).iter().zip(Sample.eval(x)) {
            close(t.re, d.re);
            close(entry(&t.eps1, 0), entry(&d.eps1, 0));
            close(entry(&t.eps2, 0), entry(&d.eps2, 0));
            close(entry(&t.eps1eps2, 0), entry(&d.eps1eps2, 0));
        }
    }

    /// A univariate chain like the leg's triangle angles: a ratio into a smoothed `acos`.
    struct Angle;

    impl InnerMap<1, 1> for Angle {
        fn eval<E: Scalar>(&self, [l]: [E; 1]) -> [E; 1] {
            [crate::ad::smooth_acos((l * l + 0.3) / (l * 1.4), 1e-4).sin()]
        }
    }

    fn close_all(t: &[f64], d: &[f64]) {
        assert_eq!(t.len(), d.len());
        for (a, b) in t.iter().zip(d) {
            close(*a, *b);
        }
    }

    #[test]
    fn univariate_matches_direct_evaluation_to_third_order() {
        use crate::ad::SymDual2;
        use num_dual::{Dual, Dual3_64, HyperDual64};
        let at = 0.83;
        assert_eq!(transfer_univariate(&Angle, at), Angle.eval([at]));
        // A mixed input, so the Taylor part sees every kind of infinitesimal.
        let d1 = Dual64::from_re(at).derivative() * 0.7;
        let (t, d) = (transfer_univariate(&Angle, d1)[0], Angle.eval([d1])[0]);
        close_all(&[t.re, t.eps], &[d.re, d.eps]);
        let h = HyperDual64::from_re(at).derivative1().derivative2();
        let h = h * h * 0.5 + h;
        let (t, d) = (transfer_univariate(&Angle, h)[0], Angle.eval([h])[0]);
        close_all(
            &[t.re, t.eps1, t.eps2, t.eps1eps2],
            &[d.re, d.eps1, d.eps2, d.eps1eps2],
        );
        let d3 = Dual3_64::from_re(at).derivative();
        let d3 = d3 * d3 * 0.25 - d3 * 0.5;
        let (t, d) = (transfer_univariate(&Angle, d3)[0], Angle.eval([d3])[0]);
        close_all(&[t.re, t.v1, t.v2, t.v3], &[d.re, d.v1, d.v2, d.v3]);
        // The leg's nesting: a directional dual over a two-variable Hessian dual.
        let (u, v) = (
            SymDual2::<2, 3>::variable(at, 0),
            SymDual2::variable(0.1, 1),
        );
        let nested = Dual::new(u + u * v * 0.3, v * v - u);
        let (t, d) = (
            transfer_univariate(&Angle, nested)[0],
            Angle.eval([nested])[0],
        );
        let parts = |x: &Dual<SymDual2<2, 3>>| {
            [x.re, x.eps]
                .iter()
                .flat_map(|p| [[p.re].as_slice(), &p.grad, &p.hess].concat())
                .collect::<Vec<_>>()
        };
        close_all(&parts(&t), &parts(&d));
    }
}
