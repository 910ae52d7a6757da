//! Smooth replacements for `abs`, `min`, `max`, `clamp` and `acos`, generic over [`Scalar`].
//!
//! An interior-point solver needs twice continuously differentiable functions. These
//! approximations are analytic everywhere and converge to the non-smooth originals as the
//! smoothing parameter goes to zero.

use super::Scalar;
use std::f64::consts::FRAC_2_PI;

/// Smooth absolute value `x·(2/π)·atan(x/ε)` (the paper's smoothing of |Γᵀ Θ̇|).
///
/// Even, non-negative, and within `2ε/π` of `|x|` for all x (the gap is largest as |x| → ∞);
/// its derivative at 0 is 0 and its second derivative at 0 is `4/(π ε)`.
pub fn smooth_abs<D: Scalar>(x: D, eps: f64) -> D {
    x * (x / eps).atan() * FRAC_2_PI
}

/// Smooth minimum `(a + b − √((a − b)² + e²)) / 2`.
///
/// Below `min(a, b)` by at most `e/2` (at `a = b`) and by `e²/(4|a − b|)` far from the kink.
/// Evaluated in the cancellation-free form `m − e²/(2(s + |a − b|))` with `m = min(a, b)` and
/// `s = √((a − b)² + e²)`, which is the same function but keeps full relative accuracy of the
/// small correction when `|a − b| ≫ e`.
pub fn smooth_min<D: Scalar>(a: D, b: D, e: f64) -> D {
    let (lo, gap) = if a < b { (a, b - a) } else { (b, a - b) };
    lo - correction(gap, e)
}

/// Smooth maximum `(a + b + √((a − b)² + e²)) / 2`, the mirror image of [`smooth_min`].
pub fn smooth_max<D: Scalar>(a: D, b: D, e: f64) -> D {
    let (hi, gap) = if a < b { (b, b - a) } else { (a, a - b) };
    hi + correction(gap, e)
}

/// `(s − gap)/2 = e²/(2(s + gap))` with `s = √(gap² + e²)`, for `gap ≥ 0`.
fn correction<D: Scalar>(gap: D, e: f64) -> D {
    let s = (gap * gap + e * e).sqrt();
    (s + gap).recip() * (e * e * 0.5)
}

/// Smooth clamp of `x` into `[lo, hi]`: `smooth_max(smooth_min(x, hi, e), lo, e)`.
pub fn smooth_clamp<D: Scalar>(x: D, lo: f64, hi: f64, e: f64) -> D {
    smooth_max(smooth_min(x, D::from(hi), e), D::from(lo), e)
}

