//! The damped BFGS approximation of the Lagrangian Hessian (Powell 1978; Nocedal & Wright,
//! *Numerical Optimization*, 2nd ed., Procedure 18.2), `hessian_approximation=bfgs`.
//!
//! With s = x_{k+1} − x_k and y = ∇ₓL(x_{k+1}, λ_{k+1}) − ∇ₓL(x_k, λ_{k+1}), the update
//! B ← B − B s sᵀB / sᵀBs + r rᵀ / sᵀr uses r = θ y + (1 − θ) B s with θ = 1 when
//! sᵀy ≥ 0.2 sᵀBs and θ = 0.8 sᵀBs / (sᵀBs − sᵀy) otherwise (eq. 18.15), so sᵀr ≥ 0.2 sᵀBs
//! and B stays positive definite although the Lagrangian need not be convex. B₀ = I is scaled
//! to (yᵀy / sᵀy) I before the first update (eq. 6.20).
//!
//! B is dense: the QP solver needs it as a matrix, so the memory is n² and each update O(n²).

/// Largest n the dense approximation accepts (its n² entries go to every QP).
pub const MAX_VARIABLES: usize = 2000;

/// The dense matrix B and its lower triangle, column by column, as the QP takes it.
pub(super) struct DampedBfgs {
    n: usize,
    /// B, row-major.
    b: Vec<f64>,
    rows: Vec<usize>,
    cols: Vec<usize>,
    lower: Vec<f64>,
    scaled: bool,
}

pub(super) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Powell's damped change r = θ y + (1 − θ) B s of eq. 18.15, from s, y and B s, with sᵀBs;
/// `None` when sᵀBs is not positive and finite (no step, or an overflow): no update then.
pub(super) fn damped_change(s: &[f64], y: &[f64], bs: &[f64]) -> Option<(Vec<f64>, f64)> {
    let (sbs, sy) = (dot(s, bs), dot(s, y));
    if !(sbs > 0.0 && sbs.is_finite() && sy.is_finite()) {
        return None;
    }
    let theta = if sy >= 0.2 * sbs {
        1.0
    } else {
        0.8 * sbs / (sbs - sy)
    };
    let r = y
        .iter()
        .zip(bs)
        .map(|(y, bs)| theta * y + (1.0 - theta) * bs)
        .collect();
    Some((r, sbs))
}

impl DampedBfgs {
    /// B = I on n variables.
    pub fn new(n: usize) -> Self {
        let mut b = vec![0.0; n * n];
        for j in 0..n {
            b[j * n + j] = 1.0;
        }
        let (rows, cols): (Vec<usize>, Vec<usize>) =
            (0..n).flat_map(|j| (j..n).map(move |i| (i, j))).unzip();
        let mut bfgs = Self {
            n,
            b,
            rows,
            cols,
            lower: Vec::new(),
            scaled: false,
        };
        bfgs.refresh_lower();
        bfgs
    }

    /// The lower triangle's rows and columns (row ≥ column).
    pub fn pattern(&self) -> (&[usize], &[usize]) {
        (&self.rows, &self.cols)
    }

    /// B's values on [`pattern`](Self::pattern).
    pub fn values(&self) -> &[f64] {
        &self.lower
    }

    fn refresh_lower(&mut self) {
        let (n, b) = (self.n, &self.b);
        self.lower = self
            .rows
            .iter()
            .zip(&self.cols)
            .map(|(&i, &j)| b[i * n + j])
            .collect();
    }

    /// The damped update with the pair (s, y); a pair with sᵀBs not positive and finite
    /// (no step, or an overflow) leaves B as it is.
    pub fn update(&mut self, s: &[f64], y: &[f64]) {
        let n = self.n;
        let sy = dot(s, y);
        if !self.scaled && sy > 0.0 {
            let scale = dot(y, y) / sy;
            if scale.is_finite() {
                self.b.iter_mut().for_each(|v| *v *= scale);
                self.scaled = true;
            }
        }
        let bs: Vec<f64> = (0..n)
            .map(|i| dot(&self.b[i * n..(i + 1) * n], s))
            .collect();
        let Some((r, sbs)) = damped_change(s, y, &bs) else {
            return;
        };
        let sr = dot(s, &r);
        for i in 0..n {
            for j in 0..n {
                self.b[i * n + j] += r[i] * r[j] / sr - bs[i] * bs[j] / sbs;
            }
        }
        self.refresh_lower();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn times(bfgs: &DampedBfgs, s: &[f64]) -> Vec<f64> {
        let n = bfgs.n;
        (0..n)
            .map(|i| dot(&bfgs.b[i * n..(i + 1) * n], s))
            .collect()
    }

    /// With positive curvature the update is undamped and satisfies the secant equation
    /// B s = y; with negative curvature it is damped so that sᵀBs falls to 0.2 times its
    /// value before the update, and B stays positive definite.
    #[test]
    fn secant_equation_and_damping() {
        let mut bfgs = DampedBfgs::new(2);
        let (s, y) = ([1.0, 0.5], [2.0, 0.3]);
        bfgs.update(&s, &y);
        let bs = times(&bfgs, &s);
        assert!((bs[0] - y[0]).abs() < 1e-12 && (bs[1] - y[1]).abs() < 1e-12);
        let s2 = [0.0, 1.0];
        let before = dot(&s2, &times(&bfgs, &s2));
        bfgs.update(&s2, &[0.0, -5.0]);
        let after = dot(&s2, &times(&bfgs, &s2));
        assert!(
            (after - 0.2 * before).abs() < 1e-12 * before,
            "{after} vs {before}"
        );
        let b = &bfgs.b;
        assert!(b[0] > 0.0 && b[0] * b[3] - b[1] * b[2] > 0.0, "{b:?}");
        assert_eq!(bfgs.values(), &[b[0], b[2], b[3]]);
    }
}
