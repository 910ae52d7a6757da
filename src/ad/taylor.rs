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
use num_dual::{Derivative, DualSVec64};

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
}