/// `acos` of the argument smoothly clamped into `[−1, 1]` (DESIGN: ε_acos = 1e-4).
///
/// `acos` has an infinite derivative at ±1 and no real value beyond; kinematic maps evaluate
/// it on ratios that leave [−1, 1] when a leg is over-stretched during a line search. The
/// clamped argument stays strictly inside (−1, 1): at `x = ±1` it is `±(1 − e/2)` to first
/// order, so value, first and second derivative are finite at and beyond ±1, and for
/// `|x| ≤ 1 − δ` with `δ ≫ e` the result differs from `acos(x)` by `O(e²/δ^{3/2})`.
///
/// A margin of `max(e², 4·f64::EPSILON)` keeps the clamped value representably below 1 even for
/// huge |x|, where the smooth clamp alone would round to exactly ±1.
pub fn smooth_acos<D: Scalar>(x: D, e: f64) -> D {
    let edge = 1.0 - (e * e).max(4.0 * f64::EPSILON);
    smooth_clamp(x, -edge, edge, e).acos()
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::{Dual2_64, second_derivative};

    fn d012(f: impl Fn(Dual2_64) -> Dual2_64, x: f64) -> (f64, f64, f64) {
        second_derivative(f, x)
    }

    #[test]
    fn smooth_abs_matches_closed_form() {
        let eps = 1e-3;
        for &x in &[-2.0, -1e-3, 0.0, 3e-4, 0.7] {
            let (v, d1, d2) = d012(|x| smooth_abs(x, eps), x);
            let u = x / eps;
            let v_ref = x * FRAC_2_PI * u.atan();
            let d1_ref = FRAC_2_PI * (u.atan() + u / (1.0 + u * u));
            let d2_ref = FRAC_2_PI * 2.0 / (eps * (1.0 + u * u).powi(2));
            assert!((v - v_ref).abs() <= 1e-15 * (1.0 + v_ref.abs()));
            assert!((d1 - d1_ref).abs() <= 1e-14 * (1.0 + d1_ref.abs()));
            // The AD sum has terms of size 2/(ε(1+u²)) that cancel to the closed form.
            let terms = FRAC_2_PI * 2.0 / (eps * (1.0 + u * u));
            assert!(
                (d2 - d2_ref).abs() <= 1e-13 * terms,
                "second derivative at {x}"
            );
        }
    }

    #[test]
    fn smooth_min_max_match_closed_form() {
        let e = 1e-2;
        for &(a, b) in &[(0.3f64, 0.5f64), (0.5, 0.3), (1.0, 1.0), (-4.0, 7.0)] {
            let s = ((a - b) * (a - b) + e * e).sqrt();
            let (v, d1, d2) = d012(|x| smooth_min(x, Dual2_64::from(b), e), a);
            assert!((v - (a + b - s) / 2.0).abs() < 1e-15);
            assert!((d1 - (1.0 - (a - b) / s) / 2.0).abs() < 1e-15);
            assert!((d2 - (-e * e / (2.0 * s * s * s))).abs() < 1e-13 * (e * e / (s * s * s)));
            let (v, d1, d2) = d012(|x| smooth_max(x, Dual2_64::from(b), e), a);
            assert!((v - (a + b + s) / 2.0).abs() < 1e-15);
            assert!((d1 - (1.0 + (a - b) / s) / 2.0).abs() < 1e-15);
            assert!((d2 - e * e / (2.0 * s * s * s)).abs() < 1e-13 * (e * e / (s * s * s)));
        }
    }

    /// `acos(u(x))` with `u` the smooth clamp, and its derivatives by the chain rule.
    fn smooth_acos_closed_form(x: f64, e: f64) -> (f64, f64, f64) {
        let hi = 1.0 - e * e;
        let s1 = ((x - hi).powi(2) + e * e).sqrt();
        let (u1, du1, ddu1) = (
            (x + hi - s1) / 2.0,
            (1.0 - (x - hi) / s1) / 2.0,
            -e * e / (2.0 * s1.powi(3)),
        );
        let s2 = ((u1 + hi).powi(2) + e * e).sqrt();
        let (u, g1, g2) = (
            (u1 - hi + s2) / 2.0,
            (1.0 + (u1 + hi) / s2) / 2.0,
            e * e / (2.0 * s2.powi(3)),
        );
        let (du, ddu) = (g1 * du1, g2 * du1 * du1 + g1 * ddu1);
        let r = 1.0 - u * u;
        (
            u.acos(),
            -du / r.sqrt(),
            -ddu / r.sqrt() - du * du * u / r.powf(1.5),
        )
    }

    #[test]
    fn smooth_acos_matches_closed_form() {
        let e = 1e-4;
        for &x in &[-1.2, -0.9, -0.3, 0.0, 0.5, 0.95, 0.9999, 1.0, 1.00002, 1.5] {
            let (v, d1, d2) = d012(|x| smooth_acos(x, e), x);
            let (vr, d1r, d2r) = smooth_acos_closed_form(x, e);
            // Near ±1 acos amplifies the 1e-16 rounding of its argument by 1/√(1 − u²) ≲ 6e3.
            assert!((v - vr).abs() <= 1e-11, "value at {x}: {v} vs {vr}");
            assert!(
                (d1 - d1r).abs() <= 1e-9 * d1r.abs().max(1.0),
                "first derivative at {x}"
            );
            assert!(
                (d2 - d2r).abs() <= 1e-8 * d2r.abs().max(1.0),
                "second derivative at {x}"
            );
        }
    }

    #[test]
    fn smooth_acos_is_close_to_acos_inside_and_finite_outside() {
        let e = 1e-4;
        // Inside, the clamp moves the argument by ≈ e²/(4δ) with δ the distance to ±1.
        for &x in &[-0.9, -0.3, 0.0, 0.5, 0.95] {
            let delta = 1.0 - f64::abs(x);
            let shift = e * e / (4.0 * delta) + e * e;
            let (v, d1, _) = d012(|x| smooth_acos(x, e), x);
            let slope = 1.0 / (1.0 - x * x).sqrt();
            assert!((v - x.acos()).abs() <= 2.0 * shift * slope, "value at {x}");
            assert!(
                (d1 + slope).abs() <= 1e-5 * slope,
                "first derivative at {x}"
            );
        }
        for &x in &[-1e12, -1.0, 1.0, 1.0 + 1e-9, 1.5, 1e3, 1e12] {
            let (v, d1, d2) = d012(|x| smooth_acos(x, e), x);
            assert!(v.is_finite() && d1.is_finite() && d2.is_finite(), "at {x}");
            assert!((0.0..=std::f64::consts::PI).contains(&v));
        }
    }
}
