//! A start moved strictly inside its bounds (Wächter & Biegler 2006, Sec. 3.6, eq. (14)):
//! the interior-point method needs it, and the SQP method takes the same start, so that a
//! start on a bound where the problem is symmetric (hs033's x₂ = 0, on which an exact QP
//! step never leaves the plane and ends at a saddle point) is not kept.

/// `v` moved into [l, u] by the absolute push κ₁ max(1, |bound|) and the relative push κ₂ (u − l).
pub(crate) fn push_into(v: f64, l: f64, u: f64, k1: f64, k2: f64) -> f64 {
    // The push off `bound`, relative to the width when the `other` bound is finite too.
    let push = |bound: f64, other: f64| {
        let absolute = k1 * bound.abs().max(1.0);
        match (bound.is_finite(), other.is_finite()) {
            (false, _) => 0.0,
            (true, false) => absolute,
            (true, true) => absolute.min(k2 * (u - l)),
        }
    };
    let (pl, pu) = (push(l, u), push(u, l));
    if l.is_finite() && u.is_finite() && l + pl > u - pu {
        return 0.5 * (l + u);
    }
    let v = if l.is_finite() { v.max(l + pl) } else { v };
    if u.is_finite() { v.min(u - pu) } else { v }
}

#[cfg(test)]
mod tests {
    use super::push_into;

    #[test]
    fn push_respects_both_pushes() {
        assert_eq!(push_into(0.0, 0.0, f64::INFINITY, 1e-2, 1e-2), 1e-2);
        assert_eq!(push_into(5.0, 0.0, 1.0, 1e-2, 1e-2), 0.99);
        assert_eq!(push_into(0.5, 0.0, 1e-3, 1e-2, 1e-2), 1e-3 - 1e-5);
        assert_eq!(push_into(-3.0, f64::NEG_INFINITY, -2.0, 1e-2, 1e-2), -3.0);
        assert_eq!(push_into(-1.0, f64::NEG_INFINITY, -2.0, 1e-2, 1e-2), -2.02);
    }
}
